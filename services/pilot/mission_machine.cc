#include "services/pilot/mission_machine.h"

#include <cmath>

#include "absl/strings/str_cat.h"

namespace altpilot::pilot {

const char* MissionStateName(MissionState s) {
  switch (s) {
    case MissionState::kIdle:
      return "IDLE";
    case MissionState::kLocalizing:
      return "LOCALIZING";
    case MissionState::kDriving:
      return "DRIVING";
    case MissionState::kArrived:
      return "ARRIVED";
    case MissionState::kFailed:
      return "FAILED";
    case MissionState::kCancelled:
      return "CANCELLED";
  }
  return "?";
}

bool IsTerminal(MissionState s) {
  return s == MissionState::kArrived || s == MissionState::kFailed || s == MissionState::kCancelled;
}

absl::Status ValidateMissionConfig(const MissionConfig& c) {
  if (!(c.arrival_radius_m > 0 && c.arrival_radius_m <= 50)) {
    return absl::InvalidArgumentError(absl::StrCat("arrival_radius_m ", c.arrival_radius_m, " is not in (0, 50]"));
  }
  if (!(c.stopped_speed_m_s > 0 && c.stopped_speed_m_s <= 2)) {
    return absl::InvalidArgumentError("stopped_speed_m_s must be in (0, 2]");
  }
  if (!(c.creep_speed_m_s > 0 && c.creep_speed_m_s <= 5)) {
    return absl::InvalidArgumentError(absl::StrCat("creep_speed_m_s ", c.creep_speed_m_s, " is not in (0, 5]"));
  }
  if (!(c.max_localizing_m > 0)) return absl::InvalidArgumentError("max_localizing_m must be > 0");
  if (!(c.max_creep_standing_s > 0)) return absl::InvalidArgumentError("max_creep_standing_s must be > 0");
  if (!(c.max_blocked_s > 0 && c.max_blocked_s <= 86400)) {
    return absl::InvalidArgumentError(absl::StrCat("max_blocked_s ", c.max_blocked_s, " is not in (0, 86400]"));
  }
  if (!(c.max_outage_s > 0 && c.max_outage_s <= 86400)) {
    return absl::InvalidArgumentError(absl::StrCat("max_outage_s ", c.max_outage_s, " is not in (0, 86400]"));
  }
  if (!(c.arrival_offset_m >= c.arrival_radius_m && c.arrival_offset_m <= 50)) {
    return absl::InvalidArgumentError(
        absl::StrCat("arrival_offset_m ", c.arrival_offset_m, " is not in [arrival_radius_m, 50]"));
  }
  if (!(c.max_drive_variance_m2 >= 0 && c.max_drive_variance_m2 <= 1e4)) {
    return absl::InvalidArgumentError(
        absl::StrCat("max_drive_variance_m2 ", c.max_drive_variance_m2, " is not in [0, 10000]"));
  }
  if (!(c.uncertain_speed_m_s > 0 && c.uncertain_speed_m_s <= 15)) {
    return absl::InvalidArgumentError(
        absl::StrCat("uncertain_speed_m_s ", c.uncertain_speed_m_s, " is not in (0, 15]"));
  }
  if (!(c.replan_retry_m >= 0 && c.replan_retry_m <= 1000)) {
    return absl::InvalidArgumentError(absl::StrCat("replan_retry_m ", c.replan_retry_m, " is not in [0, 1000]"));
  }
  if (!(c.max_sim_s > 0 && c.max_sim_s <= 86400)) {
    return absl::InvalidArgumentError(absl::StrCat("max_sim_s ", c.max_sim_s, " is not in (0, 86400]"));
  }
  return absl::OkStatus();
}

TickDecision MissionMachine::Step(const TickInput& in) {
  TickDecision d;
  if (IsTerminal(state_) || state_ == MissionState::kIdle) {
    d.state = state_;
    d.drive = DriveMode::kStop;
    return d;
  }
  if (config_.end_on_collision && !in.collision.empty()) {
    state_ = MissionState::kFailed;
    d.state = state_;
    d.drive = DriveMode::kStop;
    d.safe_stop = true;
    d.reason = absl::StrCat("the car collided with ", in.collision, " after ", in.distance_m, " m");
    return d;
  }
  if (in.have_route) planned_ = true;
  std::string replan_note;
  if (!in.route_error.empty()) {
    if (!planned_) {
      // The first plan: the goal cannot be reached from where the car is.
      state_ = MissionState::kFailed;
      d.state = state_;
      d.reason = in.route_error;
      return d;
    }
    // A re-plan from a relocalized estimate: the relocalizing budget (max_localizing_m) bounds the
    // retries.
    plan_not_before_m_ = in.distance_m + config_.replan_retry_m;
    replan_note = absl::StrCat(in.route_error, ": creeping on, re-planning after ", config_.replan_retry_m, " m");
  }
  if (in.time_s > config_.max_sim_s) {
    state_ = MissionState::kFailed;
    d.state = state_;
    d.reason = absl::StrCat("did not arrive within ", config_.max_sim_s, " s");
    return d;
  }
  // Fail-safe first: without every service's answer the car does not know enough to move.
  if (!in.service_failure.empty() || !in.have_estimate) {
    d.state = state_;
    d.drive = DriveMode::kStop;
    d.safe_stop = true;
    d.reason = in.service_failure.empty() ? "no localization estimate" : in.service_failure;
    if (outage_since_s_ < 0) outage_since_s_ = in.time_s;
    if (in.time_s - outage_since_s_ > config_.max_outage_s) {
      state_ = MissionState::kFailed;
      d.state = state_;
      d.reason = absl::StrCat("stopped for ", config_.max_outage_s, " s without every service's answer: ", d.reason);
    }
    return d;
  }
  outage_since_s_ = -1;
  const bool standing = in.speed_m_s < config_.stopped_speed_m_s;
  if (state_ == MissionState::kDriving && in.health == localization::Health::kLost) {
    // The estimate is no longer trusted: stop, then relocalize (creeping) and re-plan.
    state_ = MissionState::kLocalizing;
    localizing_since_m_ = in.distance_m;
    d.drop_route = true;
    d.reason = "localization lost: relocalizing";
  }
  if (state_ == MissionState::kLocalizing && in.distance_m - localizing_since_m_ > config_.max_localizing_m) {
    state_ = MissionState::kFailed;
    d.state = state_;
    d.reason = absl::StrCat("could not localize within ", config_.max_localizing_m, " m of driving",
                            replan_note.empty() ? "" : " (" + replan_note + ")");
    return d;
  }
  if (state_ == MissionState::kLocalizing) {
    d.state = state_;
    const bool localized = in.health == localization::Health::kLocalized;
    if (localized && in.have_route) {
      state_ = MissionState::kDriving;
    } else if (localized && in.distance_m >= plan_not_before_m_) {
      d.plan_route = true;
      d.drive = DriveMode::kStop;
      d.reason = "localized: planning the route";
      return d;
    } else {
      // Creep only from (near) standstill or creep speed; slow down first otherwise.
      const bool slow = in.speed_m_s <= config_.creep_speed_m_s + 0.5;
      d.drive = config_.wait_while_localizing || !slow ? DriveMode::kStop : DriveMode::kCreep;
      if (d.drive == DriveMode::kCreep && standing) {
        if (creep_standing_since_s_ < 0) creep_standing_since_s_ = in.time_s;
        if (in.time_s - creep_standing_since_s_ > config_.max_creep_standing_s) {
          state_ = MissionState::kFailed;
          d.state = state_;
          d.drive = DriveMode::kStop;
          d.reason = absl::StrCat("stuck while localizing: no drivable road ahead for ", config_.max_creep_standing_s,
                                  " s (a dead end, or the car left the road)");
          return d;
        }
      } else {
        creep_standing_since_s_ = -1;
      }
      if (!replan_note.empty()) d.reason = replan_note;
      if (d.reason.empty()) {
        d.reason = localized ? "localized: creeping on before re-planning" : "localizing";
      }
      return d;
    }
  }
  // DRIVING.
  d.state = state_;
  const bool localized = in.health == localization::Health::kLocalized;
  if (!localized && !(in.position_variance_m2 < config_.max_drive_variance_m2)) {
    d.drive = DriveMode::kStop;
    d.safe_stop = true;
    d.reason = absl::StrCat("localization too uncertain to drive (spread above ", config_.max_drive_variance_m2,
                            " m²): stopping");
    if (standing) {
      // The filter only runs while the car moves: a car holding still would wait forever (demo
      // seed 6 held for 585 s at a spread of 18.6 m²). Relocalize by creeping, then re-plan.
      state_ = MissionState::kLocalizing;
      localizing_since_m_ = in.distance_m;
      d.state = state_;
      d.drop_route = true;
      d.reason = "localization too uncertain while stopped: relocalizing";
    }
    return d;
  }
  if (!in.have_route) {
    // The planner lost the route (it restarted): stop and plan again from the estimate; after a
    // failed re-plan, creep on and retry as after relocalizing.
    d.drive = DriveMode::kStop;
    if (in.distance_m >= plan_not_before_m_) {
      d.plan_route = true;
      d.reason = "the route was lost: re-planning";
    } else {
      state_ = MissionState::kLocalizing;
      localizing_since_m_ = in.distance_m;
      d.state = state_;
      d.reason = replan_note;
    }
    return d;
  }
  if (standing && in.planner_blocked) {
    if (blocked_since_s_ < 0) blocked_since_s_ = in.time_s;
    if (in.time_s - blocked_since_s_ > config_.max_blocked_s) {
      blocked_since_s_ = -1;
      state_ = MissionState::kLocalizing;
      localizing_since_m_ = in.distance_m;
      // A LOCALIZED filter would plan at once from the same estimate: creep on first (the filter
      // sees new road), as after a failed re-plan.
      plan_not_before_m_ = in.distance_m + config_.replan_retry_m;
      d.state = state_;
      d.drive = DriveMode::kStop;
      d.drop_route = true;
      d.reason = absl::StrCat("no feasible trajectory for ", config_.max_blocked_s,
                              " s at a standstill (the estimate and the perceived road disagree): relocalizing");
      return d;
    }
  } else {
    blocked_since_s_ = -1;
  }
  const double to_goal = (in.estimate - in.goal_on_road).norm();
  const bool at_route_end = in.remaining_m >= 0 && in.remaining_m <= config_.arrival_radius_m;
  if (standing && (to_goal <= config_.arrival_radius_m || (at_route_end && to_goal <= config_.arrival_offset_m))) {
    state_ = MissionState::kArrived;
    d.state = state_;
    d.drive = DriveMode::kStop;
    d.reason = absl::StrCat("stopped ", std::round(to_goal * 100) / 100, " m from the goal (estimate",
                            localized ? "" : absl::StrCat(", spread ", std::round(in.position_variance_m2), " m²"),
                            ")");
    return d;
  }
  d.drive = DriveMode::kFollowRoute;
  if (!localized) {
    d.max_speed_m_s = config_.uncertain_speed_m_s;
    // No number in a per-tick reason: a status line is logged per new reason.
    d.reason = absl::StrCat("localization uncertain: following the route at ≤ ", config_.uncertain_speed_m_s, " m/s");
  }
  return d;
}

}  // namespace altpilot::pilot
