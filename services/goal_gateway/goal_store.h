#ifndef ALTPILOT_SERVICES_GOAL_GATEWAY_GOAL_STORE_H_
#define ALTPILOT_SERVICES_GOAL_GATEWAY_GOAL_STORE_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"

struct sqlite3;

namespace altpilot::goal_gateway {

// One submitted goal. `payload` is the caller's serialized record (the gateway keeps the request
// and the resolution there); the store only needs to find it again.
struct StoredGoal {
  std::string id;
  std::string vehicle_id;
  std::string mission_id;
  int state = 0;
  int64_t created_ms = 0;
  std::string payload;
};

// What was kept of one ended mission: `summary` is small (listed), `history` the whole record
// (fetched by id). Both are the caller's serialized messages.
struct StoredMission {
  std::string vehicle_id;
  std::string mission_id;
  int64_t ended_ms = 0;
  std::string summary;
  std::string history;
};

// Durable goal records in SQLite (WAL, synchronous=FULL: a Put that returned OK survives a crash
// of the process or the machine). Thread-safe.
class GoalStore {
 public:
  // ":memory:" for a throwaway store.
  static absl::StatusOr<std::unique_ptr<GoalStore>> Open(const std::string& path);
  ~GoalStore();
  GoalStore(const GoalStore&) = delete;
  GoalStore& operator=(const GoalStore&) = delete;

  // A new id ("g_" + 16 hex digits).
  static std::string NewId();
  // Inserts or replaces by id.
  absl::Status Put(const StoredGoal& goal);
  // NOT_FOUND for an unknown id.
  absl::StatusOr<StoredGoal> Get(const std::string& id) const;
  absl::StatusOr<int64_t> Count() const;
  // The vehicle's goals that started a mission, newest first, at most `limit`.
  absl::StatusOr<std::vector<StoredGoal>> GoalsOf(const std::string& vehicle_id, int limit) const;

  // Ended missions: Put inserts or replaces by (vehicle, mission) and then keeps only the
  // vehicle's newest kKeptMissions (by ended_ms), so the store stays bounded.
  static constexpr int kKeptMissions = 100;
  absl::Status PutMission(const StoredMission& mission);
  // NOT_FOUND when not kept.
  absl::StatusOr<StoredMission> GetMission(const std::string& vehicle_id, const std::string& mission_id) const;
  // Newest first, at most `limit`, without `history`.
  absl::StatusOr<std::vector<StoredMission>> MissionsOf(const std::string& vehicle_id, int limit) const;

 private:
  explicit GoalStore(sqlite3* db) : db_(db) {}
  mutable absl::Mutex mu_;
  sqlite3* db_ ABSL_GUARDED_BY(mu_);
};

}  // namespace altpilot::goal_gateway

#endif  // ALTPILOT_SERVICES_GOAL_GATEWAY_GOAL_STORE_H_
