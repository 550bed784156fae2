#include "services/planner/controllers.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"

namespace altpilot::planner {
namespace {

// Nearest point of a polyline: segment index i (from point i to i + 1), fraction along it, arc
// length and signed lateral offset of the query (+ = left). Zero-length segments are skipped;
// found = false when every segment has zero length.
struct Nearest {
  bool found = false;
  int segment = 0;
  double fraction = 0.0;
  double station_m = 0.0;
  double lateral_m = 0.0;
  double distance_m = 0.0;
};

template <typename PointOf>
Nearest NearestOnPolyline(int count, PointOf point_of, const Eigen::Vector2d& q) {
  Nearest best;
  double station = 0.0;
  for (int i = 0; i + 1 < count; ++i) {
    const Eigen::Vector2d a = point_of(i), ab = point_of(i + 1) - a;
    const double len = ab.norm();
    if (len < 1e-9) continue;
    const double t = std::clamp((q - a).dot(ab) / (len * len), 0.0, 1.0);
    const double dist = (q - (a + t * ab)).norm();
    if (!best.found || dist < best.distance_m) {
      const double cross = ab.x() * (q - a).y() - ab.y() * (q - a).x();
      best = {true, i, t, station + t * len, cross >= 0 ? dist : -dist, dist};
    }
    station += len;
  }
  return best;
}

double LerpAngle(double a, double b, double t) { return geo::WrapAngle(a + t * geo::WrapAngle(b - a)); }

Command FullBrake(double steer) { return {steer, 0.0, 1.0}; }

}  // namespace

StanleyResult StanleySteer(const geo::Pose2& front_axle, double speed_m_s, const std::vector<PathPoint>& path,
                           const StanleyOptions& options) {
  StanleyResult r;
  if (path.empty()) return r;
  const Nearest n = NearestOnPolyline(
      static_cast<int>(path.size()), [&](int i) { return path[i].position; }, front_axle.translation());
  double path_yaw = path.front().yaw_rad;
  if (n.found) {
    path_yaw = LerpAngle(path[n.segment].yaw_rad, path[n.segment + 1].yaw_rad, n.fraction);
    r.cross_track_m = n.lateral_m;
    r.station_m = n.station_m;
  }
  r.heading_error_rad = geo::WrapAngle(path_yaw - front_axle.theta());
  const double v = std::max(0.0, speed_m_s);
  const double steer = r.heading_error_rad + std::atan2(-options.gain * r.cross_track_m, options.softening_m_s + v);
  r.steer_rad = std::clamp(steer, -options.max_steer_rad, options.max_steer_rad);
  return r;
}

double Pid::Step(double error, double dt_s, double feedforward) {
  const auto clamp = [&](double u) { return std::clamp(u, gains_.output_min, gains_.output_max); };
  if (!std::isfinite(error) || !std::isfinite(feedforward))
    return clamp(std::isfinite(feedforward) ? feedforward : 0.0);
  if (!std::isfinite(dt_s) || dt_s <= 0.0) return clamp(feedforward + gains_.kp * error);
  const double derivative = has_previous_ ? (error - previous_error_) / dt_s : 0.0;
  const double base = feedforward + gains_.kp * error + gains_.kd * derivative;
  const double integrated = integral_ + error * dt_s;
  const double unsaturated = base + gains_.ki * integrated;
  // Integrating would push an output already beyond a limit further out: skip it (windup).
  const bool winds_up = (unsaturated > gains_.output_max && gains_.ki * error > 0) ||
                        (unsaturated < gains_.output_min && gains_.ki * error < 0);
  if (!winds_up) integral_ = integrated;
  previous_error_ = error;
  has_previous_ = true;
  return clamp(base + gains_.ki * integral_);
}

void Pid::Reset() {
  integral_ = 0.0;
  previous_error_ = 0.0;
  has_previous_ = false;
}

absl::Status ValidateTrackingOptions(const TrackingOptions& o) {
  if (auto s = ValidateVehicleLimits(o.limits); !s.ok()) return s;
  auto non_negative = [](const char* field, double v) {
    return std::isfinite(v) && v >= 0
               ? absl::OkStatus()
               : absl::InvalidArgumentError(absl::StrCat("tracking option ", field, " = ", v, " must be >= 0"));
  };
  for (const auto& [name, v] : {std::pair{"stanley.gain", o.stanley.gain},
                                {"stanley.softening_m_s", o.stanley.softening_m_s},
                                {"stanley.max_steer_rad", o.stanley.max_steer_rad},
                                {"speed_pid.kp", o.speed_pid.kp},
                                {"speed_pid.ki", o.speed_pid.ki},
                                {"speed_pid.kd", o.speed_pid.kd},
                                {"accel_feedforward", o.accel_feedforward},
                                {"speed_lookahead_s", o.speed_lookahead_s},
                                {"stop_speed_m_s", o.stop_speed_m_s},
                                {"stop_distance_m", o.stop_distance_m}}) {
    if (auto s = non_negative(name, v); !s.ok()) return s;
  }
  if (!(o.stanley.softening_m_s > 0)) {
    return absl::InvalidArgumentError(
        "tracking option stanley.softening_m_s must be > 0 (it bounds the low-speed gain)");
  }
  if (!std::isfinite(o.speed_pid.output_min) || !std::isfinite(o.speed_pid.output_max) ||
      o.speed_pid.output_min >= o.speed_pid.output_max) {
    return absl::InvalidArgumentError(absl::StrCat("tracking option speed_pid output range [", o.speed_pid.output_min,
                                                   ", ", o.speed_pid.output_max, "] must be finite and non-empty"));
  }
  return absl::OkStatus();
}

TrackingResult TrackTrajectory(const geo::Pose2& pose, double speed_m_s, const Trajectory& trajectory,
                               const TrackingOptions& options, Pid pid, double dt_s) {
  TrackingResult r;
  const auto& points = trajectory.points;
  const double wheelbase = options.limits.wheelbase_m;
  std::vector<PathPoint> front_path;
  front_path.reserve(points.size());
  for (const TrajectoryPoint& p : points) {
    // The front axle of a kinematic bicycle whose rear axle drives p moves along yaw + δ with
    // tan δ = L·κ: that is the tangent of the front-axle path.
    front_path.push_back({p.position + wheelbase * Eigen::Vector2d(std::cos(p.yaw_rad), std::sin(p.yaw_rad)),
                          geo::WrapAngle(p.yaw_rad + std::atan(wheelbase * p.curvature_1_m))});
  }
  StanleyOptions stanley = options.stanley;
  stanley.max_steer_rad = std::min(stanley.max_steer_rad, options.limits.max_steer_rad);
  const geo::Pose2 front(pose * Eigen::Vector2d(wheelbase, 0.0), pose.theta());
  const StanleyResult steer = StanleySteer(front, speed_m_s, front_path, stanley);
  r.cross_track_m = steer.cross_track_m;
  r.heading_error_rad = steer.heading_error_rad;
  if (points.empty() || trajectory.emergency_stop) {
    pid.Reset();
    r.command = FullBrake(points.empty() ? 0.0 : steer.steer_rad);
    r.pid = pid;
    r.full_brake = true;
    return r;
  }

  // Where the rear axle is along the trajectory, in time and in remaining length.
  const int count = static_cast<int>(points.size());
  const Nearest n = NearestOnPolyline(
      count, [&](int i) { return points[i].position; }, pose.translation());
  double t_near = points.front().t_s, total = 0.0;
  for (int i = 0; i + 1 < count; ++i) total += (points[i + 1].position - points[i].position).norm();
  if (n.found) t_near = points[n.segment].t_s + n.fraction * (points[n.segment + 1].t_s - points[n.segment].t_s);
  r.remaining_m = std::max(0.0, total - (n.found ? n.station_m : 0.0));
  const double t_target = std::min(t_near + options.speed_lookahead_s, points.back().t_s);
  int k = 0;
  while (k + 2 < count && points[k + 1].t_s < t_target) ++k;
  const TrajectoryPoint& a = points[k];
  const TrajectoryPoint& b = points[std::min(k + 1, count - 1)];
  const double span = b.t_s - a.t_s;
  const double f = span > 0 ? std::clamp((t_target - a.t_s) / span, 0.0, 1.0) : 0.0;
  r.target_speed_m_s = a.speed_m_s + f * (b.speed_m_s - a.speed_m_s);
  const double target_accel = a.accel_m_s2 + f * (b.accel_m_s2 - a.accel_m_s2);

  if (r.remaining_m < options.stop_distance_m && std::min(r.target_speed_m_s, speed_m_s) < options.stop_speed_m_s) {
    pid.Reset();
    r.command = FullBrake(steer.steer_rad);
    r.pid = pid;
    r.full_brake = true;
    return r;
  }
  const double accel = pid.Step(r.target_speed_m_s - speed_m_s, dt_s, options.accel_feedforward * target_accel);
  r.command.steer = steer.steer_rad;
  if (accel >= 0) {
    r.command.throttle = std::clamp(accel / options.limits.max_accel_m_s2, 0.0, 1.0);
  } else {
    r.command.brake = std::clamp(-accel / options.limits.max_brake_m_s2, 0.0, 1.0);
  }
  r.pid = pid;
  return r;
}

}  // namespace altpilot::planner
