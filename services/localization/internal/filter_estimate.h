#ifndef ALTPILOT_SERVICES_LOCALIZATION_INTERNAL_FILTER_ESTIMATE_H_
#define ALTPILOT_SERVICES_LOCALIZATION_INTERNAL_FILTER_ESTIMATE_H_

#include <vector>

#include <Eigen/Core>

#include "common/geo/se2.h"
#include "services/localization/localization_types.h"

namespace altpilot::localization::internal {

// Weighted moments of a normalized particle set (map frame).
struct Moments {
  geo::Pose2 mean;                                      // θ: circular mean atan2(Σw sinθ, Σw cosθ)
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // (x, y, θ), θ differences wrapped to [-π, π)
  double position_variance_m2 = 0;                      // trace of the (x, y) block
  double heading_sd_rad = 0;                            // circular sd sqrt(−2 ln R̄), R̄ the mean resultant length
  double scale = 1;                                     // weighted mean odometry-to-map scale
};
Moments ComputeMoments(const std::vector<Particle>& particles);

// Component-wise weighted median of the particle positions (x and y each the smallest value whose
// cumulative weight reaches half the total): the paper's convergence statistic, robust to a few far
// particles where the mean is not. (0, 0) for an empty or weightless set.
Eigen::Vector2d WeightedMedianPosition(const std::vector<Particle>& particles);

// `count` particles chosen by systematic sampling of the weights with a fixed offset (so it is
// deterministic and const); the whole set when it has at most `count` particles.
std::vector<Particle> SystematicSubsample(const std::vector<Particle>& particles, int count);

}  // namespace altpilot::localization::internal

#endif  // ALTPILOT_SERVICES_LOCALIZATION_INTERNAL_FILTER_ESTIMATE_H_
