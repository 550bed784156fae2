#ifndef ALTPILOT_CLIENTS_EVAL_ROUTE_FOLLOWER_H_
#define ALTPILOT_CLIENTS_EVAL_ROUTE_FOLLOWER_H_

#include <vector>

#include <Eigen/Core>

#include "common/geo/se2.h"

// The driver of an open-loop run: pure pursuit on the TRUE pose along the planned route, so the
// path driven does not depend on the estimate being scored. It slows for curves and stops at the
// route's end.
namespace altpilot::eval {

struct FollowerOptions {
  double cruise_m_s = 8.0;
  double min_speed_m_s = 3.0;
  double max_lateral_accel_m_s2 = 2.5;  // curve speed: v = sqrt(a / κ)
  double lookahead_m = 6.0;
  double max_steer_rad = 0.5;
  double wheelbase_m = 2.7;
  double stop_within_m = 2.0;  // done this close to the route's end
};

struct DriveCommand {
  double steer = 0, throttle = 0, brake = 0;
};

class RouteFollower {
 public:
  RouteFollower(std::vector<Eigen::Vector2d> route, FollowerOptions options = {});

  DriveCommand Command(const geo::Pose2& truth, double speed_m_s);
  // The car has reached the route's end (the progress along it is monotone).
  bool done() const { return done_; }
  double progress_m() const { return stations_.empty() ? 0.0 : stations_[index_]; }

 private:
  std::vector<Eigen::Vector2d> route_;
  std::vector<double> stations_;
  FollowerOptions options_;
  size_t index_ = 0;
  bool done_ = false;
};

}  // namespace altpilot::eval

#endif  // ALTPILOT_CLIENTS_EVAL_ROUTE_FOLLOWER_H_
