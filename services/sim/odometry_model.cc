#include "services/sim/odometry_model.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "absl/strings/str_cat.h"
#include "common/random.h"

// The drift model. For a true increment Δ = (t, θ) in the vehicle frame at its start, taking dt
// seconds, with d = ‖t‖, v = d / dt, u = t / d and u⊥ = u rotated by +90°:
//
//   t_reported = f (1 + s − k_v v) t + n_a u + (n_c − k_l v θ) u⊥,   n_a, n_c ~ N(0, σ_t² d)
//   θ_reported = (1 + g) θ + b d + w + y,   w ~ N(0, σ_w² d),   y ~ N(0, σ_y² |θ|)
//
// per run: the scale error s ~ N(bias, σ_s²), the heading bias b ~ N(0, σ_b²), the yaw gain
// error g ~ N(0, σ_g²), the speed-reading bias; f = failure_translation_factor while a failure
// lasts, else 1. Variances proportional to d (and |θ|) make the noise a random walk in distance
// (and angle turned): the accumulated error does not depend on how finely the trajectory is cut
// into increments. A stationary vehicle gets its rotation reported with the yaw errors only.
//
// What it stands for (CARLA's odometry in the paper, a LiDAR odometry such as LOAM / KISS-ICP on a
// car): a drift of a few % of the distance, mostly consistent biases rather than white noise:
//   scale_error_sigma = 0.02: a 2 % length error (scan geometry, wheel radius), 2 m per 100 m.
//   heading_bias_sigma = 3e-5 rad/m: 0.17° per 100 m (extrinsic misalignment, asymmetric scenes);
//     the lateral error grows as b D² / 2: 0.6 m after 200 m, 2.4 m after 400 m at one sigma.
//   heading_walk = 1e-3 rad/√m, translation_noise = 0.01 m/√m: per-scan registration jitter.
//   yaw_scale_sigma = 0.055, yaw_noise = 0.03 rad/√rad: a 90° turn comes out 5° wrong at one
//     sigma of the gain error (wheel-odometry and IMU yaw gains are off by a few %, and scan
//     matching under-rotates in turns); after it the lateral error grows by 8.6 m per 100 m, so on
//     city routes with several turns this is the largest term, as turning is in CARLA.
//   slip_per_m_s = 0.002, lateral_slip_s = 0.1 s: 2 % short at 10 m/s; 0.8 m sideways in a 90°
//     turn at 5 m/s.
//   speed_bias_sigma = 0.02, speed_noise = 0.1 m/s: a wheel-speed reading 2 % off, 0.1 m/s noisy.
//   failure_rate_per_km = 2, 1–2 s at 20 % of the translation: a few meters lost per failure at
//     city speeds, on a few-hundred-meter route about every other run.
// Calibration (docs/simulator.md, "Odometry"): the paper's DeadReck has an APE of 10–23 m on its
// CARLA routes of a few hundred meters. With these defaults dead reckoning from the known start
// on the CARLA towns (5 routes × 2 seeds < 1000 each, 0 % map noise, `altpilot eval --methods
// deadreck`) has a median APE of 23.0 m on Town01 (routes of ~640 m) and 10.5 m on Town02 (~340 m).
// The first guess (the drift terms alone, 1 % scale and 2e-4 rad/m bias, no turn-proportional yaw
// error) gave 19 m and 6 m: too kind on the short, turn-rich Town02 routes and quadratic in
// distance. The yaw gain error is linear in distance after each turn and so lifts the short routes;
// the heading bias, quadratic, was cut (2e-4 → 7e-5 → 3e-5) so the long Town01 routes stay in range.

