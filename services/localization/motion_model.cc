#include "services/localization/motion_model.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "absl/strings/str_cat.h"
#include "common/random.h"

namespace altpilot::localization {

absl::Status ValidateMotionOptions(const MotionOptions& o) {
  const std::pair<const char*, double> fields[] = {
      {"alpha1", o.alpha1}, {"alpha2", o.alpha2}, {"alpha3", o.alpha3}, {"alpha4", o.alpha4},
      {"translation_floor_m", o.translation_floor_m}, {"rotation_floor_rad", o.rotation_floor_rad},
      {"scale_sd", o.scale_sd}, {"scale_walk_sd", o.scale_walk_sd}};
  for (const auto& [name, value] : fields) {
    if (!std::isfinite(value) || value < 0) {
      return absl::InvalidArgumentError(
          absl::StrCat("motion.", name, " = ", value, ": must be finite and >= 0"));
    }
  }
  if (o.scale_sd > 0.3) {
    return absl::InvalidArgumentError(absl::StrCat("motion.scale_sd = ", o.scale_sd,
                                                   ": at most 0.3 (a scale within ±90 % of the odometry's)"));
  }
  return absl::OkStatus();
}

double SampleScale(const MotionOptions& o, std::mt19937_64& rng) {
  const auto [z, unused] = random::StandardNormalPair(rng);
  (void)unused;
  return 1.0 + o.scale_sd * std::clamp(z, -3.0, 3.0);
}

geo::Pose2 SampleMotion(const geo::Pose2& pose, const geo::Pose2& odometry_delta, const MotionOptions& o,
                        std::mt19937_64& rng, double* scale) {
  const double dx = odometry_delta.x(), dy = odometry_delta.y();
  const bool reverse = dx < 0;
  double trans = std::hypot(dx, dy);
  const double odometry_trans = trans;
  if (scale != nullptr) trans *= *scale;
  // Below a micrometer the direction of travel is undefined; all motion is then rotation.
  const double rot1 = trans < 1e-6 ? 0.0 : std::atan2(reverse ? -dy : dy, reverse ? -dx : dx);
  if (reverse) trans = -trans;
  const double rot2 = geo::WrapAngle(odometry_delta.theta() - rot1);

  const double rf2 = o.rotation_floor_rad * o.rotation_floor_rad;
  const double tf2 = o.translation_floor_m * o.translation_floor_m;
  const double sd_rot1 = std::sqrt(o.alpha1 * rot1 * rot1 + o.alpha2 * trans * trans + rf2);
  const double sd_trans = std::sqrt(o.alpha3 * trans * trans + o.alpha4 * (rot1 * rot1 + rot2 * rot2) + tf2);
  const double sd_rot2 = std::sqrt(o.alpha1 * rot2 * rot2 + o.alpha2 * trans * trans + rf2);

  const auto [n1, n2] = random::StandardNormalPair(rng);
  const auto [n3, n4] = random::StandardNormalPair(rng);
  if (scale != nullptr) {
    // The walk, bounded so that no particle's scale leaves the prior's range.
    const double lo = 1.0 - 3.0 * o.scale_sd, hi = 1.0 + 3.0 * o.scale_sd;
    *scale = std::clamp(*scale + o.scale_walk_sd * std::sqrt(odometry_trans) * n4, std::min(lo, *scale),
                        std::max(hi, *scale));
  }
  const double hat_rot1 = rot1 + sd_rot1 * n1;
  const double hat_trans = trans + sd_trans * n2;
  const double hat_rot2 = rot2 + sd_rot2 * n3;

  const double heading = pose.theta() + hat_rot1;
  return geo::Pose2(pose.x() + hat_trans * std::cos(heading), pose.y() + hat_trans * std::sin(heading),
                    heading + hat_rot2);
}

}  // namespace altpilot::localization
