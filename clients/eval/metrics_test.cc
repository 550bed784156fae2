#include "clients/eval/metrics.h"

#include <gtest/gtest.h>

namespace altpilot::eval {
namespace {

const std::vector<Eigen::Vector2d> kLandmarks = {{0, 0}, {10, 0}, {20, 0}, {30, 0}, {40, 0}, {50, 0}};

TEST(Metrics, NearestLandmarksAreSortedByDistance) {
  const auto n = NearestLandmarks(kLandmarks, {21, 1}, 3);
  ASSERT_EQ(n.size(), 3u);
  EXPECT_EQ(n[0], 2);
  EXPECT_EQ(n[1], 3);
  EXPECT_EQ(n[2], 1);
  EXPECT_EQ(NearestLandmarks(kLandmarks, {0, 0}, 100).size(), kLandmarks.size());
}

TEST(Metrics, RecallIsTheJaccardSimilarityOfTheNearestSets) {
  EXPECT_DOUBLE_EQ(*RecallAtK(kLandmarks, {20, 0}, {20.5, 0}, 1), 1.0);
  EXPECT_DOUBLE_EQ(*RecallAtK(kLandmarks, {0, 0}, {50, 0}, 1), 0.0);
  // Truth near 0 → {0, 10, 20}; estimate near 10 (at 11) → {10, 20, 0}: the same set.
  EXPECT_DOUBLE_EQ(*RecallAtK(kLandmarks, {1, 0}, {11, 0}, 3), 1.0);
  // Truth at 0 → {0, 10, 20}; estimate at 31 → {30, 40, 20}: one shared of five.
  EXPECT_DOUBLE_EQ(*RecallAtK(kLandmarks, {0, 0}, {31, 0}, 3), 1.0 / 5.0);
  EXPECT_FALSE(RecallAtK({}, {0, 0}, {0, 0}, 1).has_value());
}

TEST(Metrics, DclrIsTheDistanceToTheTruthsLandmarkBeyondR) {
  // The landmark nearest the truth (21, 0) is (20, 0); the estimate is 12 m from it.
  EXPECT_DOUBLE_EQ(*Dclr(kLandmarks, {21, 0}, {32, 0}, 5), 7.0);
  EXPECT_DOUBLE_EQ(*Dclr(kLandmarks, {21, 0}, {32, 0}, 20), 0.0);
  EXPECT_FALSE(Dclr({}, {0, 0}, {0, 0}, 5).has_value());
}

TickSample Tick(double distance, Eigen::Vector2d truth, Eigen::Vector2d mean, double variance, uint64_t updates,
                Health health = Health::kOther) {
  TickSample t;
  t.distance_m = distance;
  t.truth = truth;
  t.mean = mean;
  t.variance_m2 = variance;
  t.updates = updates;
  t.health = health;
  return t;
}

TEST(Metrics, ConvergenceNeedsTheMedianCloseTheSpreadTightAndFiveUpdatesAndTenMeters) {
  RunMetrics m(kLandmarks);
  // Ticks 0–3: close and tight from the first update (a collapse onto a lucky pose), but fewer
  // than 5 updates or 10 m: not convergence. Tick 4: 5 updates, 8 m: still too early. Tick 5:
  // 10 m, but the median is 6 m off (the mean is close). Tick 6: the median 2 m off: converged.
  for (int i = 0; i < 5; ++i) m.Add(Tick(2.0 * i, {21, 0}, {21.5, 0}, 1, i + 1));
  TickSample far = Tick(10, {21, 0}, {21.5, 0}, 1, 6);
  far.median = Eigen::Vector2d(27, 0);
  m.Add(far);
  EXPECT_FALSE(m.converge_m().has_value());
  TickSample close = Tick(12, {21, 0}, {30, 0}, 1, 7);
  close.median = Eigen::Vector2d(23, 0);
  m.Add(close);
  ASSERT_TRUE(m.converge_m().has_value());
  EXPECT_DOUBLE_EQ(*m.converge_m(), 12.0);
  m.Add(Tick(14, {21, 0}, {21, 0}, 1, 8));
  RunRecord all, after;
  m.Fill(false, &all);
  m.Fill(true, &after);
  EXPECT_EQ(all.converged, std::optional<bool>(true));
  EXPECT_NEAR(*all.ape_m, (0.5 * 6 + 9 + 0) / 8.0, 1e-9);
  EXPECT_NEAR(*after.ape_m, 4.5, 1e-9) << "from the converged tick on";
  EXPECT_NEAR(*all.ape_median_m, 0.5, 1e-9);
  EXPECT_NEAR(*all.max_error_m, 9.0, 1e-9);
  EXPECT_EQ(all.trace.size(), 8u);
  EXPECT_DOUBLE_EQ(all.distance_m, 14.0);
}

TEST(Metrics, ARunThatNeverConvergesIsCensored) {
  RunMetrics m(kLandmarks);
  for (int i = 0; i < 20; ++i) m.Add(Tick(i, {0, 0}, {30, 0}, 1.0, i + 1));
  EXPECT_FALSE(m.converge_m().has_value());
  RunRecord r;
  m.Fill(true, &r);
  EXPECT_FALSE(r.ape_m.has_value()) << "after-convergence metrics do not exist without convergence";
  EXPECT_FALSE(r.converge_m.has_value());
  EXPECT_EQ(r.converged, std::optional<bool>(false));
  EXPECT_DOUBLE_EQ(r.distance_m, 19.0) << "censored at the distance driven";
}

TEST(Metrics, TheNinetyFivePercentEllipseUsesTheFullCovariance) {
  Eigen::Matrix2d c;
  c << 4, 0, 0, 1;  // σx = 2, σy = 1
  EXPECT_TRUE(InsideEllipse95({4.8, 0}, {0, 0}, c));   // (4.8/2)² = 5.76 ≤ 5.991
  EXPECT_FALSE(InsideEllipse95({0, 2.5}, {0, 0}, c));  // 2.5² = 6.25
  Eigen::Matrix2d corr;
  corr << 1, 0.9, 0.9, 1;  // long along (1, 1), thin along (1, −1)
  EXPECT_TRUE(InsideEllipse95({2, 2}, {0, 0}, corr));
  EXPECT_FALSE(InsideEllipse95({1, -1}, {0, 0}, corr));
  EXPECT_FALSE(InsideEllipse95({0.1, 0}, {0, 0}, Eigen::Matrix2d::Zero())) << "a point estimate is not a region";
}

TEST(Metrics, ConsistencyCountsTicksInsideAndConfidentlyWrong) {
  RunMetrics m(kLandmarks);
  m.Add(Tick(0, {0, 0}, {1, 0}, 2, 1, Health::kLocalized));      // inside (σ² 1 per axis, d² = 1)
  m.Add(Tick(1, {0, 0}, {12, 0}, 2, 2, Health::kLocalized));     // outside, LOCALIZED 12 m off
  m.Add(Tick(2, {0, 0}, {12, 0}, 400, 3, Health::kOther));       // inside a wide ellipse, not confident
  m.Add(Tick(3, {0, 0}, {40, 0}, 2, 4, Health::kLost));          // outside, LOST
  RunRecord r;
  m.Fill(false, &r);
  EXPECT_DOUBLE_EQ(*r.inside_95_pct, 50.0);
  EXPECT_DOUBLE_EQ(*r.confident_wrong_ticks, 1.0);
  EXPECT_TRUE(r.went_lost);
}

TEST(Metrics, TruthDclrMeasuresTheLandmarkSpacing) {
  RunMetrics m(kLandmarks);  // landmarks every 10 m on the x axis
  m.Add(Tick(0, {5, 25}, {5, 25}, 1, 1));  // nearest landmark ≈ 25.5 m away
  RunRecord r;
  m.Fill(false, &r);
  EXPECT_NEAR(*r.truth_dclr_10_m, std::hypot(5.0, 25.0) - 10, 1e-3);
  EXPECT_NEAR(*r.dclr_10_m, *r.truth_dclr_10_m, 1e-9) << "a perfect estimate scores what the truth scores";
}

}  // namespace
}  // namespace altpilot::eval
