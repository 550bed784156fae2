#ifndef ALTPILOT_SERVICES_SIM_VEHICLE_MODEL_H_
#define ALTPILOT_SERVICES_SIM_VEHICLE_MODEL_H_

#include "absl/status/status.h"
#include "common/geo/se2.h"

namespace altpilot::sim {

// What the planner commands. steer: front wheel angle in radians (+ = left); throttle and brake
// in [0, 1] (fractions of the vehicle's acceleration / braking limits).
struct ControlCommand {
  double steer = 0.0;
  double throttle = 0.0;
  double brake = 0.0;
};

// NaN/Inf or out-of-range fields → INVALID_ARGUMENT naming the field.
absl::Status ValidateControlCommand(const ControlCommand& command);

struct VehicleOptions {
  double wheelbase_m = 2.7;
  double max_steer_rad = 0.6;         // ~34°
  double max_steer_rate_rad_s = 0.8;  // the steering actuator's slew limit
  double max_accel_m_s2 = 2.5;        // at throttle = 1
  double max_brake_m_s2 = 6.0;        // at brake = 1
  double max_speed_m_s = 15.0;
  double drag_per_s = 0.02;           // rolling resistance + drag as a fraction of speed per second
  // The body's footprint, for collisions (services/sim/collision.h): a box of length × width whose
  // rear end is rear_overhang_m behind the rear axle (a compact car's).
  double length_m = 4.6;
  double width_m = 1.85;
  double rear_overhang_m = 0.95;
};

absl::Status ValidateVehicleOptions(const VehicleOptions& options);

// Kinematic bicycle model about the rear axle: x' = v cos θ, y' = v sin θ, θ' = v tan(δ) / L,
// with the steering angle δ slewed toward the command at max_steer_rate and clamped to max_steer,
// speed v integrated from throttle, brake and drag, never below 0 (no reversing).
struct VehicleState {
  geo::Pose2 pose;
  double speed_m_s = 0.0;
  double steer_rad = 0.0;
};

// Advances `state` by dt seconds (dt > 0) under `command`, integrating in sub-steps of at most
// 10 ms (exact arcs within each). Preconditions: `command` and `options` valid. A dt that is not
// finite or not positive returns `state` unchanged.
VehicleState StepVehicle(const VehicleState& state, const ControlCommand& command, double dt,
                         const VehicleOptions& options);

}  // namespace altpilot::sim

#endif  // ALTPILOT_SERVICES_SIM_VEHICLE_MODEL_H_
