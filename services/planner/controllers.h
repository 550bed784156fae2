#ifndef ALTPILOT_SERVICES_PLANNER_CONTROLLERS_H_
#define ALTPILOT_SERVICES_PLANNER_CONTROLLERS_H_

#include <vector>

#include <Eigen/Core>

#include "absl/status/status.h"
#include "common/geo/se2.h"
#include "services/planner/planner_types.h"

// Trajectory tracking: the Stanley steering law and a PID speed loop, as pure functions and small
// value types.
namespace altpilot::planner {

struct PathPoint {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double yaw_rad = 0.0;  // direction of the path there
};

struct StanleyOptions {
  double gain = 1.5;           // k (1/s): how fast the cross-track error closes
  double softening_m_s = 1.0;  // k_soft (m/s): keeps the gain bounded at low speed
  double max_steer_rad = 0.6;  // output clamp
};

struct StanleyResult {
  double steer_rad = 0.0;
  double cross_track_m = 0.0;      // front axle's signed offset from the path, + = left of it
  double heading_error_rad = 0.0;  // path yaw − vehicle yaw at the nearest point, wrapped
  double station_m = 0.0;          // arc length of the nearest point along the path
};

// Stanley steering (Hoffmann, Tomlin, Montemerlo, Thrun, "Autonomous Automobile Trajectory
// Tracking for Off-Road Driving", ACC 2007): δ = ψ_e + atan2(k·e, k_soft + v), clamped to
// ±max_steer, with ψ_e the heading error at the point of `path` (a path for the front axle)
// nearest the front axle and e the signed distance from the front axle to it, + when the path lies
// to the left (so e = −cross_track_m). `front_axle` is the front axle pose (map frame). A path
// without two distinct points steers by the heading error to its first point's yaw only.
StanleyResult StanleySteer(const geo::Pose2& front_axle, double speed_m_s, const std::vector<PathPoint>& path,
                           const StanleyOptions& options);

struct PidGains {
  double kp = 1.0;
  double ki = 0.0;
  double kd = 0.0;
  double output_min = -1.0;
  double output_max = 1.0;
};

// A discrete PID controller. Anti-windup by conditional integration: the error is integrated only
// when the output is not saturated, or when it would move the output away from the limit.
class Pid {
 public:
  Pid() = default;
  explicit Pid(const PidGains& gains) : gains_(gains) {}

  // u = clamp(feedforward + kp·e + ki·∫e + kd·de/dt, output_min, output_max). dt <= 0 or
  // non-finite input: returns the proportional output without changing the state.
  double Step(double error, double dt_s, double feedforward = 0.0);
  void Reset();

  double integral() const { return integral_; }
  const PidGains& gains() const { return gains_; }

 private:
  PidGains gains_;
  double integral_ = 0.0;
  double previous_error_ = 0.0;
  bool has_previous_ = false;
};

struct TrackingOptions {
  VehicleLimits limits;
  StanleyOptions stanley;  // its max_steer_rad is further clamped to limits.max_steer_rad
  // Speed loop on the acceleration demand a = a_ff + PID(v_target − v) (m/s²); a > 0 maps to
  // throttle a / max_accel, a < 0 to brake −a / max_brake.
  PidGains speed_pid = {0.8, 0.3, 0.0, -6.0, 2.5};
  double accel_feedforward = 1.0;  // weight of the trajectory's acceleration in a_ff
  double speed_lookahead_s = 0.5;  // the target speed is the trajectory's this far past the nearest point
  // Full brake (and a reset PID) when less than stop_distance_m of trajectory remains after the
  // car and the target speed or the car's speed is below stop_speed_m_s: it has arrived where the
  // plan stops.
  double stop_speed_m_s = 0.2;
  double stop_distance_m = 0.2;
};

absl::Status ValidateTrackingOptions(const TrackingOptions& options);

struct TrackingResult {
  Command command;
  Pid pid;  // the speed controller's state after this step; pass it to the next call
  double target_speed_m_s = 0.0;
  double cross_track_m = 0.0;
  double heading_error_rad = 0.0;
  double remaining_m = 0.0;  // trajectory length left after the car's nearest point
  bool full_brake = false;
};

// One control step: Stanley on the trajectory's front-axle path (each rear-axle point moved a
// wheelbase ahead along its yaw, with tangent yaw + atan(L·κ): a car whose front axle follows it
// has its rear axle on the trajectory), PID on speed. `pose` is the rear axle's. An empty or
// emergency-stop trajectory gives full braking. Precondition: options valid.
TrackingResult TrackTrajectory(const geo::Pose2& pose, double speed_m_s, const Trajectory& trajectory,
                               const TrackingOptions& options, Pid pid, double dt_s);

}  // namespace altpilot::planner

#endif  // ALTPILOT_SERVICES_PLANNER_CONTROLLERS_H_
