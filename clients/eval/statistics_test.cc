#include "clients/eval/statistics.h"

#include <cmath>

#include <gtest/gtest.h>

namespace altpilot::eval {
namespace {

TEST(Statistics, MedianOfOddAndEvenCounts) {
  EXPECT_DOUBLE_EQ(*Median({3, 1, 2}), 2.0);
  EXPECT_DOUBLE_EQ(*Median({4, 1, 3, 2}), 2.5);
  EXPECT_FALSE(Median({}).has_value());
}

TEST(Statistics, BootstrapCiIsSeededAndCoversTheMedian) {
  std::vector<double> v;
  for (int i = 1; i <= 30; ++i) v.push_back(i);  // median 15.5
  const auto a = BootstrapMedianCi(v, 2000, 7), b = BootstrapMedianCi(v, 2000, 7);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->lo, b->lo);
  EXPECT_EQ(a->hi, b->hi);
  EXPECT_LT(a->lo, 15.5);
  EXPECT_GT(a->hi, 15.5);
  // The median of 30 uniform ranks has a standard error of about 2.7: the interval is a few
  // ranks wide on each side, not the whole range.
  EXPECT_GT(a->lo, 8.0);
  EXPECT_LT(a->hi, 23.0);
  const auto one = BootstrapMedianCi({4.0});
  EXPECT_EQ(one->lo, 4.0);
  EXPECT_EQ(one->hi, 4.0);
  EXPECT_FALSE(BootstrapMedianCi({}).has_value());
}

TEST(Statistics, WilcoxonNormalApproximationWithTiesMatchesTheTextbook) {
  // Wikipedia's worked example (10 pairs, one zero difference dropped, one tie): W+ = 27,
  // W− = 18; normal approximation with tie and continuity correction: z = 4 / sqrt(71.125),
  // two-sided p = 0.6353.
  const auto r = WilcoxonSignedRank({15, -7, 5, 20, 0, -9, 17, -12, 5, -10});
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->n, 9);
  EXPECT_DOUBLE_EQ(r->w_plus, 27.0);
  EXPECT_DOUBLE_EQ(r->w_minus, 18.0);
  EXPECT_FALSE(r->exact);
  EXPECT_NEAR(r->p, 0.6353, 5e-4);
}

TEST(Statistics, WilcoxonExactForSmallSamplesWithoutTies) {
  // n = 10, negative ranks 1, 3, 4 → W− = 8: the two-sided critical value at α = 0.05 in the
  // tables; P(W ≤ 8) = 25/1024, so p = 50/1024.
  const auto r = WilcoxonSignedRank({-1, 2, -3, -4, 5, 6, 7, 8, 9, 10});
  ASSERT_TRUE(r.has_value());
  EXPECT_TRUE(r->exact);
  EXPECT_DOUBLE_EQ(r->w_minus, 8.0);
  EXPECT_DOUBLE_EQ(r->w_plus, 47.0);
  EXPECT_DOUBLE_EQ(r->p, 50.0 / 1024.0);
  // All ten the same sign: p = 2/1024.
  EXPECT_DOUBLE_EQ(WilcoxonSignedRank({1, 2, 3, 4, 5, 6, 7, 8, 9, 10})->p, 2.0 / 1024.0);
  EXPECT_FALSE(WilcoxonSignedRank({0, 0}).has_value());
}

TEST(Statistics, KaplanMeierMatchesAHandComputedExample) {
  // Converged at 10, 30, 40, 60 m; censored at 20 and 50 m. S(10) = 5/6, S(30) = 5/6 · 3/4 =
  // 0.625, S(40) = 0.625 · 2/3 = 0.4167 (≤ 0.5: the median), S(60) = 0.
  const std::vector<Censored> s = {{10, true}, {20, false}, {30, true}, {40, true}, {50, false}, {60, true}};
  const auto km = KaplanMeier(s);
  ASSERT_EQ(km.size(), 4u);
  EXPECT_NEAR(km[0].survival, 5.0 / 6.0, 1e-12);
  EXPECT_NEAR(km[1].survival, 0.625, 1e-12);
  EXPECT_NEAR(km[2].survival, 0.625 * 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(km[3].survival, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(*KaplanMeierMedian(s), 40.0);
  EXPECT_DOUBLE_EQ(*ShareWithin(s, 35), 2.0 / 6.0);
  // Most runs censored: no median (a mean over the converged ones would claim 10 m).
  EXPECT_FALSE(KaplanMeierMedian({{10, true}, {300, false}, {400, false}}).has_value());
}

}  // namespace
}  // namespace altpilot::eval
