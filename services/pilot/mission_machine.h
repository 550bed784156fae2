#ifndef ALTPILOT_SERVICES_PILOT_MISSION_MACHINE_H_
#define ALTPILOT_SERVICES_PILOT_MISSION_MACHINE_H_

#include <string>

#include <Eigen/Core>

#include "absl/status/status.h"
#include "services/localization/localization_types.h"

// The mission state machine of the pilot (docs/localization.md, "The drive"), a pure function of what each tick saw:
//
//   IDLE → LOCALIZING ──(estimate LOCALIZED, route planned)──▶ DRIVING ──(stopped at the goal)──▶ ARRIVED
//              ▲                                                  │
//              └──(localization LOST, or too uncertain to drive)──┘          any → FAILED / CANCELLED
//
// Arrival is judged on the estimate, as a real car must: at a standstill at the end of the route
// (the planner's remaining distance) with the estimate near the goal on the road. An estimate whose
// spread grows past the LOCALIZED bound while driving does not stop the car at once: the route
// still holds (the planner keeps the car on the road the ESDF sees), so the car follows it slower
// (uncertain_speed_m_s) while the spread stays below max_drive_variance_m2; beyond that, or LOST,
// it stops and relocalizes. Fail-safe: a service that does not answer commands a controlled stop
// (and says why); driving resumes by itself when the cause clears.
namespace altpilot::pilot {

enum class MissionState { kIdle, kLocalizing, kDriving, kArrived, kFailed, kCancelled };
const char* MissionStateName(MissionState state);
bool IsTerminal(MissionState state);

struct MissionConfig {
  // ARRIVED: standing with the estimate this close to the goal on the road, or standing at the
  // route's end (the planner's remaining distance ≤ arrival_radius_m) with the estimate within
  // arrival_offset_m of the goal (the planner stops the car on the road the ESDF sees, which may lie
  // beside the map's centerline by the estimate's lateral error).
  double arrival_radius_m = 0.5;
  double arrival_offset_m = 3.0;
  // Driving on with an estimate that is not LOCALIZED (not LOST either): up to this position
  // variance (trace, m²) at most this speed. Above it the car stops and relocalizes.
  double max_drive_variance_m2 = 50.0;
  double uncertain_speed_m_s = 4.0;
  // A re-plan that finds no legal route from a relocalized estimate (a one-way street entered
  // against its direction by the creep, a wrong mode) is retried after this much driving (m); the
  // first plan's failure ends the mission.
  double replan_retry_m = 20.0;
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
  // FAILED when services have not answered (or localization has given no estimate) for this long
  // without a break (s of mission time): the car holds its controlled stop meanwhile and resumes
  // when they answer, but a fault that does not clear (a perception that cannot see anything any
  // more) must end the mission with its reason, not keep it standing until max_sim_s.
  double max_outage_s = 60.0;
  // DRIVING, standing, and the planner has found no feasible trajectory for this long (s): the
  // estimate and the road perception sees disagree (a drifted or wrong estimate makes every
  // candidate leave the perceived road), so the route is dropped and the car relocalizes by
  // creeping (perception alone), then plans again — instead of standing until max_sim_s.
  double max_blocked_s = 30.0;
  // A collision (the vehicle's collision sensor) ends the mission FAILED. Off by default: the
  // planner keeps the body clear of what perception's ESDF sees, not yet of every object (a sign
  // pole at the curb, a parked car beside a drifted estimate), and the simulator has no contact
  // physics; the mission's `collisions` count shows how often.
  bool end_on_collision = false;
};

absl::Status ValidateMissionConfig(const MissionConfig& config);

// What happened in one tick.
struct TickInput {
  double time_s = 0;  // since the mission started
  double speed_m_s = 0;
  double distance_m = 0;  // driven since the mission started (odometry)
  // A service that did not answer this tick (empty: all answered), with the error.
  std::string service_failure;
  // The vehicle's collision sensor: what the body touches (empty: nothing). Ends the mission with
  // MissionConfig::end_on_collision.
  std::string collision;
  bool have_estimate = false;
  localization::Health health = localization::Health::kLocalizing;
  Eigen::Vector2d estimate = Eigen::Vector2d::Zero();
  double position_variance_m2 = 0;  // the estimate's spread (trace of the position covariance)
  bool have_route = false;
  double remaining_m = -1;  // along the route to its end, from the planner's last answer (-1: none)
  Eigen::Vector2d goal_on_road = Eigen::Vector2d::Zero();
  // PlanRoute failed this tick (unreachable goal, goal off the map, no legal route from the pose).
  std::string route_error;
  // The planner's last answer was an emergency stop: no feasible trajectory from the estimate.
  bool planner_blocked = false;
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
  double max_speed_m_s = 0;  // kFollowRoute: the planner's speed cap this tick (0: none)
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
  bool planned_ = false;           // a route was planned once (later failures are re-plans)
  double plan_not_before_m_ = 0;   // a failed re-plan: the next try after this distance
  double creep_standing_since_s_ = -1;  // mission time the creeping car stopped moving; -1: moving
  double outage_since_s_ = -1;          // mission time services stopped answering; -1: they answer
  double blocked_since_s_ = -1;         // mission time the standing car's planner found nothing; -1: not
};

}  // namespace altpilot::pilot

#endif  // ALTPILOT_SERVICES_PILOT_MISSION_MACHINE_H_