namespace altpilot::sim {
namespace {

// Separates this model's random streams from others seeded with the same run seed.
constexpr uint64_t kOdometryStream = 0x6f646f6d65747279ULL;  // "odometry"
constexpr uint64_t kSpeedStream = 0x7370656564ULL;           // "speed"

absl::Status CheckOption(const char* field, double value, double max = 1e6) {
  if (!std::isfinite(value) || value < 0.0 || value > max) {
    return absl::InvalidArgumentError(
        absl::StrCat("odometry option ", field, " = ", value, " must be finite and in [0, ", max, "]"));
  }
  return absl::OkStatus();
}

}  // namespace

OdometryOptions OdometryOptions::Perfect() { return OdometryOptions().Scaled(0.0); }

OdometryOptions OdometryOptions::Scaled(double k) const {
  OdometryOptions o = *this;
  o.scale_error_sigma *= k;
  o.scale_error_bias *= k;
  o.heading_bias_sigma_rad_per_m *= k;
  o.heading_walk_rad_per_sqrt_m *= k;
  o.translation_noise_m_per_sqrt_m *= k;
  o.yaw_scale_sigma *= k;
  o.yaw_noise_rad_per_sqrt_rad *= k;
  o.slip_per_m_s *= k;
  o.lateral_slip_s *= k;
  o.speed_bias_sigma *= k;
  o.speed_noise_m_s *= k;
  o.failure_rate_per_km *= k;
  return o;
}

absl::Status ValidateOdometryOptions(const OdometryOptions& options) {
  if (auto s = CheckOption("scale_error_sigma", options.scale_error_sigma, 0.5); !s.ok()) return s;
  if (!(std::abs(options.scale_error_bias) <= 0.5)) {
    return absl::InvalidArgumentError(
        absl::StrCat("odometry scale_error_bias ", options.scale_error_bias, " must be in [-0.5, 0.5]"));
  }
  if (auto s = CheckOption("heading_bias_sigma_rad_per_m", options.heading_bias_sigma_rad_per_m); !s.ok()) return s;
  if (auto s = CheckOption("heading_walk_rad_per_sqrt_m", options.heading_walk_rad_per_sqrt_m); !s.ok()) return s;
  if (auto s = CheckOption("translation_noise_m_per_sqrt_m", options.translation_noise_m_per_sqrt_m); !s.ok()) {
    return s;
  }
  if (auto s = CheckOption("yaw_scale_sigma", options.yaw_scale_sigma, 0.5); !s.ok()) return s;
  if (auto s = CheckOption("yaw_noise_rad_per_sqrt_rad", options.yaw_noise_rad_per_sqrt_rad); !s.ok()) return s;
  if (auto s = CheckOption("slip_per_m_s", options.slip_per_m_s, 0.05); !s.ok()) return s;
  if (auto s = CheckOption("lateral_slip_s", options.lateral_slip_s, 10); !s.ok()) return s;
  if (auto s = CheckOption("speed_bias_sigma", options.speed_bias_sigma, 0.5); !s.ok()) return s;
  if (auto s = CheckOption("speed_noise_m_s", options.speed_noise_m_s, 100); !s.ok()) return s;
  if (auto s = CheckOption("failure_rate_per_km", options.failure_rate_per_km, 1000); !s.ok()) return s;
  if (auto s = CheckOption("failure_translation_factor", options.failure_translation_factor, 1); !s.ok()) return s;
  if (!(options.failure_min_s >= 0 && options.failure_min_s <= options.failure_max_s &&
        options.failure_max_s <= 60)) {
    return absl::InvalidArgumentError(absl::StrCat("odometry failure durations need 0 <= failure_min_s (",
                                                   options.failure_min_s, ") <= failure_max_s (",
                                                   options.failure_max_s, ") <= 60 s"));
  }
  return absl::OkStatus();
}

// Precondition: `options` valid. The per-run errors are the first draws of the streams, so they
// depend on the seed only.
OdometryModel::OdometryModel(const OdometryOptions& options, uint64_t seed)
    : options_(options),
      rng_(random::SplitMix64(seed ^ random::SplitMix64(kOdometryStream))),
      speed_rng_(random::SplitMix64(seed ^ random::SplitMix64(kSpeedStream))) {
  const auto [z_scale, z_bias] = random::StandardNormalPair(rng_);
  const auto [z_yaw, z_speed] = random::StandardNormalPair(rng_);
  scale_error_ = options_.scale_error_bias + options_.scale_error_sigma * z_scale;
  heading_bias_ = options_.heading_bias_sigma_rad_per_m * z_bias;
  yaw_scale_ = options_.yaw_scale_sigma * z_yaw;
  speed_bias_ = options_.speed_bias_sigma * z_speed;
}

geo::Pose2 OdometryModel::Corrupt(const geo::Pose2& true_delta, double dt_s) {
  // The same draws per call whatever the increment, so the stream stays aligned across runs.
  const auto [z_along, z_across] = random::StandardNormalPair(rng_);
  const auto [z_walk, z_yaw] = random::StandardNormalPair(rng_);
  const double u_failure = random::Uniform01(rng_), u_duration = random::Uniform01(rng_);

  const Eigen::Vector2d& t = true_delta.translation();
  const double d = t.norm();
  const double sqrt_d = std::sqrt(d);
  const double dt = dt_s > 0 && std::isfinite(dt_s) ? dt_s : 0.1;
  const double v = d / dt;
  const double turn = true_delta.theta();

  if (failure_left_s_ > 0) {
    failure_left_s_ -= dt;
  } else if (u_failure < options_.failure_rate_per_km * d / 1000.0) {
    failure_left_s_ = options_.failure_min_s + u_duration * (options_.failure_max_s - options_.failure_min_s);
  }
  const double factor = failure_left_s_ > 0 ? options_.failure_translation_factor : 1.0;

  Eigen::Vector2d reported = factor * (1.0 + scale_error_ - options_.slip_per_m_s * v) * t;
  if (d > 0.0) {
    const Eigen::Vector2d along = t / d;
    const Eigen::Vector2d across(-along.y(), along.x());
    const double sigma_t = options_.translation_noise_m_per_sqrt_m * sqrt_d;
    reported += sigma_t * z_along * along + (sigma_t * z_across - options_.lateral_slip_s * v * turn) * across;
  }
  const double rotation = (1.0 + yaw_scale_) * turn + heading_bias_ * d +
                          options_.heading_walk_rad_per_sqrt_m * sqrt_d * z_walk +
                          options_.yaw_noise_rad_per_sqrt_rad * std::sqrt(std::abs(turn)) * z_yaw;
  return geo::Pose2(reported, rotation);
}

double OdometryModel::CorruptSpeed(double true_speed_m_s) {
  const double z = random::StandardNormalPair(speed_rng_).first;
  if (true_speed_m_s == 0.0) return 0.0;
  const double r = true_speed_m_s * (1.0 + speed_bias_) + options_.speed_noise_m_s * z;
  return (r > 0) == (true_speed_m_s > 0) ? r : 0.0;
}

}  // namespace altpilot::sim
