#include "services/sim/map_corruption.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <vector>

namespace altpilot::sim {
namespace {

struct World {
  std::vector<Eigen::Vector2d> positions;
  std::vector<std::string> tags;
};

// n objects on a spiral with kinds cycling through `kinds`.
World MakeWorld(int n, const std::vector<std::string>& kinds = {"bench", "pole", "stop sign", "tree"}) {
  World w;
  for (int i = 0; i < n; ++i) {
    const double a = 0.7 * i, r = 5.0 + 3.0 * i;
    w.positions.emplace_back(r * std::cos(a), r * std::sin(a));
    w.tags.push_back(kinds[i % kinds.size()]);
  }
  return w;
}

// The map without its realism (every object mapped, no click noise), so counts and positions
// are those of the false negatives / positives alone.
CorruptionOptions Opts(double fn, double fp, uint64_t seed = 7) {
  CorruptionOptions o;
  o.oracle_map = true;
  o.false_negative_pct = fn;
  o.false_positive_pct = fp;
  o.seed = seed;
  return o;
}

std::set<int> KeptObjects(const CorruptedLandmarks& c) {
  std::set<int> kept;
  for (const auto& l : c.landmarks) kept.insert(l.world_object);
  return kept;
}

std::set<int> FalsePositiveObjects(const CorruptedLandmarks& c) {
  std::set<int> fp;
  for (const auto& l : c.landmarks) {
    if (l.false_positive) fp.insert(l.world_object);
  }
  return fp;
}

TEST(CorruptLandmarks, CountsAreExact) {
  const World w = MakeWorld(37);
  for (uint64_t seed : {1, 2, 3}) {
    const auto c = CorruptLandmarks(w.positions, w.tags, CorruptionTransform(), Opts(30, 20, seed));
    ASSERT_TRUE(c.ok()) << c.status();
    EXPECT_EQ(c->false_negatives, 11);  // round(11.1)
    EXPECT_EQ(c->false_positives, 7);   // round(7.4)
    EXPECT_EQ(c->landmarks.size(), 26u);
    EXPECT_EQ(FalsePositiveObjects(*c).size(), 7u);
    EXPECT_EQ(KeptObjects(*c).size(), 26u);
  }
  const auto half = CorruptLandmarks(w.positions, w.tags, CorruptionTransform(), Opts(50, 50));
  ASSERT_TRUE(half.ok());
  EXPECT_EQ(half->false_negatives, 19);  // round(18.5), halves away from zero
  EXPECT_EQ(half->false_positives, 18);  // round(18.5) capped at the 18 that remain
  const auto none = CorruptLandmarks(w.positions, w.tags, CorruptionTransform(), Opts(0, 0));
  ASSERT_TRUE(none.ok());
  EXPECT_EQ(none->landmarks.size(), 37u);
  for (size_t i = 0; i < none->landmarks.size(); ++i) {
    EXPECT_EQ(none->landmarks[i].world_object, static_cast<int>(i));
    EXPECT_EQ(none->landmarks[i].tag, w.tags[i]);
    EXPECT_EQ(none->landmarks[i].position, w.positions[i]);
  }
}

TEST(CorruptLandmarks, FalsePositiveTagsDifferAndComeFromTheWorld) {
  const World w = MakeWorld(200);
  const std::set<std::string> kinds(w.tags.begin(), w.tags.end());
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    const auto c = CorruptLandmarks(w.positions, w.tags, CorruptionTransform(), Opts(10, 60, seed));
    ASSERT_TRUE(c.ok());
    EXPECT_EQ(c->false_positives, 120);
    for (const auto& l : c->landmarks) {
      const std::string& truth = w.tags[l.world_object];
      if (l.false_positive) {
        EXPECT_NE(l.tag, truth);
        EXPECT_TRUE(kinds.count(l.tag)) << l.tag;
      } else {
        EXPECT_EQ(l.tag, truth);
      }
    }
  }
}

TEST(CorruptLandmarks, SingleKindWorldUsesFallbackTags) {
  const World w = MakeWorld(30, {"bench"});
  const auto c = CorruptLandmarks(w.positions, w.tags, CorruptionTransform(), Opts(0, 50), {"bench", "fountain"});
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(c->false_positives, 15);
  for (const auto& l : c->landmarks) EXPECT_EQ(l.tag, l.false_positive ? "fountain" : "bench");

  const auto impossible = CorruptLandmarks(w.positions, w.tags, CorruptionTransform(), Opts(0, 50), {"bench"});
  EXPECT_EQ(impossible.status().code(), absl::StatusCode::kInvalidArgument);
}

TEST(CorruptLandmarks, ScaleLandmarksMovesAPointToOnePlusSTimesItsDistance) {
  CorruptionTransform t;
  t.center = Eigen::Vector2d(100.0, -50.0);
  t.scale = 1.0 + 15.0 / 100.0;
  const std::vector<Eigen::Vector2d> points = {t.center + Eigen::Vector2d(30.0, 40.0),
                                               t.center + Eigen::Vector2d(-7.0, 0.0), t.center};
  const std::vector<std::string> tags = {"pole", "tree", "bench"};
  CorruptionOptions o = Opts(0, 0);
  o.scale_pct = 15.0;
  o.scale_landmarks = true;
  const auto c = CorruptLandmarks(points, tags, t, o);
  ASSERT_TRUE(c.ok());
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector2d before = points[i] - t.center, after = c->landmarks[i].position - t.center;
    EXPECT_NEAR(after.norm(), 1.15 * before.norm(), 1e-9);
    if (before.norm() > 0) {
      EXPECT_NEAR(after.normalized().dot(before.normalized()), 1.0, 1e-12);
    }
  }
  // The pose form of the transform keeps the heading.
  const geo::Pose2 p = t.Apply(geo::Pose2(t.center + Eigen::Vector2d(10.0, 0.0), 0.4));
  EXPECT_NEAR(p.x(), t.center.x() + 11.5, 1e-9);
  EXPECT_NEAR(p.theta(), 0.4, 1e-15);
}

