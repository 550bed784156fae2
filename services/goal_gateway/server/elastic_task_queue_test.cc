#include "services/goal_gateway/server/elastic_task_queue.h"

#include <atomic>
#include <thread>

#include <gtest/gtest.h>

#include "absl/synchronization/notification.h"

namespace altpilot::goal_gateway::server {
namespace {

// Polls until `done` holds; false after 30 s (a hang, not a speed check).
template <typename F>
bool Eventually(F done) {
  for (int i = 0; i < 3000; ++i) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return done();
}

// Connections that never finish (idle sockets) each get a thread of their own, so the next one
// still runs at once; past max_threads work waits in order; surplus threads end when idle.
TEST(ElasticTaskQueueTest, GrowsPastBlockedJobsAndShrinksWhenIdle) {
  ElasticTaskQueue pool({.min_threads = 2, .max_threads = 6, .idle_timeout = std::chrono::milliseconds(50)});
  absl::Notification release;
  std::atomic<int> blocked{0};
  for (int i = 0; i < 5; ++i) {
    pool.enqueue([&] {
      ++blocked;
      release.WaitForNotification();
    });
  }
  ASSERT_TRUE(Eventually([&] { return blocked.load() == 5; }));
  absl::Notification quick;
  pool.enqueue([&] { quick.Notify(); });
  EXPECT_TRUE(quick.WaitForNotificationWithTimeout(absl::Seconds(30)));
  EXPECT_LE(pool.threads(), 6u);

  // All six blocked: the seventh waits for a free thread, then runs.
  pool.enqueue([&] { release.WaitForNotification(); });
  std::atomic<bool> queued_ran{false};
  pool.enqueue([&] { queued_ran = true; });
  ASSERT_TRUE(Eventually([&] { return pool.busy() == 6; }));
  EXPECT_FALSE(queued_ran.load());
  release.Notify();
  EXPECT_TRUE(Eventually([&] { return queued_ran.load(); }));
  EXPECT_TRUE(Eventually([&] { return pool.threads() == 2; })) << pool.threads() << " threads after idling";
}

TEST(ElasticTaskQueueTest, ShutdownRunsWhatIsQueuedAndJoins) {
  std::atomic<int> ran{0};
  {
    ElasticTaskQueue pool({.min_threads = 1, .max_threads = 1});
    for (int i = 0; i < 20; ++i) pool.enqueue([&] { ++ran; });
    pool.shutdown();
    EXPECT_EQ(pool.threads(), 0u);
  }
  EXPECT_EQ(ran.load(), 20);
}

}  // namespace
}  // namespace altpilot::goal_gateway::server
