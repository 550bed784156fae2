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

TEST(Metrics, RunMetricsAverageAndFindConvergence) {
  RunMetrics m(kLandmarks, ConvergenceOptions{5, 10, 3});
  // 4 ticks far off, then 6 ticks within 1 m and tight, with one loose tick in the middle of the
  // first streak: the streak that lasts starts at tick 6 (distance 6).
  const double err[] = {100, 80, 60, 40, 1, 1, 1, 1, 1, 1};
  const double var[] = {1e4, 1e4, 1e4, 1e4, 1, 50, 1, 1, 1, 1};
  for (int i = 0; i < 10; ++i) m.Add(i, {21, 0}, {21 + err[i], 0}, var[i]);
  ASSERT_TRUE(m.converge_m().has_value());
  EXPECT_DOUBLE_EQ(*m.converge_m(), 6.0);
  RunRecord all, after;
  m.Fill(false, &all);
  m.Fill(true, &after);
  EXPECT_NEAR(*all.ape_m, (100 + 80 + 60 + 40 + 6) / 10.0, 1e-9);
  EXPECT_NEAR(*after.ape_m, 1.0, 1e-9);
  EXPECT_EQ(all.trace.size(), 10u);
  EXPECT_DOUBLE_EQ(all.distance_m, 9.0);
  EXPECT_NEAR(all.trace[5].sigma_m, std::sqrt(50.0), 1e-9);
  EXPECT_NEAR(*after.recall_at_1, 1.0, 1e-9);
}

TEST(Metrics, ARunThatNeverConvergesHasNoConvergenceDistance) {
  RunMetrics m(kLandmarks);
  for (int i = 0; i < 20; ++i) m.Add(i, {0, 0}, {30, 0}, 1.0);
  EXPECT_FALSE(m.converge_m().has_value());
  RunRecord r;
  m.Fill(true, &r);
  EXPECT_FALSE(r.ape_m.has_value()) << "after-convergence metrics do not exist without convergence";
  EXPECT_FALSE(r.converge_m.has_value());
}

}  // namespace
}  // namespace altpilot::eval