TEST(CorruptLandmarks, PositionNoiseHasItsSigma) {
  const World w = MakeWorld(5000);
  CorruptionOptions o = Opts(0, 0);
  o.landmark_noise_sigma_m = 0.5;
  const auto c = CorruptLandmarks(w.positions, w.tags, CorruptionTransform(), o);
  ASSERT_TRUE(c.ok());
  double sum = 0.0, sum_sq = 0.0;
  for (const auto& l : c->landmarks) {
    const Eigen::Vector2d e = l.position - w.positions[l.world_object];
    sum += e.x() + e.y();
    sum_sq += e.squaredNorm();
  }
  const double n = 2.0 * c->landmarks.size();
  EXPECT_NEAR(sum / n, 0.0, 0.05 * 0.5);
  EXPECT_NEAR(std::sqrt(sum_sq / n), 0.5, 0.05 * 0.5);
}

TEST(CorruptLandmarks, ReproducibleForASeed) {
  const World w = MakeWorld(100);
  CorruptionOptions o = Opts(25, 25, 11);
  o.landmark_noise_sigma_m = 1.0;
  const auto a = CorruptLandmarks(w.positions, w.tags, CorruptionTransform(), o);
  const auto b = CorruptLandmarks(w.positions, w.tags, CorruptionTransform(), o);
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_EQ(a->landmarks.size(), b->landmarks.size());
  for (size_t i = 0; i < a->landmarks.size(); ++i) {
    EXPECT_EQ(a->landmarks[i].world_object, b->landmarks[i].world_object);
    EXPECT_EQ(a->landmarks[i].tag, b->landmarks[i].tag);
    EXPECT_EQ(a->landmarks[i].position, b->landmarks[i].position);
    EXPECT_EQ(a->landmarks[i].false_positive, b->landmarks[i].false_positive);
  }
  o.seed = 12;
  const auto other = CorruptLandmarks(w.positions, w.tags, CorruptionTransform(), o);
  ASSERT_TRUE(other.ok());
  EXPECT_NE(KeptObjects(*a), KeptObjects(*other));
}

TEST(CorruptLandmarks, FalseNegativesIndependentOfFalsePositivePct) {
  const World w = MakeWorld(120);
  CorruptionOptions o = Opts(30, 0);
  o.landmark_noise_sigma_m = 2.0;
  const auto base = CorruptLandmarks(w.positions, w.tags, CorruptionTransform(), o);
  ASSERT_TRUE(base.ok());
  std::set<int> previous_fp;
  for (double fp : {10.0, 40.0, 70.0}) {
    o.false_positive_pct = fp;
    const auto c = CorruptLandmarks(w.positions, w.tags, CorruptionTransform(), o);
    ASSERT_TRUE(c.ok());
    EXPECT_EQ(KeptObjects(*c), KeptObjects(*base)) << fp;
    // Same noise per object, and the FP set only grows with fp %.
    for (size_t i = 0; i < c->landmarks.size(); ++i) EXPECT_EQ(c->landmarks[i].position, base->landmarks[i].position);
    const std::set<int> fp_set = FalsePositiveObjects(*c);
    for (int i : previous_fp) EXPECT_TRUE(fp_set.count(i)) << i;
    previous_fp = fp_set;
  }
  // A larger FN % removes a superset.
  o.false_positive_pct = 0;
  o.false_negative_pct = 60;
  const auto more = CorruptLandmarks(w.positions, w.tags, CorruptionTransform(), o);
  ASSERT_TRUE(more.ok());
  for (int i : KeptObjects(*more)) EXPECT_TRUE(KeptObjects(*base).count(i)) << i;
}

