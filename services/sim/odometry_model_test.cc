#include "services/sim/odometry_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <iostream>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace altpilot::sim {
namespace {

struct Moments {
  double mean = 0.0;
  double stddev = 0.0;
};

Moments MeanStd(const std::vector<double>& xs) {
  double sum = 0.0, sum_sq = 0.0;
  for (double x : xs) sum += x;
  const double mean = sum / xs.size();
  for (double x : xs) sum_sq += (x - mean) * (x - mean);
  return {mean, std::sqrt(sum_sq / (xs.size() - 1))};
}

OdometryOptions Only(double scale, double bias, double walk, double translation) {
  OdometryOptions o = OdometryOptions::Perfect();
  o.scale_error_sigma = scale;
  o.heading_bias_sigma_rad_per_m = bias;
  o.heading_walk_rad_per_sqrt_m = walk;
  o.translation_noise_m_per_sqrt_m = translation;
  return o;
}

TEST(OdometryModel, ZeroOptionsReportTheTruth) {
  OdometryModel model(Only(0, 0, 0, 0), 42);
  EXPECT_EQ(model.scale_error(), 0.0);
  EXPECT_EQ(model.heading_bias_rad_per_m(), 0.0);
  for (const geo::Pose2& delta : {geo::Pose2(1.5, 0.1, 0.05), geo::Pose2(0, 0, -0.3), geo::Pose2(-0.2, 2.0, 3.0)}) {
    const geo::Pose2 r = model.Corrupt(delta);
    EXPECT_EQ(r.x(), delta.x());
    EXPECT_EQ(r.y(), delta.y());
    EXPECT_NEAR(r.theta(), delta.theta(), 1e-15);
  }
}

TEST(OdometryModel, PerRunErrorsHaveTheirSigmaOverSeeds) {
  const OdometryOptions options;  // defaults
  std::vector<double> scales, biases;
  for (uint64_t seed = 0; seed < 4000; ++seed) {
    const OdometryModel model(options, seed);
    scales.push_back(model.scale_error());
    biases.push_back(model.heading_bias_rad_per_m());
  }
  const Moments s = MeanStd(scales), b = MeanStd(biases);
  // Standard error of the mean: σ / √4000 ≈ 0.016 σ; of the std: ≈ 0.011 σ.
  EXPECT_NEAR(s.mean, 0.0, 0.05 * options.scale_error_sigma);
  EXPECT_NEAR(s.stddev, options.scale_error_sigma, 0.1 * options.scale_error_sigma);
  EXPECT_NEAR(b.mean, 0.0, 0.05 * options.heading_bias_sigma_rad_per_m);
  EXPECT_NEAR(b.stddev, options.heading_bias_sigma_rad_per_m, 0.1 * options.heading_bias_sigma_rad_per_m);
  std::cout << "scale error over seeds: mean " << s.mean << " std " << s.stddev << "; heading bias: mean " << b.mean
            << " std " << b.stddev << "\n";
}

TEST(OdometryModel, SameSeedSameDrift) {
  OdometryModel a(OdometryOptions(), 9), b(OdometryOptions(), 9), c(OdometryOptions(), 10);
  EXPECT_EQ(a.scale_error(), b.scale_error());
  EXPECT_NE(a.scale_error(), c.scale_error());
  for (int i = 0; i < 10; ++i) {
    const geo::Pose2 ra = a.Corrupt(geo::Pose2(1, 0, 0.01)), rb = b.Corrupt(geo::Pose2(1, 0, 0.01));
    EXPECT_EQ(ra.x(), rb.x());
    EXPECT_EQ(ra.theta(), rb.theta());
  }
}

// A 10 km straight drive in 0.5 m increments: the accumulated heading error per meter is the
// run's bias (the walk adds σ_w / √D = 1e-5 rad/m), and the reported length is (1 + s) D (no
// failures and no slip here: their own tests follow).
TEST(OdometryModel, LongStraightDriveRecoversBiasAndScale) {
  OdometryOptions options;
  options.failure_rate_per_km = 0;
  options.slip_per_m_s = 0;
  for (uint64_t seed : {1, 2, 3, 4, 5}) {
    OdometryModel model(options, seed);
    const double step = 0.5, distance = 10000.0;
    double heading_error = 0.0, reported_length = 0.0;
    for (int i = 0; i < static_cast<int>(distance / step); ++i) {
      const geo::Pose2 r = model.Corrupt(geo::Pose2(step, 0.0, 0.0));
      heading_error += r.theta();
      reported_length += r.x();  // along the true motion
    }
    const double walk_per_m = options.heading_walk_rad_per_sqrt_m / std::sqrt(distance);
    EXPECT_NEAR(heading_error / distance, model.heading_bias_rad_per_m(), 4 * walk_per_m) << "seed " << seed;
    // Along-track noise: σ_t √D = 1 m over 10 km.
    EXPECT_NEAR(reported_length / distance - 1.0, model.scale_error(), 4 * 1.0 / distance + 1e-5) << "seed " << seed;
    std::cout << "seed " << seed << ": heading error/m " << heading_error / distance << " vs bias "
              << model.heading_bias_rad_per_m() << "; length ratio - 1 " << reported_length / distance - 1.0
              << " vs scale " << model.scale_error() << "\n";
  }
}

// Variance of the accumulated error after D meters is σ² D whatever the increment length.
TEST(OdometryModel, NoiseVarianceGrowsLinearlyWithDistance) {
  const OdometryOptions options = Only(0, 0, 1e-3, 0.01);
  const int runs = 3000;
  for (const auto& [distance, step] : {std::pair{10.0, 0.5}, std::pair{40.0, 0.5}, std::pair{40.0, 4.0}}) {
    std::vector<double> heading, along, across;
    for (int run = 0; run < runs; ++run) {
      OdometryModel model(options, 1000 + run);
      double h = 0.0, a = 0.0, c = 0.0;
      for (int i = 0; i < static_cast<int>(distance / step); ++i) {
        const geo::Pose2 r = model.Corrupt(geo::Pose2(step, 0.0, 0.0));
        h += r.theta();
        a += r.x() - step;
        c += r.y();
      }
      heading.push_back(h);
      along.push_back(a);
      across.push_back(c);
    }
    const double var_h = std::pow(MeanStd(heading).stddev, 2), var_a = std::pow(MeanStd(along).stddev, 2),
                 var_c = std::pow(MeanStd(across).stddev, 2);
    const double want_h = std::pow(options.heading_walk_rad_per_sqrt_m, 2) * distance;
    const double want_t = std::pow(options.translation_noise_m_per_sqrt_m, 2) * distance;
    // Relative standard error of a variance from 3000 samples: √(2/3000) ≈ 2.6 %.
    EXPECT_NEAR(var_h / want_h, 1.0, 0.1) << distance << " m in " << step << " m steps";
    EXPECT_NEAR(var_a / want_t, 1.0, 0.1);
    EXPECT_NEAR(var_c / want_t, 1.0, 0.1);
    std::cout << distance << " m in " << step << " m steps: heading var/expected " << var_h / want_h << ", along "
              << var_a / want_t << ", across " << var_c / want_t << "\n";
  }
}

TEST(OdometryModel, NoiseFollowsTheDirectionOfMotion) {
  // Pure scale: a diagonal increment is stretched along itself.
  OdometryModel model(Only(0.05, 0, 0, 0), 3);
  const geo::Pose2 r = model.Corrupt(geo::Pose2(3.0, 4.0, 0.0));
  EXPECT_NEAR(r.x() / r.y(), 0.75, 1e-12);
  EXPECT_NEAR(r.translation().norm(), 5.0 * (1.0 + model.scale_error()), 1e-12);
}

TEST(OdometryModel, StationaryRotationIsExactWithoutYawErrors) {
  OdometryOptions options;
  options.yaw_scale_sigma = options.yaw_noise_rad_per_sqrt_rad = 0;
  OdometryModel model(options, 5);
  const geo::Pose2 r = model.Corrupt(geo::Pose2(0, 0, 0.2));
  EXPECT_EQ(r.x(), 0.0);
  EXPECT_EQ(r.y(), 0.0);
  EXPECT_NEAR(r.theta(), 0.2, 1e-15);
}

// The yaw error is proportional to the angle turned: a run's gain error g makes every turn come
// out (1 + g) times the truth, so the error of a 180° turn is twice that of a 90° turn, and
// driving straight adds none of it.
TEST(OdometryModel, YawErrorIsProportionalToTheAngleTurned) {
  OdometryOptions options = OdometryOptions::Perfect();
  options.yaw_scale_sigma = 0.03;
  std::vector<double> gains;
  for (uint64_t seed = 1; seed <= 2000; ++seed) {
    OdometryModel model(options, seed);
    double err90 = 0, err180 = 0;
    for (int i = 0; i < 10; ++i) err90 += model.Corrupt(geo::Pose2(0.5, 0.0, M_PI / 20)).theta() - M_PI / 20;
    for (int i = 0; i < 20; ++i) err180 += model.Corrupt(geo::Pose2(0.5, 0.0, M_PI / 20)).theta() - M_PI / 20;
    const double straight = model.Corrupt(geo::Pose2(5.0, 0.0, 0.0)).theta();
    ASSERT_NEAR(err180, 2 * err90, 1e-9) << "seed " << seed;
    ASSERT_NEAR(err90, model.yaw_scale_error() * M_PI / 2, 1e-9);
    ASSERT_EQ(straight, 0.0);
    gains.push_back(model.yaw_scale_error());
  }
  EXPECT_NEAR(MeanStd(gains).stddev, 0.03, 0.003);
  // With the white part, the error variance grows with the angle turned (σ_y² |θ|).
  options = OdometryOptions::Perfect();
  options.yaw_noise_rad_per_sqrt_rad = 0.02;
  for (double total : {M_PI / 2, 2 * M_PI}) {
    std::vector<double> errors;
    for (uint64_t seed = 1; seed <= 2000; ++seed) {
      OdometryModel model(options, seed);
      double e = 0;
      for (int i = 0; i < 20; ++i) e += model.Corrupt(geo::Pose2(0.5, 0.0, total / 20)).theta() - total / 20;
      errors.push_back(e);
    }
    EXPECT_NEAR(std::pow(MeanStd(errors).stddev, 2) / (0.02 * 0.02 * total), 1.0, 0.1) << total;
  }
}

// Slip: the faster, the shorter the reported distance; sideways to the outside of a turn.
TEST(OdometryModel, SlipGrowsWithSpeed) {
  OdometryOptions options = OdometryOptions::Perfect();
  options.slip_per_m_s = 0.002;
  options.lateral_slip_s = 0.05;
  OdometryModel model(options, 1);
  const geo::Pose2 slow = model.Corrupt(geo::Pose2(0.2, 0.0, 0.0), 0.1);  // 2 m/s
  const geo::Pose2 fast = model.Corrupt(geo::Pose2(1.5, 0.0, 0.0), 0.1);  // 15 m/s
  EXPECT_NEAR(slow.x(), 0.2 * (1 - 0.004), 1e-12);
  EXPECT_NEAR(fast.x(), 1.5 * (1 - 0.03), 1e-12);
  const geo::Pose2 left_turn = model.Corrupt(geo::Pose2(1.0, 0.0, 0.1), 0.1);  // 10 m/s
  EXPECT_NEAR(left_turn.y(), -0.05 * 10 * 0.1, 1e-12);  // to the right: outside of a left turn
}

TEST(OdometryModel, ReportedSpeedHasBiasAndNoise) {
  OdometryOptions options = OdometryOptions::Perfect();
  options.speed_bias_sigma = 0.02;
  options.speed_noise_m_s = 0.1;
  OdometryModel model(options, 17);
  EXPECT_EQ(model.CorruptSpeed(0.0), 0.0);
  std::vector<double> readings;
  for (int i = 0; i < 4000; ++i) readings.push_back(model.CorruptSpeed(10.0));
  const Moments m = MeanStd(readings);
  EXPECT_NEAR(m.mean, 10.0 * (1 + model.speed_bias()), 0.01);
  EXPECT_NEAR(m.stddev, 0.1, 0.01);
  EXPECT_NE(model.speed_bias(), 0.0);
}

// Failures: at a rate per km, lasting 1–2 s, with the translation under-reported meanwhile.
TEST(OdometryModel, ShortFailuresUnderReportTranslation) {
  OdometryOptions options = OdometryOptions::Perfect();
  options.failure_rate_per_km = 5;
  options.failure_min_s = 1.0;
  options.failure_max_s = 2.0;
  options.failure_translation_factor = 0.2;
  OdometryModel model(options, 3);
  int failures = 0, failing_ticks = 0, run = 0, longest = 0;
  const double dt = 0.1, step = 1.0;  // 10 m/s for 200 km
  for (int i = 0; i < 200000; ++i) {
    const geo::Pose2 r = model.Corrupt(geo::Pose2(step, 0.0, 0.0), dt);
    if (model.failing()) {
      EXPECT_NEAR(r.x(), 0.2 * step, 1e-12);
      failures += run == 0;
      ++failing_ticks;
      longest = std::max(longest, ++run);
    } else {
      EXPECT_NEAR(r.x(), step, 1e-12);
      run = 0;
    }
  }
  // 5 per km over the 200 km less the distance driven while failing (no new failure then):
  // 0.005 per tick over 200000 − 15.5 F ticks gives F ≈ 930 (σ ≈ 30).
  EXPECT_NEAR(failures, 930, 100);
  EXPECT_LE(longest, 21);
  EXPECT_NEAR(static_cast<double>(failing_ticks) / failures, 15.0, 1.5);  // mean 1.5 s at 0.1 s
}

TEST(ValidateOdometryOptions, RejectsNegativeAndNonFinite) {
  EXPECT_TRUE(ValidateOdometryOptions(OdometryOptions()).ok());
  EXPECT_TRUE(ValidateOdometryOptions(Only(0, 0, 0, 0)).ok());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(ValidateOdometryOptions(Only(-0.01, 0, 0, 0)).code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(ValidateOdometryOptions(Only(0, nan, 0, 0)).code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(ValidateOdometryOptions(Only(0, 0, std::numeric_limits<double>::infinity(), 0)).code(),
            absl::StatusCode::kInvalidArgument);
  const absl::Status s = ValidateOdometryOptions(Only(0, 0, 0, -1));
  EXPECT_NE(std::string(s.message()).find("translation_noise_m_per_sqrt_m"), std::string::npos);
  OdometryOptions o;
  o.failure_min_s = 3;
  o.failure_max_s = 2;
  EXPECT_EQ(ValidateOdometryOptions(o).code(), absl::StatusCode::kInvalidArgument);
  o = OdometryOptions();
  o.yaw_scale_sigma = -1;
  EXPECT_NE(std::string(ValidateOdometryOptions(o).message()).find("yaw_scale_sigma"), std::string::npos);
}

}  // namespace
}  // namespace altpilot::sim
