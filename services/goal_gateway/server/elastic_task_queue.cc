#include "services/goal_gateway/server/elastic_task_queue.h"

#include <algorithm>
#include <thread>

namespace altpilot::goal_gateway::server {

ElasticTaskQueue::ElasticTaskQueue(Options options) : options_(options) {
  std::lock_guard<std::mutex> lock(mu_);
  for (size_t i = 0; i < std::max<size_t>(1, options_.min_threads); ++i) {
    ++threads_;
    std::thread([this] { Work(); }).detach();
  }
}

ElasticTaskQueue::~ElasticTaskQueue() { shutdown(); }

void ElasticTaskQueue::enqueue(std::function<void()> fn) {
  std::lock_guard<std::mutex> lock(mu_);
  jobs_.push_back(std::move(fn));
  // Jobs not yet taken by a woken idle worker: each needs a thread of its own.
  if (jobs_.size() > idle_ && threads_ < options_.max_threads && !stopping_) {
    ++threads_;
    std::thread([this] { Work(); }).detach();
  }
  wake_.notify_one();
}

void ElasticTaskQueue::shutdown() {
  std::unique_lock<std::mutex> lock(mu_);
  stopping_ = true;
  wake_.notify_all();
  exited_.wait(lock, [this] { return threads_ == 0; });
}

size_t ElasticTaskQueue::threads() const {
  std::lock_guard<std::mutex> lock(mu_);
  return threads_;
}

size_t ElasticTaskQueue::busy() const {
  std::lock_guard<std::mutex> lock(mu_);
  return threads_ - idle_;
}

void ElasticTaskQueue::Work() {
  std::unique_lock<std::mutex> lock(mu_);
  for (;;) {
    ++idle_;
    const bool woken = wake_.wait_for(lock, options_.idle_timeout, [this] { return stopping_ || !jobs_.empty(); });
    --idle_;
    if (jobs_.empty()) {
      // Stopping with nothing left, or idle for idle_timeout while above the minimum.
      if (stopping_ || (!woken && threads_ > options_.min_threads)) break;
      continue;
    }
    std::function<void()> job = std::move(jobs_.front());
    jobs_.pop_front();
    lock.unlock();
    job();
    lock.lock();
  }
  --threads_;
  exited_.notify_all();
}

}  // namespace altpilot::goal_gateway::server