// By default the map has half of the world's objects (exactly round(0.5 N), a seeded choice),
// false negatives and positives are percentages of that mapped set, and every mapped position
// carries the 3 m click noise.
TEST(CorruptLandmarks, DefaultMapHasHalfTheObjectsWithClickNoise) {
  const World w = MakeWorld(4001);
  CorruptionOptions o;
  o.false_negative_pct = 20;
  const auto c = CorruptLandmarks(w.positions, w.tags, CorruptionTransform(), o);
  ASSERT_TRUE(c.ok()) << c.status();
  ASSERT_EQ(c->mapped.size(), 4001u);
  const int mapped = static_cast<int>(std::count(c->mapped.begin(), c->mapped.end(), 1));
  EXPECT_EQ(mapped, 2001);  // round(2000.5)
  EXPECT_EQ(c->unmapped, 2000);
  EXPECT_EQ(c->false_negatives, 400);  // round(0.2 × 2001)
  EXPECT_EQ(c->landmarks.size(), 1601u);
  double sum = 0, sum_sq = 0;
  for (const auto& l : c->landmarks) {
    EXPECT_TRUE(c->mapped[l.world_object]);
    const Eigen::Vector2d e = l.position - w.positions[l.world_object];
    sum += e.x() + e.y();
    sum_sq += e.squaredNorm();
  }
  const double n = 2.0 * c->landmarks.size();
  EXPECT_NEAR(sum / n, 0.0, 0.2);
  EXPECT_NEAR(std::sqrt(sum_sq / n), 3.0, 0.15);  // per-axis σ; standard error ≈ 1.8 %
  // Another seed maps another half; coverage 1 maps all.
  o.seed = 8;
  const auto other = CorruptLandmarks(w.positions, w.tags, CorruptionTransform(), o);
  ASSERT_TRUE(other.ok());
  EXPECT_NE(other->mapped, c->mapped);
  o.map_coverage = 0.25;
  const auto quarter = CorruptLandmarks(w.positions, w.tags, CorruptionTransform(), o);
  ASSERT_TRUE(quarter.ok());
  EXPECT_EQ(std::count(quarter->mapped.begin(), quarter->mapped.end(), 1), 1000);
}

// The oracle map is the old behaviour: every object mapped, at its exact (transformed) position.
TEST(CorruptLandmarks, OracleMapHasEveryObjectExactly) {
  const World w = MakeWorld(50);
  CorruptionOptions o;
  o.oracle_map = true;
  const auto c = CorruptLandmarks(w.positions, w.tags, CorruptionTransform(), o);
  ASSERT_TRUE(c.ok());
  ASSERT_EQ(c->landmarks.size(), 50u);
  for (size_t i = 0; i < 50; ++i) EXPECT_EQ(c->landmarks[i].position, w.positions[i]);
  EXPECT_EQ(Effective(o).map_coverage, 1.0);
  EXPECT_EQ(Effective(o).trace_offset_m, 0.0);
  EXPECT_EQ(Effective(o).width_error_pct, 0.0);
}

// The paper's map noise scales the roads only: landmarks keep their true positions (plus the
// frame shift); with scale_landmarks they ride along with the transform, warp included.
TEST(CorruptLandmarks, ScaleKeepsLandmarksTrueUnlessScaleLandmarks) {
  const World w = MakeWorld(40);
  CorruptionTransform t;
  t.scale = 1.2;
  t.warp = SmoothField::Make(5.0, 150.0, 3, {});
  t.shift = Eigen::Vector2d(0.3, -0.2);
  CorruptionOptions o = Opts(0, 0);
  o.scale_pct = 20;
  o.warp_m = 5;
  const auto kept = CorruptLandmarks(w.positions, w.tags, t, o);
  ASSERT_TRUE(kept.ok());
  for (const auto& l : kept->landmarks) {
    EXPECT_NEAR((l.position - (w.positions[l.world_object] + t.shift)).norm(), 0.0, 1e-12);
  }
  o.scale_landmarks = true;
  const auto scaled = CorruptLandmarks(w.positions, w.tags, t, o);
  ASSERT_TRUE(scaled.ok());
  for (const auto& l : scaled->landmarks) {
    EXPECT_NEAR((l.position - t.Apply(w.positions[l.world_object])).norm(), 0.0, 1e-12);
  }
}

