#ifndef ALTPILOT_SERVICES_PILOT_MISSION_MACHINE_H_
#define ALTPILOT_SERVICES_PILOT_MISSION_MACHINE_H_

#include <string>

#include <Eigen/Core>

#include "absl/status/status.h"
#include "services/localization/particle_filter.h"

// The mission state machine of the pilot (DESIGN.md §2), a pure function of what each tick saw:
//
//   IDLE → LOCALIZING ──(estimate LOCALIZED, route planned)──▶ DRIVING ──(stopped at the goal)──▶ ARRIVED
//              ▲                                                  │
//              └────────────(localization LOST: relocalize)───────┘          any → FAILED / CANCELLED
//
// Arrival is judged on the estimate, as a real car must: at a standstill with the estimate within
// arrival_radius_m of the goal on the road. Fail-safe: a service that does not answer, or an
// estimate that stops being LOCALIZED while driving, commands a controlled stop (and says why);
// driving resumes by itself when the cause clears.
namespace altpilot::pilot {

enum class MissionState { kIdle, kLocalizing, kDriving, kArrived, kFailed, kCancelled };
const char* MissionStateName(MissionState state);
bool IsTerminal(MissionState state);

struct MissionConfig {
  double arrival_radius_m = 0.5;
  double stopped_speed_m_s = 0.1;  // below this the car counts as standing
  bool wait_while_localizing = false;
  double creep_speed_m_s = 2.0;
  double max_sim_s = 600.0;
  // FAILED when localizing (creeping) has not succeeded within this much driving (m): a car that
  // does not know where it is should not wander the town.
  double max_localizing_m = 400.0;
  // FAILED when creeping to localize has left the car standing this long (s): no drivable road
  // ahead (a dead end the creep cannot turn out of) must end the mission, not hold it forever.
  double max_creep_standing_s = 30.0;
};

absl::Status ValidateMissionConfig(const MissionConfig& config);

// What happened in one tick.
struct TickInput {
  double time_s = 0;  // since the mission started
  double speed_m_s = 0;
  double distance_m = 0;  // driven since the mission started (odometry)
  // A service that did not answer this tick (empty: all answered), with the error.
  std::string service_failure;
  bool have_estimate = false;
  localization::Health health = localization::Health::kLocalizing;
  Eigen::Vector2d estimate = Eigen::Vector2d::Zero();
  bool have_route = false;
  Eigen::Vector2d goal_on_road = Eigen::Vector2d::Zero();
  // PlanRoute failed for good (unreachable goal, goal off the map): the mission cannot be done.
  std::string route_error;
};

// What the pilot does about it.
enum class DriveMode {
  kFollowRoute,  // the planner's command
  kCreep,        // slowly along the road ahead (perception only) while localizing
  kStop,         // a controlled stop (and hold)
};

struct TickDecision {
  MissionState state = MissionState::kIdle;
  DriveMode drive = DriveMode::kStop;
  bool plan_route = false;  // plan (or re-plan) the route from the estimate this tick
  bool drop_route = false;  // the route no longer applies (relocalizing)
  bool safe_stop = false;
  std::string reason;
};

class MissionMachine {
 public:
  explicit MissionMachine(MissionConfig config) : config_(config) {}

  void Start() { state_ = MissionState::kLocalizing; }
  void Cancel() {
    if (!IsTerminal(state_)) state_ = MissionState::kCancelled;
  }
  MissionState state() const { return state_; }

  TickDecision Step(const TickInput& in);

 private:
  const MissionConfig config_;
  MissionState state_ = MissionState::kIdle;
  double localizing_since_m_ = 0;  // odometry distance when LOCALIZING began
  double creep_standing_since_s_ = -1;  // mission time the creeping car stopped moving; -1: moving
};

}  // namespace altpilot::pilot

#endif  // ALTPILOT_SERVICES_PILOT_MISSION_MACHINE_H_
