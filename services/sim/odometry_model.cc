#include "services/sim/odometry_model.h"

#include <cmath>
#include <utility>

#include "absl/strings/str_cat.h"
#include "common/random.h"

// The drift model. For a true increment Δ = (t, θ) in the vehicle frame at its start, with
// d = ‖t‖, u = t / d and u⊥ = u rotated by +90°:
//
//   t_reported = (1 + s) t + n_a u + n_c u⊥,   n_a, n_c ~ N(0, σ_t² d)
//   θ_reported = θ + b d + w,                   w ~ N(0, σ_w² d)
//
// where the scale error s ~ N(0, scale_error_sigma²) and the heading bias b ~
// N(0, heading_bias_sigma²) are drawn once per run. Variances proportional to d make the noise a
// random walk in distance: the accumulated error does not depend on how finely the trajectory is
// cut into increments (variance after D meters: σ² D). A stationary vehicle (d = 0) gets its
// rotation reported exactly.
//
// Why these defaults. A good LiDAR odometry (LOAM, KISS-ICP) drifts about 0.5–2 % of the distance
// traveled; most of it is a consistent bias (scale from the scan geometry, yaw from extrinsic
// misalignment and asymmetric scenes), not white noise:
//   scale_error_sigma = 0.01: a 1 % length error, ~1 m along-track per 100 m.
//   heading_bias_sigma = 2e-4 rad/m: ~1.1° of heading per 100 m. A constant yaw rate per meter
//     bends the path into a circle; the lateral error grows as b D² / 2, i.e. 1 m after 100 m,
//     4 m after 200 m, 9 m after 300 m for a one-sigma bias.
//   heading_walk = 1e-3 rad/√m: heading σ of 0.01 rad after 100 m, lateral σ ≈ σ_w D^{3/2} / √3
//     ≈ 0.6 m after 100 m; it makes runs with the same bias differ.
//   translation_noise = 0.01 m/√m: 0.1 m after 100 m, the per-scan registration jitter.
// Together dead reckoning drifts meters per hundred meters, the order of the paper's DeadReck APE
// of 10–23 m on its short CARLA routes: a localizer cannot succeed by integrating odometry alone.

namespace altpilot::sim {
namespace {

// Separates this model's random stream from others seeded with the same run seed.
constexpr uint64_t kOdometryStream = 0x6f646f6d65747279ULL;  // "odometry"

absl::Status CheckOption(const char* field, double value) {
  if (!std::isfinite(value) || value < 0.0) {
    return absl::InvalidArgumentError(
        absl::StrCat("odometry option ", field, " = ", value, " must be finite and >= 0"));
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status ValidateOdometryOptions(const OdometryOptions& options) {
  if (auto s = CheckOption("scale_error_sigma", options.scale_error_sigma); !s.ok()) return s;
  if (!(std::abs(options.scale_error_bias) <= 0.5)) {
    return absl::InvalidArgumentError(
        absl::StrCat("odometry scale_error_bias ", options.scale_error_bias, " must be in [-0.5, 0.5]"));
  }
  if (auto s = CheckOption("heading_bias_sigma_rad_per_m", options.heading_bias_sigma_rad_per_m); !s.ok()) return s;
  if (auto s = CheckOption("heading_walk_rad_per_sqrt_m", options.heading_walk_rad_per_sqrt_m); !s.ok()) return s;
  return CheckOption("translation_noise_m_per_sqrt_m", options.translation_noise_m_per_sqrt_m);
}

// Precondition: `options` valid. The per-run errors are the first draws of the stream, so they
// depend on the seed only.
OdometryModel::OdometryModel(const OdometryOptions& options, uint64_t seed)
    : options_(options), rng_(random::SplitMix64(seed ^ random::SplitMix64(kOdometryStream))) {
  const auto [z_scale, z_bias] = random::StandardNormalPair(rng_);
  scale_error_ = options_.scale_error_bias + options_.scale_error_sigma * z_scale;
  heading_bias_ = options_.heading_bias_sigma_rad_per_m * z_bias;
}

geo::Pose2 OdometryModel::Corrupt(const geo::Pose2& true_delta) {
  // Two Box–Muller pairs per call whatever the increment, so the stream stays aligned across runs.
  const auto [z_along, z_across] = random::StandardNormalPair(rng_);
  const double z_walk = random::StandardNormalPair(rng_).first;

  const Eigen::Vector2d& t = true_delta.translation();
  const double d = t.norm();
  const double sqrt_d = std::sqrt(d);
  Eigen::Vector2d reported = (1.0 + scale_error_) * t;
  if (d > 0.0) {
    const Eigen::Vector2d along = t / d;
    const Eigen::Vector2d across(-along.y(), along.x());
    const double sigma_t = options_.translation_noise_m_per_sqrt_m * sqrt_d;
    reported += sigma_t * z_along * along + sigma_t * z_across * across;
  }
  const double rotation =
      true_delta.theta() + heading_bias_ * d + options_.heading_walk_rad_per_sqrt_m * sqrt_d * z_walk;
  return geo::Pose2(reported, rotation);
}

}  // namespace altpilot::sim