// The warp is bounded by its amplitude over the points it is fitted to (and reaches it), and
// smooth: over 10 m its displacement changes by at most amplitude × 10 m × |k|max × waves.
TEST(CorruptionTransform, WarpIsBoundedSmoothAndTurnsHeadings) {
  std::vector<Eigen::Vector2d> grid;
  for (double x = -400; x <= 400; x += 20) {
    for (double y = -400; y <= 400; y += 20) grid.emplace_back(x, y);
  }
  for (uint64_t seed : {1, 2, 3}) {
    CorruptionTransform t;
    t.warp = SmoothField::Make(6.0, 150.0, seed, grid);
    double max_d = 0, max_step = 0;
    for (const auto& p : grid) {
      max_d = std::max(max_d, (t.Apply(p) - p).norm());
      const Eigen::Vector2d q = p + Eigen::Vector2d(10.0, 0.0);
      max_step = std::max(max_step, ((t.Apply(q) - q) - (t.Apply(p) - p)).norm());
    }
    EXPECT_NEAR(max_d, 6.0, 1e-9) << seed;
    // Wavelengths >= 4 × 150 × 0.7 = 420 m: over 10 m a single wave of amplitude a changes by
    // at most a × 2π × 10 / 420; here the step is bounded well below a meter.
    EXPECT_LT(max_step, 0.9) << seed;
    EXPECT_GT(max_step, 0.01) << seed;
    // The heading turns with the local rotation of the field; a straight line of poses stays
    // tangent to its image.
    const geo::Pose2 a(50, 20, 0.3);
    const geo::Pose2 ga = t.Apply(a);
    const Eigen::Vector2d ahead = a.translation() + 0.01 * Eigen::Vector2d(std::cos(0.3), std::sin(0.3));
    const Eigen::Vector2d d = t.Apply(ahead) - ga.translation();
    EXPECT_NEAR(std::atan2(d.y(), d.x()), ga.theta(), 1e-5);
  }
  // No fit points: the amplitude bounds the field everywhere.
  const SmoothField f = SmoothField::Make(2.0, 100.0, 9, {});
  for (const auto& p : grid) EXPECT_LE(f.At(p).norm(), 2.0 + 1e-12);
  EXPECT_TRUE(SmoothField::Make(0.0, 100.0, 9, grid).zero());
}

TEST(ValidateCorruptionOptions, RejectsBadPercentagesAndSigma) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(ValidateCorruptionOptions(CorruptionOptions()).ok());
  EXPECT_TRUE(ValidateCorruptionOptions(Opts(80, 20)).ok());
  for (const CorruptionOptions& o :
       {Opts(-1, 0), Opts(101, 0), Opts(nan, 0), Opts(0, nan), Opts(0, 100.5), Opts(60, 50)}) {
    EXPECT_EQ(ValidateCorruptionOptions(o).code(), absl::StatusCode::kInvalidArgument)
        << o.false_negative_pct << " " << o.false_positive_pct;
  }
  CorruptionOptions o;
  o.scale_pct = 100.0;
  EXPECT_TRUE(ValidateCorruptionOptions(o).ok());
  o.scale_pct = 150.0;
  EXPECT_NE(std::string(ValidateCorruptionOptions(o).message()).find("scale_pct"), std::string::npos);
  o = CorruptionOptions();
  o.landmark_noise_sigma_m = -0.1;
  EXPECT_EQ(ValidateCorruptionOptions(o).code(), absl::StatusCode::kInvalidArgument);
  const auto rejects = [](void (*edit)(CorruptionOptions&), const char* field) {
    CorruptionOptions bad;
    edit(bad);
    const absl::Status s = ValidateCorruptionOptions(bad);
    EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << field;
    EXPECT_NE(std::string(s.message()).find(field), std::string::npos) << s.message();
  };
  rejects([](CorruptionOptions& c) { c.map_coverage = 1.5; }, "map_coverage");
  rejects([](CorruptionOptions& c) { c.click_noise_sigma_m = -1; }, "click_noise_sigma_m");
  rejects([](CorruptionOptions& c) { c.warp_m = -2; }, "warp_m");
  rejects([](CorruptionOptions& c) { c.warp_correlation_m = 1; }, "warp_correlation_m");
  rejects([](CorruptionOptions& c) { c.trace_offset_m = 1000; }, "trace_offset_m");
  rejects([](CorruptionOptions& c) { c.width_error_pct = 95; }, "width_error_pct");

  const World w = MakeWorld(10);
  EXPECT_EQ(CorruptLandmarks(w.positions, w.tags, CorruptionTransform(), Opts(60, 50)).status().code(),
            absl::StatusCode::kInvalidArgument);
  std::vector<std::string> short_tags = w.tags;
  short_tags.pop_back();
  EXPECT_EQ(CorruptLandmarks(w.positions, short_tags, CorruptionTransform(), Opts(0, 0)).status().code(),
            absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace altpilot::sim
