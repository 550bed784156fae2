#ifndef ALTPILOT_SERVICES_GOAL_GATEWAY_SERVER_VEHICLE_HISTORY_H_
#define ALTPILOT_SERVICES_GOAL_GATEWAY_SERVER_VEHICLE_HISTORY_H_

#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/time.h"
#include "altpilot/v1/goal.pb.h"

// What the gateway keeps of each vehicle's missions from the statuses its pilot streams, so that a
// display opened in the middle of a mission (or after it) can draw the track so far (the
// estimate while LOCALIZED, and the truth when the statuses carry it) and whole plots. Memory is
// bounded: per mission at most kMaxTrack track points of each kind, kMaxSamples
// samples and kMaxStates state changes (a full series is thinned to every other entry, so it keeps
// covering the whole mission); kMaxMissions missions per vehicle (the oldest is dropped). That is
// under 1 MB per mission. Thread-safe.
namespace altpilot::goal_gateway::server {

class VehicleHistoryStore {
 public:
  static constexpr size_t kMaxTrack = 4000;
  static constexpr size_t kMaxSamples = 4000;
  static constexpr size_t kMaxStates = 256;
  static constexpr size_t kMaxMissions = 8;
  static constexpr double kTrackSpacingM = 1.0;  // a track point per this much driving

  // A mission that has just ended (ARRIVED, FAILED or CANCELLED seen for the first time): what
  // the caller writes to durable storage.
  struct Ended {
    v1::VehicleHistory history;  // without `missions`
    v1::MissionSummary summary;
  };
  // One status of `vehicle_id`'s stream (statuses without a mission id are ignored). `now` is
  // the wall time a new mission is stamped with.
  std::optional<Ended> Add(const std::string& vehicle_id, const v1::MissionStatus& status,
                           absl::Time now = absl::Now());
  // The mission `mission_id` (empty: the newest) with the vehicle's mission list. NOT_FOUND for a
  // mission not kept; a vehicle with no mission yet answers an empty history.
  absl::StatusOr<v1::VehicleHistory> Get(const std::string& vehicle_id, const std::string& mission_id) const;
  // The summaries of the missions kept for `vehicle_id`, newest first.
  std::vector<v1::MissionSummary> Summaries(const std::string& vehicle_id) const;

 private:
  struct Mission {
    v1::VehicleHistory history;   // track, truth_track, samples, states; mission_id, state
    double last_distance_m = -1;  // of the last track point
    double last_truth_distance_m = -1;
    uint64_t last_tick = 0;
    double time_s = 0, distance_m = 0;
    absl::Time started;
    bool ended = false;
  };
  static v1::MissionSummary SummaryOf(const Mission& m);
  mutable absl::Mutex mu_;
  std::map<std::string, std::deque<Mission>> vehicles_ ABSL_GUARDED_BY(mu_);  // newest last
};

}  // namespace altpilot::goal_gateway::server

#endif  // ALTPILOT_SERVICES_GOAL_GATEWAY_SERVER_VEHICLE_HISTORY_H_
