#include "services/sim/vehicle_model.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"

namespace altpilot::sim {
namespace {

// Longest integration sub-step (s). Within a sub-step the speed profile is piecewise linear and
// the curvature constant, so the pose follows an exact arc of the distance covered.
constexpr double kMaxSubStepS = 0.01;
// Below this heading change (rad) over a sub-step the arc is integrated as a straight line
// (second-order Taylor term kept); the truncation error is below 1e-18 of the distance.
constexpr double kStraightDeltaThetaRad = 1e-9;

absl::Status CheckFiniteIn(const char* field, double value, double lo, double hi) {
  if (!std::isfinite(value)) {
    return absl::InvalidArgumentError(absl::StrCat("control command ", field, " is not finite"));
  }
  if (value < lo || value > hi) {
    return absl::InvalidArgumentError(
        absl::StrCat("control command ", field, " = ", value, " outside [", lo, ", ", hi, "]"));
  }
  return absl::OkStatus();
}

absl::Status CheckOption(const char* field, double value, bool allow_zero) {
  if (!std::isfinite(value) || value < 0.0 || (!allow_zero && value == 0.0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("vehicle option ", field, " = ", value, " must be finite and ", allow_zero ? ">= 0" : "> 0"));
  }
  return absl::OkStatus();
}

struct SpeedProfile {
  double distance_m = 0.0;
  double end_speed_m_s = 0.0;
};

// Motion over time h when the speed starts at v0 ∈ [0, v_max] and changes at `accel` until it
// reaches 0 or v_max, where it stays.
SpeedProfile ClampedSpeedRamp(double v0, double accel, double h, double v_max) {
  const double v1 = std::clamp(v0 + accel * h, 0.0, v_max);
  if (accel == 0.0) return {v0 * h, v1};
  const double ramp_s = std::clamp((v1 - v0) / accel, 0.0, h);  // time until the clamp engages
  return {0.5 * (v0 + v1) * ramp_s + v1 * (h - ramp_s), v1};
}

// The body-frame motion along an arc of length s and curvature kappa (1/m, + = left), starting
// tangent to the x axis: (sin φ / κ, (1 − cos φ) / κ, φ) with φ = κ s.
geo::Pose2 ArcIncrement(double s, double kappa) {
  const double phi = kappa * s;
  if (std::abs(phi) < kStraightDeltaThetaRad) return geo::Pose2(s, 0.5 * s * phi, phi);
  const double half = 0.5 * phi;
  // (1 − cos φ) / φ written as 2 sin²(φ/2) / φ to avoid cancellation at small φ.
  return geo::Pose2(s * std::sin(phi) / phi, s * 2.0 * std::sin(half) * std::sin(half) / phi, phi);
}

}  // namespace

absl::Status ValidateControlCommand(const ControlCommand& command) {
  // The steering bound is physical (a wheel angle beyond ±90° is meaningless); the model then
  // clamps to the vehicle's max_steer_rad.
  if (auto s = CheckFiniteIn("steer", command.steer, -M_PI / 2, M_PI / 2); !s.ok()) return s;
  if (auto s = CheckFiniteIn("throttle", command.throttle, 0.0, 1.0); !s.ok()) return s;
  return CheckFiniteIn("brake", command.brake, 0.0, 1.0);
}

absl::Status ValidateVehicleOptions(const VehicleOptions& options) {
  if (auto s = CheckOption("wheelbase_m", options.wheelbase_m, false); !s.ok()) return s;
  if (auto s = CheckOption("max_steer_rad", options.max_steer_rad, false); !s.ok()) return s;
  if (options.max_steer_rad >= M_PI / 2) {
    return absl::InvalidArgumentError(
        absl::StrCat("vehicle option max_steer_rad = ", options.max_steer_rad, " must be below pi/2"));
  }
  if (auto s = CheckOption("max_steer_rate_rad_s", options.max_steer_rate_rad_s, false); !s.ok()) return s;
  if (auto s = CheckOption("max_accel_m_s2", options.max_accel_m_s2, true); !s.ok()) return s;
  if (auto s = CheckOption("max_brake_m_s2", options.max_brake_m_s2, false); !s.ok()) return s;
  if (auto s = CheckOption("max_speed_m_s", options.max_speed_m_s, false); !s.ok()) return s;
  if (auto s = CheckOption("drag_per_s", options.drag_per_s, true); !s.ok()) return s;
  if (auto s = CheckOption("length_m", options.length_m, false); !s.ok()) return s;
  if (auto s = CheckOption("width_m", options.width_m, false); !s.ok()) return s;
  if (auto s = CheckOption("rear_overhang_m", options.rear_overhang_m, true); !s.ok()) return s;
  if (options.length_m > 30 || options.width_m > 5 || options.rear_overhang_m >= options.length_m) {
    return absl::InvalidArgumentError(absl::StrCat("vehicle footprint ", options.length_m, " x ", options.width_m,
                                                   " m with rear overhang ", options.rear_overhang_m,
                                                   " m: need length <= 30 m, width <= 5 m, overhang < length"));
  }
  return absl::OkStatus();
}

// Per sub-step of length h (n = ceil(dt / 10 ms) equal sub-steps):
//   δ₁ = clamp(δ₀ + clamp(clamp(δ_cmd, ±δ_max) − δ₀, ±δ̇_max h), ±δ_max)
//   a  = throttle · a_max − brake · b_max − drag · v₀         (held over the sub-step)
//   v  = clamp(v₀ + a t, 0, v_max),  s = ∫₀ʰ v dt            (exact for the clamped ramp)
//   κ  = tan((δ₀ + δ₁) / 2) / L,  pose ← pose ∘ arc(s, κ)
// Preconditions (the caller validates): command and options valid. dt ≤ 0 or non-finite is a
// no-op: the state is returned unchanged.
VehicleState StepVehicle(const VehicleState& state, const ControlCommand& command, double dt,
                         const VehicleOptions& options) {
  if (!std::isfinite(dt) || dt <= 0.0) return state;
  const int steps = std::max(1, static_cast<int>(std::ceil(dt / kMaxSubStepS - 1e-9)));
  const double h = dt / steps;
  const double steer_target = std::clamp(command.steer, -options.max_steer_rad, options.max_steer_rad);
  const double max_steer_change = options.max_steer_rate_rad_s * h;

  VehicleState out = state;
  out.speed_m_s = std::clamp(out.speed_m_s, 0.0, options.max_speed_m_s);
  out.steer_rad = std::clamp(out.steer_rad, -options.max_steer_rad, options.max_steer_rad);
  for (int i = 0; i < steps; ++i) {
    const double steer0 = out.steer_rad;
    out.steer_rad = std::clamp(steer0 + std::clamp(steer_target - steer0, -max_steer_change, max_steer_change),
                               -options.max_steer_rad, options.max_steer_rad);
    const double accel = command.throttle * options.max_accel_m_s2 - command.brake * options.max_brake_m_s2 -
                         options.drag_per_s * out.speed_m_s;
    const SpeedProfile ramp = ClampedSpeedRamp(out.speed_m_s, accel, h, options.max_speed_m_s);
    out.speed_m_s = ramp.end_speed_m_s;
    if (ramp.distance_m > 0.0) {
      const double kappa = std::tan(0.5 * (steer0 + out.steer_rad)) / options.wheelbase_m;
      out.pose = out.pose * ArcIncrement(ramp.distance_m, kappa);
    }
  }
  return out;
}

}  // namespace altpilot::sim
