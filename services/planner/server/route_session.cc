#include "services/planner/server/route_session.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace altpilot::planner::server {
namespace {

constexpr double kStartAccelLimitMS2 = 1.0;
constexpr double kFallbackSpeedMS = 1.5;     // creep speed along the route when Frenet finds nothing
constexpr double kFallbackMaxStartMS = 3.0;  // only at low speed (faster: brake first)
constexpr double kFallbackLookaheadM = 12.0;
constexpr double kFallbackDecelMS2 = 1.0;
constexpr double kFallbackMinSpeedMS = 0.3;
constexpr double kFallbackEndM = 0.1;  // the creep's stop short of the route end

// The route's own centerline ahead, driven slowly: the way out when no Frenet candidate is
// feasible at low speed (a tight corner entered off-center, a heading error after a stop). The
// centerline is the road by construction; it is refused (empty) where the ESDF sees no road on it.
Trajectory CenterlineCreep(const RouteTracker& tracker, double station_m, const ClearanceFn& clearance,
                           double min_clearance_m) {
  Trajectory t;
  const std::vector<Eigen::Vector2d> w = tracker.Waypoints(station_m, kFallbackLookaheadM, 0.5);
  if (w.size() < 2) return t;
  double s = 0, time = 0;
  for (size_t i = 0; i < w.size(); ++i) {
    const double ds = i > 0 ? (w[i] - w[i - 1]).norm() : 0.0;
    s += ds;
    const Eigen::Vector2d dir = i + 1 < w.size() ? w[i + 1] - w[i] : w[i] - w[i - 1];
    if (clearance) {
      const double c = clearance(w[i]);
      if (std::isfinite(c) && c < min_clearance_m) return Trajectory{};
    }
    TrajectoryPoint p;
    p.position = w[i];
    p.yaw_rad = std::atan2(dir.y(), dir.x());
    p.s_m = s;
    // Braking gently into the route's end, but never so slow short of it that the car stalls
    // there (the time axis must reach the end for the controller's look-ahead).
    const double remaining = tracker.route().length_m - (station_m + s);
    p.speed_m_s = remaining <= kFallbackEndM
                      ? 0.0
                      : std::clamp(std::sqrt(2.0 * kFallbackDecelMS2 * remaining), kFallbackMinSpeedMS, kFallbackSpeedMS);
    if (i > 0) time += ds / std::max(kFallbackMinSpeedMS, 0.5 * (p.speed_m_s + t.points.back().speed_m_s));
    p.t_s = time;
    t.points.push_back(p);
  }
  return t;
}

}  // namespace

absl::StatusOr<std::shared_ptr<RouteSession>> RouteSession::Create(std::string id,
                                                                   std::shared_ptr<const map::RoadMap> map, Route route,
                                                                   const RouteTrackerOptions& tracker,
                                                                   const PidGains& speed_pid) {
  auto t = RouteTracker::Create(std::move(route), tracker);
  if (!t.ok()) return t.status();
  return std::shared_ptr<RouteSession>(new RouteSession(std::move(id), std::move(map), std::move(*t), speed_pid));
}

absl::StatusOr<v1::PlanResponse> RouteSession::Plan(const PlanTick& tick, const FrenetPlanner& frenet,
                                                    const TrackingOptions& tracking) {
  const auto t0 = std::chrono::steady_clock::now();
  const ClearanceFn clearance = MakeClearance(tick.esdf, tick.pose);
  absl::MutexLock lock(&mu_);
  last_used_ = t0;
  auto progress = tracker_.Update(tick.pose);
  if (!progress.ok()) return progress.status();

  // A finite difference over a short or jittery dt can be far beyond what the car can do; the
  // planner's start state is clamped to the physical limits.
  // The start state's acceleration: a finite difference of wheel speeds, clamped to what the
  // candidates can smoothly continue from (a full-brake tick would otherwise make every candidate
  // infeasible for acceleration), and 0 near standstill.
  double accel = 0.0;
  if (has_last_speed_ && tick.dt_s > 0 && tick.speed_m_s > 0.5) {
    accel = std::clamp((tick.speed_m_s - last_speed_m_s_) / tick.dt_s, -kStartAccelLimitMS2, kStartAccelLimitMS2);
  }
  const PlanningInput input{tick.pose, tick.speed_m_s, accel, progress->station_m, tick.max_speed_m_s};
  auto plan = frenet.Plan(tracker_.route(), input, clearance, has_previous_ ? &previous_ : nullptr);
  if (!plan.ok()) return plan.status();
  bool creeping = false;
  if (plan->emergency_stop && tick.speed_m_s < kFallbackMaxStartMS) {
    // Not gated by the ESDF: at the tight corners where Frenet fails, the perceived road ends short
    // of the corner's centerline (the grid's side edges), and the centerline is the road.
    Trajectory creep = CenterlineCreep(tracker_, progress->station_m, nullptr, 0.0);
    if (!creep.points.empty()) {
      plan->trajectory = std::move(creep);
      plan->emergency_stop = false;
      creeping = true;
    }
  }
  const TrackingResult control =
      TrackTrajectory(tick.pose, tick.speed_m_s, plan->trajectory, tracking, pid_, tick.dt_s);

  v1::PlanResponse out;
  *out.mutable_command() = ToProto(control.command);
  ToProto(*plan, &out);
  ToProto(*progress, &out);
  for (const Eigen::Vector2d& w : tracker_.Waypoints(progress->station_m)) {
    auto* p = out.add_waypoints();
    p->set_x(w.x());
    p->set_y(w.y());
  }
  out.set_target_speed_m_s(control.target_speed_m_s);

  out.set_fallback(creeping);
  pid_ = control.pid;
  // An emergency stop or a creep is no start state to replan from (its decelerations would make
  // every candidate infeasible); the next plan starts from the car.
  has_previous_ = !plan->emergency_stop && !creeping;
  if (has_previous_) previous_ = std::move(plan->trajectory);
  last_speed_m_s_ = tick.speed_m_s;
  has_last_speed_ = true;
  out.set_plan_ms(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  return out;
}

std::chrono::steady_clock::time_point RouteSession::last_used() {
  absl::MutexLock lock(&mu_);
  return last_used_;
}

}  // namespace altpilot::planner::server
