#include "tests/integration/delay_relay.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <random>

namespace altpilot::testing {
namespace {

using Clock = std::chrono::steady_clock;

// One direction of a connection: what was read, each piece with the time it may be written.
struct Pipe {
  std::mutex mu;
  std::condition_variable ready;
  std::deque<std::pair<Clock::time_point, std::string>> pieces;  // an empty piece: end of stream
  Clock::time_point last_due{};
};

// Reads `from` into `pipe` until EOF or an error, each read due `delay` ± `jitter` later (never
// before the previous one: TCP's order is kept).
void ReadInto(int from, Pipe* pipe, int delay_ms, int jitter_ms, uint64_t seed, std::atomic<uint64_t>* bytes) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> jitter(-jitter_ms, jitter_ms);
  char buf[16384];
  while (true) {
    const ssize_t n = recv(from, buf, sizeof(buf), 0);
    const auto now = Clock::now();
    std::lock_guard<std::mutex> lock(pipe->mu);
    const auto due = std::max(pipe->last_due, now + std::chrono::milliseconds(std::max(0, delay_ms + jitter(rng))));
    pipe->last_due = due;
    if (n <= 0) {
      pipe->pieces.emplace_back(due, std::string());
      pipe->ready.notify_one();
      return;
    }
    *bytes += static_cast<uint64_t>(n);
    pipe->pieces.emplace_back(due, std::string(buf, static_cast<size_t>(n)));
    pipe->ready.notify_one();
  }
}

// Writes the pipe's pieces to `to` when each is due; at the end of the stream half-closes `to`,
// on a write error shuts both sockets down.
void WriteFrom(Pipe* pipe, int to, int from, const std::atomic<bool>* stop) {
  while (true) {
    std::pair<Clock::time_point, std::string> piece;
    {
      std::unique_lock<std::mutex> lock(pipe->mu);
      pipe->ready.wait_for(lock, std::chrono::milliseconds(100), [&] { return !pipe->pieces.empty() || *stop; });
      if (*stop) return;
      if (pipe->pieces.empty()) continue;
      piece = std::move(pipe->pieces.front());
      pipe->pieces.pop_front();
    }
    std::this_thread::sleep_until(piece.first);
    if (piece.second.empty()) {
      shutdown(to, SHUT_WR);
      return;
    }
    size_t sent = 0;
    while (sent < piece.second.size()) {
      const ssize_t n = send(to, piece.second.data() + sent, piece.second.size() - sent, MSG_NOSIGNAL);
      if (n <= 0) {
        shutdown(to, SHUT_RDWR);
        shutdown(from, SHUT_RDWR);
        return;
      }
      sent += static_cast<size_t>(n);
    }
  }
}

}  // namespace

std::unique_ptr<DelayRelay> DelayRelay::Start(const Options& options, std::string* why) {
  std::unique_ptr<DelayRelay> r(new DelayRelay(options));
  r->listen_fd_ = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  const int one = 1;
  setsockopt(r->listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(options.listen_port);
  a.sin_addr.s_addr = htonl(INADDR_ANY);
  if (r->listen_fd_ < 0 || bind(r->listen_fd_, reinterpret_cast<sockaddr*>(&a), sizeof(a)) != 0 ||
      listen(r->listen_fd_, 16) != 0) {
    *why = "cannot listen on port " + std::to_string(options.listen_port);
    return nullptr;
  }
  r->acceptor_ = std::thread([p = r.get()] { p->AcceptLoop(); });
  return r;
}

DelayRelay::~DelayRelay() {
  stop_ = true;
  if (acceptor_.joinable()) acceptor_.join();
  {
    std::lock_guard<std::mutex> lock(mu_);
    for (int fd : fds_) shutdown(fd, SHUT_RDWR);
  }
  for (std::thread& t : threads_) t.join();  // no new ones: the acceptor has stopped
  for (int fd : fds_) close(fd);
  if (listen_fd_ >= 0) close(listen_fd_);
}

void DelayRelay::AcceptLoop() {
  while (!stop_) {
    pollfd p{listen_fd_, POLLIN, 0};
    if (poll(&p, 1, 100) <= 0) continue;
    const int client = accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC);
    if (client >= 0) Relay(client);
  }
}

void DelayRelay::Relay(int client) {
  const int upstream = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (options_.mark != 0) setsockopt(upstream, SOL_SOCKET, SO_MARK, &options_.mark, sizeof(options_.mark));
  const timeval connect_timeout{5, 0};  // SO_SNDTIMEO bounds connect() too
  setsockopt(upstream, SOL_SOCKET, SO_SNDTIMEO, &connect_timeout, sizeof(connect_timeout));
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(options_.upstream_port);
  inet_pton(AF_INET, options_.upstream_host.c_str(), &a.sin_addr);
  std::lock_guard<std::mutex> lock(mu_);
  fds_.push_back(client);
  fds_.push_back(upstream);
  if (upstream < 0 || connect(upstream, reinterpret_cast<sockaddr*>(&a), sizeof(a)) != 0) {
    shutdown(client, SHUT_RDWR);
    return;
  }
  const uint64_t n = ++connections_;
  auto out = std::make_shared<Pipe>(), back = std::make_shared<Pipe>();
  const int d = options_.delay_ms, j = options_.jitter_ms;
  const uint64_t seed = options_.seed * 1000003u + n * 2;
  threads_.emplace_back([=, this] { ReadInto(client, out.get(), d, j, seed, &bytes_); });
  threads_.emplace_back([=, this] { WriteFrom(out.get(), upstream, client, &stop_); });
  threads_.emplace_back([=, this] { ReadInto(upstream, back.get(), d, j, seed + 1, &bytes_); });
  threads_.emplace_back([=, this] { WriteFrom(back.get(), client, upstream, &stop_); });
}

}  // namespace altpilot::testing
