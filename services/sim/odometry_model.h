#ifndef ALTPILOT_SERVICES_SIM_ODOMETRY_MODEL_H_
#define ALTPILOT_SERVICES_SIM_ODOMETRY_MODEL_H_

#include <cstdint>
#include <random>

#include "absl/status/status.h"
#include "common/geo/se2.h"

namespace altpilot::sim {

// Drift of a LiDAR odometry: the increments it reports, from the true increments.
// Defaults (and why) are documented in odometry_model.cc.
struct OdometryOptions {
  // Multiplicative error of traveled distance, fixed per run: drawn once ~ N(0, scale_error_sigma).
  double scale_error_sigma = 0.01;
  // A known part of that error, added to the draw (experiments that need a given drift).
  double scale_error_bias = 0.0;
  // Constant heading bias per meter traveled (rad/m), drawn once ~ N(0, heading_bias_sigma).
  double heading_bias_sigma_rad_per_m = 2e-4;
  // Heading random walk: per sqrt(meter) (rad/√m).
  double heading_walk_rad_per_sqrt_m = 1e-3;
  // White noise per meter on the translation (m/√m, along and across the motion).
  double translation_noise_m_per_sqrt_m = 0.01;
};

absl::Status ValidateOdometryOptions(const OdometryOptions& options);

class OdometryModel {
 public:
  OdometryModel(const OdometryOptions& options, uint64_t seed);
  // The increment the odometry reports for a true increment (in the vehicle frame at its start).
  geo::Pose2 Corrupt(const geo::Pose2& true_delta);
  double scale_error() const { return scale_error_; }
  double heading_bias_rad_per_m() const { return heading_bias_; }

 private:
  OdometryOptions options_;
  std::mt19937_64 rng_;
  double scale_error_ = 0.0;
  double heading_bias_ = 0.0;
};

}  // namespace altpilot::sim

#endif  // ALTPILOT_SERVICES_SIM_ODOMETRY_MODEL_H_
