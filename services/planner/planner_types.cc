#include "services/planner/planner_types.h"

#include <cmath>

#include "absl/strings/str_cat.h"

namespace altpilot::planner {
namespace {

absl::Status CheckPositive(const char* field, double value) {
  if (!std::isfinite(value) || value <= 0.0) {
    return absl::InvalidArgumentError(absl::StrCat("vehicle limit ", field, " = ", value, " must be finite and > 0"));
  }
  return absl::OkStatus();
}

}  // namespace

double VehicleLimits::MaxCurvature() const { return std::tan(max_steer_rad) / wheelbase_m; }

absl::Status ValidateVehicleLimits(const VehicleLimits& limits) {
  if (auto s = CheckPositive("wheelbase_m", limits.wheelbase_m); !s.ok()) return s;
  if (auto s = CheckPositive("max_steer_rad", limits.max_steer_rad); !s.ok()) return s;
  if (limits.max_steer_rad >= M_PI / 2) {
    return absl::InvalidArgumentError(
        absl::StrCat("vehicle limit max_steer_rad = ", limits.max_steer_rad, " must be below pi/2"));
  }
  if (auto s = CheckPositive("max_accel_m_s2", limits.max_accel_m_s2); !s.ok()) return s;
  if (auto s = CheckPositive("max_brake_m_s2", limits.max_brake_m_s2); !s.ok()) return s;
  if (auto s = CheckPositive("max_speed_m_s", limits.max_speed_m_s); !s.ok()) return s;
  return CheckPositive("width_m", limits.width_m);
}

}  // namespace altpilot::planner
