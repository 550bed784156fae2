#include "services/planner/server/route_session.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>

#include "services/planner/free_arcs.h"

namespace altpilot::planner::server {
namespace {

constexpr double kStartAccelLimitMS2 = 1.0;
constexpr double kFallbackSpeedMS = 1.5;     // creep speed when Frenet finds nothing
constexpr double kFallbackMaxStartMS = 3.0;  // only at low speed (faster: brake first)
constexpr double kFallbackTargetM = 6.0;     // the route this far ahead gives the aim's direction
constexpr double kFallbackPullM = 1.0;       // ... and the aim is at most this far nearer its centerline
constexpr double kFallbackDecelMS2 = 1.0;
constexpr double kFallbackStopShortM = 0.5;  // the creep stops this far short of what blocks its arc

// The way on when no Frenet candidate is feasible at low speed (a tight corner entered off-center,
// a heading error after a stop, a pose a few meters off beside a parked car): the free arc
// (free_arcs.h) that comes nearest a point 6 m on in the route's direction, pulled at most 1 m
// toward its centerline, driven slowly and braked into the route's end. None (an emergency stop)
// where every arc is blocked.
std::optional<Trajectory> FallbackCreep(const RouteTracker& tracker, const geo::Pose2& pose, double station_m,
                                        const ClearanceFn& clearance, const VehicleLimits& limits) {
  const std::vector<Eigen::Vector2d> w = tracker.Waypoints(station_m, kFallbackTargetM, 0.5);
  if (w.size() < 2) return std::nullopt;
  // The route's direction, and at most kFallbackPullM toward its centerline: with the pose a few
  // meters off, the centerline itself lies beside the road, and aiming at it drives into the edge.
  const Eigen::Vector2d car = pose.translation();
  Eigen::Vector2d pull = w.front() - car;
  if (pull.norm() > kFallbackPullM) pull *= kFallbackPullM / pull.norm();
  const Eigen::Vector2d target = car + (w.back() - w.front()) + pull;
  ArcOptions o;
  o.width_m = limits.width_m;
  o.max_curvature_1_m = limits.MaxCurvature();
  const auto arc = ChooseArc(pose, clearance, target, o);
  if (!arc) return std::nullopt;
  const double remaining = tracker.route().length_m - station_m;
  return ArcTrajectory(pose, *arc, kFallbackSpeedMS, kFallbackDecelMS2, remaining, kFallbackStopShortM, o);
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
    std::optional<Trajectory> creep =
        FallbackCreep(tracker_, tick.pose, progress->station_m, clearance, frenet.options().limits);
    if (creep && creep->points.size() >= 2) {
      plan->trajectory = std::move(*creep);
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
