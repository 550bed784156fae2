#include "clients/eval/route_follower.h"

#include <algorithm>
#include <cmath>

namespace altpilot::eval {

RouteFollower::RouteFollower(std::vector<Eigen::Vector2d> route, FollowerOptions options)
    : route_(std::move(route)), options_(options) {
  double s = 0;
  for (size_t i = 0; i < route_.size(); ++i) {
    if (i > 0) s += (route_[i] - route_[i - 1]).norm();
    stations_.push_back(s);
  }
  done_ = route_.size() < 2;
}

DriveCommand RouteFollower::Command(const geo::Pose2& truth, double speed_m_s) {
  DriveCommand c;
  if (done_) {
    c.brake = 1.0;
    return c;
  }
  // Progress: the nearest route point within a window ahead of the last one (no jumping back
  // across a loop of the route).
  const Eigen::Vector2d p = truth.translation();
  size_t best = index_;
  for (size_t i = index_; i < route_.size() && stations_[i] <= stations_[index_] + 30.0; ++i) {
    if ((route_[i] - p).squaredNorm() < (route_[best] - p).squaredNorm()) best = i;
  }
  index_ = best;
  const double remaining = stations_.back() - stations_[index_];
  if (remaining <= options_.stop_within_m) {
    done_ = true;
    c.brake = 1.0;
    return c;
  }
  size_t target = index_;
  while (target + 1 < route_.size() && stations_[target] - stations_[index_] < options_.lookahead_m) ++target;
  const Eigen::Vector2d local = truth.inverse() * route_[target];
  const double ld2 = std::max(1.0, local.squaredNorm());
  const double curvature = 2.0 * local.y() / ld2;
  c.steer = std::clamp(std::atan(options_.wheelbase_m * curvature), -options_.max_steer_rad, options_.max_steer_rad);
  double v = options_.cruise_m_s;
  if (std::abs(curvature) > 1e-6) v = std::min(v, std::sqrt(options_.max_lateral_accel_m_s2 / std::abs(curvature)));
  v = std::max(v, options_.min_speed_m_s);
  v = std::min(v, std::sqrt(2.0 * 1.5 * remaining));  // brake into the end at 1.5 m/s²
  const double dv = v - speed_m_s;
  c.throttle = std::clamp(0.5 * dv, 0.0, 1.0);
  c.brake = std::clamp(-0.5 * dv, 0.0, 1.0);
  return c;
}

}  // namespace altpilot::eval
