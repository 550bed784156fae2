#ifndef ALTPILOT_SERVICES_SIM_ODOMETRY_MODEL_H_
#define ALTPILOT_SERVICES_SIM_ODOMETRY_MODEL_H_

#include <cstdint>
#include <random>

#include "absl/status/status.h"
#include "common/geo/se2.h"

namespace altpilot::sim {

// Drift of a LiDAR odometry (the increments it reports, from the true increments) and of the
// vehicle's speed reading. Defaults, the model and their calibration are documented in
// odometry_model.cc.
struct OdometryOptions {
  // Multiplicative error of traveled distance, fixed per run: drawn once ~ N(0, scale_error_sigma).
  double scale_error_sigma = 0.02;
  // A known part of that error, added to the draw (experiments that need a given drift).
  double scale_error_bias = 0.0;
  // Constant heading bias per meter traveled (rad/m), drawn once ~ N(0, heading_bias_sigma).
  double heading_bias_sigma_rad_per_m = 0.3e-4;
  // Heading random walk: per sqrt(meter) (rad/√m).
  double heading_walk_rad_per_sqrt_m = 1e-3;
  // White noise per meter on the translation (m/√m, along and across the motion).
  double translation_noise_m_per_sqrt_m = 0.01;
  // Yaw error proportional to the angle turned: a gain error fixed per run ~ N(0, yaw_scale_sigma)
  // (reported turn = (1 + g) × true turn), plus white noise of yaw_noise_rad_per_sqrt_rad × √|turn|.
  double yaw_scale_sigma = 0.055;
  double yaw_noise_rad_per_sqrt_rad = 0.03;
  // Speed-dependent slip: the distance is under-reported by slip_per_m_s × speed (a fraction, per
  // m/s), and in turns the reported path slips sideways by lateral_slip_s × speed × turn (meters,
  // toward the outside of the turn).
  double slip_per_m_s = 0.002;
  double lateral_slip_s = 0.1;
  // The reported speed: speed × (1 + b) + N(0, speed_noise_m_s²), b ~ N(0, speed_bias_sigma) fixed
  // per run; a standing vehicle reads 0, a moving one never the opposite sign.
  double speed_bias_sigma = 0.02;
  double speed_noise_m_s = 0.1;
  // Short failures (degenerate scan matching in featureless stretches): starting at a rate of
  // failure_rate_per_km of driving, each lasts U(failure_min_s, failure_max_s) seconds, during
  // which only failure_translation_factor of the translation is reported.
  double failure_rate_per_km = 2.0;
  double failure_min_s = 1.0;
  double failure_max_s = 2.0;
  double failure_translation_factor = 0.2;

  // Every error zero: the odometry reports the truth.
  static OdometryOptions Perfect();
  // Every error magnitude (sigmas, slips, rates) × k; factors and durations kept.
  OdometryOptions Scaled(double k) const;
};

absl::Status ValidateOdometryOptions(const OdometryOptions& options);

class OdometryModel {
 public:
  OdometryModel(const OdometryOptions& options, uint64_t seed);
  // The increment the odometry reports for a true increment (in the vehicle frame at its start)
  // that took dt_s seconds (> 0; the speed of the increment is |translation| / dt_s).
  geo::Pose2 Corrupt(const geo::Pose2& true_delta, double dt_s = 0.1);
  // The speed the vehicle reports for a true speed (m/s).
  double CorruptSpeed(double true_speed_m_s);

  double scale_error() const { return scale_error_; }
  double heading_bias_rad_per_m() const { return heading_bias_; }
  double yaw_scale_error() const { return yaw_scale_; }
  double speed_bias() const { return speed_bias_; }
  bool failing() const { return failure_left_s_ > 0; }

 private:
  OdometryOptions options_;
  std::mt19937_64 rng_;
  std::mt19937_64 speed_rng_;
  double scale_error_ = 0.0;
  double heading_bias_ = 0.0;
  double yaw_scale_ = 0.0;
  double speed_bias_ = 0.0;
  double failure_left_s_ = 0.0;
};

}  // namespace altpilot::sim

#endif  // ALTPILOT_SERVICES_SIM_ODOMETRY_MODEL_H_
