#ifndef ALTPILOT_SERVICES_GOAL_GATEWAY_SERVER_ELASTIC_TASK_QUEUE_H_
#define ALTPILOT_SERVICES_GOAL_GATEWAY_SERVER_ELASTIC_TASK_QUEUE_H_

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>

#include <httplib.h>

namespace altpilot::goal_gateway::server {

// The REST server's workers. cpp-httplib gives each connection a worker for as long as it is
// open (an event stream, a keep-alive, a client that sends its headers a byte at a time), so a
// fixed pool of N is starved by N idle sockets. This pool keeps `min_threads` and starts another
// thread whenever a connection arrives and none is idle, up to `max_threads`; only beyond that do
// connections wait, in arrival order (each job owns an accepted socket, so dropping one would
// leak it; the process's descriptor limit bounds the queue). Threads above the minimum end after
// `idle_timeout` without work. Thread-safe.
class ElasticTaskQueue final : public httplib::TaskQueue {
 public:
  struct Options {
    size_t min_threads = 4;
    size_t max_threads = 256;
    std::chrono::milliseconds idle_timeout{30000};
  };
  explicit ElasticTaskQueue(Options options);
  ~ElasticTaskQueue() override;

  void enqueue(std::function<void()> fn) override;
  void shutdown() override;

  size_t threads() const;
  size_t busy() const;

 private:
  void Work();

  const Options options_;
  mutable std::mutex mu_;
  std::condition_variable wake_;
  std::deque<std::function<void()>> jobs_;
  size_t threads_ = 0;
  size_t idle_ = 0;
  bool stopping_ = false;
  std::condition_variable exited_;  // threads are detached; shutdown waits here for threads_ == 0
};

}  // namespace altpilot::goal_gateway::server

#endif  // ALTPILOT_SERVICES_GOAL_GATEWAY_SERVER_ELASTIC_TASK_QUEUE_H_
