#ifndef ALTPILOT_SERVICES_GOAL_GATEWAY_LLM_INTERNAL_SCOPED_SIGPIPE_BLOCK_H_
#define ALTPILOT_SERVICES_GOAL_GATEWAY_LLM_INTERNAL_SCOPED_SIGPIPE_BLOCK_H_

#include <pthread.h>
#include <signal.h>

#include <ctime>

namespace altpilot::goal_gateway::internal {

// Keeps a write to a peer that closed the connection from killing the process. cpp-httplib 0.11.4
// sends without MSG_NOSIGNAL (CPPHTTPLIB_SEND_FLAGS is 0 in Debian's header), and only
// httplib::Server's constructor ignores SIGPIPE, so a client-only process would die of it.
// Blocks SIGPIPE on the calling thread for the scope (the signal a failed send raises is directed
// at that thread) and discards one raised meanwhile; the thread's mask is restored on exit.
// (The libpq technique; the process's disposition of SIGPIPE is left alone.)
class ScopedSigpipeBlock {
 public:
  ScopedSigpipeBlock() {
    sigemptyset(&sigpipe_);
    sigaddset(&sigpipe_, SIGPIPE);
    sigset_t pending;
    sigemptyset(&pending);
    was_pending_ = sigpending(&pending) == 0 && sigismember(&pending, SIGPIPE) == 1;
    pthread_sigmask(SIG_BLOCK, &sigpipe_, &previous_);
  }
  ~ScopedSigpipeBlock() {
    if (!was_pending_) {
      const timespec no_wait{.tv_sec = 0, .tv_nsec = 0};
      while (sigtimedwait(&sigpipe_, nullptr, &no_wait) == SIGPIPE) {
      }
    }
    pthread_sigmask(SIG_SETMASK, &previous_, nullptr);
  }
  ScopedSigpipeBlock(const ScopedSigpipeBlock&) = delete;
  ScopedSigpipeBlock& operator=(const ScopedSigpipeBlock&) = delete;

 private:
  sigset_t sigpipe_;
  sigset_t previous_;
  bool was_pending_ = false;
};

}  // namespace altpilot::goal_gateway::internal

#endif  // ALTPILOT_SERVICES_GOAL_GATEWAY_LLM_INTERNAL_SCOPED_SIGPIPE_BLOCK_H_
