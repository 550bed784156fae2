#ifndef ALTPILOT_TESTS_INTEGRATION_DELAY_RELAY_H_
#define ALTPILOT_TESTS_INTEGRATION_DELAY_RELAY_H_

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace altpilot::testing {

// A TCP relay that holds every byte for `delay_ms` ± `jitter_ms` (uniform, per read; order kept)
// in each direction: link latency where the kernel has no sch_netem. It listens on
// `listen_port` (all addresses of the network namespace of the thread that starts it) and
// connects each client to `upstream`; an nftables redirect puts it in a connection's path
// without the client knowing (its TLS still ends at the real server). Its own upstream sockets
// carry `mark` (SO_MARK) so that the redirect rule can leave them alone.
class DelayRelay {
 public:
  struct Options {
    uint16_t listen_port = 0;
    std::string upstream_host;
    uint16_t upstream_port = 0;
    int delay_ms = 150;
    int jitter_ms = 50;
    int mark = 0;
    uint64_t seed = 1;
  };
  // Null with `*why` when the port cannot be bound.
  static std::unique_ptr<DelayRelay> Start(const Options& options, std::string* why);
  ~DelayRelay();  // closes every connection and joins its threads
  DelayRelay(const DelayRelay&) = delete;
  DelayRelay& operator=(const DelayRelay&) = delete;

  uint64_t connections() const { return connections_.load(); }
  uint64_t bytes() const { return bytes_.load(); }

 private:
  explicit DelayRelay(const Options& options) : options_(options) {}
  void AcceptLoop();
  void Relay(int client);

  const Options options_;
  int listen_fd_ = -1;
  std::atomic<bool> stop_{false};
  std::atomic<uint64_t> connections_{0}, bytes_{0};
  std::thread acceptor_;
  std::mutex mu_;
  std::vector<int> fds_;  // every socket it opened, shut down at the end
  std::vector<std::thread> threads_;
};

}  // namespace altpilot::testing

#endif  // ALTPILOT_TESTS_INTEGRATION_DELAY_RELAY_H_
