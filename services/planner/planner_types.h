#ifndef ALTPILOT_SERVICES_PLANNER_PLANNER_TYPES_H_
#define ALTPILOT_SERVICES_PLANNER_PLANNER_TYPES_H_

#include <functional>
#include <vector>

#include <Eigen/Core>

#include "absl/status/status.h"

// Value types shared by the planner's parts. Map frame: meters, x east, y north. Vehicle poses are
// of the rear axle (the reference point of the kinematic bicycle).
namespace altpilot::planner {

// The vehicle's physical limits, mirroring the simulator's VehicleOptions (the planner does not
// depend on the simulator), plus the body width the clearance checks need.
struct VehicleLimits {
  double wheelbase_m = 2.7;
  double max_steer_rad = 0.6;   // front wheel angle, (0, pi/2)
  double max_accel_m_s2 = 2.5;  // at throttle = 1
  double max_brake_m_s2 = 6.0;  // at brake = 1
  double max_speed_m_s = 15.0;
  double width_m = 1.8;  // body width, for clearance

  // Tightest curvature the car can drive: tan(max_steer) / wheelbase (1/m).
  double MaxCurvature() const;
};

// OK, or INVALID_ARGUMENT naming the first bad field.
absl::Status ValidateVehicleLimits(const VehicleLimits& limits);

// Actuator command, with the simulator's semantics: steer = front wheel angle (rad, + = left);
// throttle and brake in [0, 1] as fractions of max accel / max brake.
struct Command {
  double steer = 0.0;
  double throttle = 0.0;
  double brake = 0.0;
};

// One state of a planned trajectory of the rear axle, with the Frenet state it came from (the
// reference line is the planner's, so s and d are only meaningful to the planner that made it).
struct TrajectoryPoint {
  double t_s = 0.0;  // since the start of the trajectory
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double yaw_rad = 0.0;
  double curvature_1_m = 0.0;  // + = turning left
  double speed_m_s = 0.0;
  double accel_m_s2 = 0.0;  // tangential
  // Frenet state: station and lateral offset (+ left), their time derivatives, and the offset's
  // derivatives by station (d' = dd/ds, d'' = d²d/ds²).
  double s_m = 0.0, s_d = 0.0, s_dd = 0.0;
  double d_m = 0.0, d_d = 0.0, d_dd = 0.0;
  double d_prime = 0.0, d_pprime = 0.0;
};

struct Trajectory {
  std::vector<TrajectoryPoint> points;  // equally spaced in time
  // True for the fallback when no candidate was feasible: brake at the limit along the road. The
  // controller brakes fully when it sees it.
  bool emergency_stop = false;
  double cost = 0.0;
};

// Clearance lookup at a map-frame point: distance to the nearest non-drivable cell (meters,
// positive on road, <= 0 off road or in an obstacle), NaN when unknown. Callers adapt perception's
// vehicle-frame ESDF with the current pose.
using ClearanceFn = std::function<double(const Eigen::Vector2d& map_xy)>;

}  // namespace altpilot::planner

#endif  // ALTPILOT_SERVICES_PLANNER_PLANNER_TYPES_H_
