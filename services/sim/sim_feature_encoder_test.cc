// The simulated vision-language model: calibration over a drive through a generated town,
// persistence of appearances, blurred boundaries, the quantization codec, the oracle switch.
#include "services/sim/sim_feature_encoder.h"

#include <cstdio>

#include <gtest/gtest.h>

#include "services/map/testing/osm_fixtures.h"
#include "services/map/town_generator.h"
#include "services/sim/feature_statistics.h"
#include "services/sim/simulator.h"

namespace altpilot::sim {
namespace {

std::shared_ptr<const text::TextEncoder> WordNet() {
  static const std::shared_ptr<const text::TextEncoder> encoder = [] {
    auto e = text::MakeTextEncoder({});
    EXPECT_TRUE(e.ok()) << e.status();
    return std::shared_ptr<const text::TextEncoder>(std::move(*e));
  }();
  return encoder;
}

LandmarkObject Object(const std::string& tag) {
  LandmarkObject o;
  o.tag = tag;
  return o;
}

std::vector<LandmarkObject> Objects() {
  return {Object("bench"), Object("street lamp"), Object("fountain"), Object("bench"), Object("mailbox")};
}

std::unique_ptr<SimFeatureEncoder> Make(uint64_t seed, SimFeatureOptions o = {}) {
  auto e = SimFeatureEncoder::Create(WordNet(), Objects(), seed, std::move(o));
  EXPECT_TRUE(e.ok()) << e.status();
  return e.ok() ? std::move(*e) : nullptr;
}

// A 100 × 60 image: object `object` fills columns [0, split) at depth `depth`, road the rest.
LabelImage HalfImage(int object, int split, float depth = 8) {
  LabelImage img;
  img.width = 100;
  img.height = 60;
  for (int v = 0; v < img.height; ++v) {
    for (int u = 0; u < img.width; ++u) {
      const bool obj = u < split;
      img.labels.push_back(obj ? LandmarkLabel(object) : LabelOf(SurfaceClass::kRoad));
      img.depth.push_back(depth);
      img.incidence.push_back(1.0f);
    }
  }
  return img;
}

double CosAt(const QuantizedFeatureImage& q, int u, int v, const Eigen::VectorXf& t) {
  Eigen::VectorXf f(q.dimension);
  SampleFeature(q, u, v, f);
  return f.dot(t);
}

TEST(SimFeatureEncoder, AppearancesArePersistentAndDrawnFromTheWorldSeed) {
  auto a = Make(3), b = Make(3), c = Make(4);
  ASSERT_TRUE(a && b && c);
  EXPECT_EQ(a->vocabulary().size(), 4u);  // bench counted once
  EXPECT_EQ(a->object_kind(0), a->object_kind(3));
  EXPECT_TRUE(a->object_appearances().isApprox(b->object_appearances()));
  EXPECT_FALSE(a->object_appearances().isApprox(c->object_appearances()));
  // Two benches are two objects: they look different.
  EXPECT_LT(a->object_appearances().col(0).dot(a->object_appearances().col(3)), 0.9f);

  // The same object in two frames (different noise): its cosine to its tag barely moves, and the
  // kind it is mistaken for is the same in both.
  const LabelImage img = HalfImage(0, 60);
  const Eigen::VectorXf own = a->vocabulary_features().col(a->object_kind(0));
  const Eigen::VectorXf related = a->vocabulary_features().col(a->related_kind(0));
  double first_own = 0, first_related = 0;
  for (uint64_t frame = 1; frame <= 6; ++frame) {
    auto f = a->Encode(img, frame);
    ASSERT_TRUE(f.ok()) << f.status();
    const QuantizedFeatureImage q = Quantize(*f);
    const double o = CosAt(q, 25, 30, own), r = CosAt(q, 25, 30, related);
    if (frame == 1) {
      first_own = o;
      first_related = r;
    }
    EXPECT_NEAR(o, first_own, 0.06) << "frame " << frame;
    EXPECT_NEAR(r, first_related, 0.06) << "frame " << frame;
    EXPECT_GT(o, r) << "frame " << frame;
  }
  // Same seed, same frame: identical.
  EXPECT_EQ(a->Encode(img, 9)->values, b->Encode(img, 9)->values);
}

TEST(SimFeatureEncoder, BoundariesBlurOverAboutAPatch) {
  SimFeatureOptions o;
  o.temporal_noise = 0;  // only the blur
  auto e = Make(5, o);
  ASSERT_TRUE(e);
  auto f = e->Encode(HalfImage(1, 45), 1);  // boundary inside patch 4 (40..49)
  ASSERT_TRUE(f.ok()) << f.status();
  EXPECT_EQ(f->grid_width, 10);
  EXPECT_EQ(f->grid_height, 6);
  const QuantizedFeatureImage q = Quantize(*f);
  const Eigen::VectorXf tag = e->vocabulary_features().col(e->object_kind(1));
  const double inside = CosAt(q, 10, 30, tag), outside = CosAt(q, 90, 30, tag);
  EXPECT_GT(inside, outside + 0.15);
  // Across the edge the cosine falls step by step, not at once (up to the small bumps of
  // normalizing a blend of two directions).
  int between = 0;
  double previous = inside + 1e-6;
  for (int u = 30; u <= 62; u += 2) {
    const double c = CosAt(q, u, 30, tag);
    EXPECT_LE(c, previous + 0.01) << "u " << u;
    previous = c;
    between += c < inside - 0.02 && c > outside + 0.02;
  }
  EXPECT_GE(between, 5);
}

TEST(SimFeatureEncoder, DistanceFadesTowardTheBackground) {
  SimFeatureOptions o;
  o.temporal_noise = 0;
  auto e = Make(6, o);
  ASSERT_TRUE(e);
  const Eigen::VectorXf tag = e->vocabulary_features().col(e->object_kind(2));
  const auto cos_at_depth = [&](float depth) {
    return CosAt(Quantize(*e->Encode(HalfImage(2, 100, depth), 1)), 50, 30, tag);
  };
  const double near = cos_at_depth(5), mid = cos_at_depth(45), far = cos_at_depth(120);
  EXPECT_GT(near, mid + 0.05);
  EXPECT_GT(mid, far + 0.03);
}

TEST(SimFeatureEncoder, QuantizationRoundTripKeepsTheFeature) {
  auto e = Make(7);
  ASSERT_TRUE(e);
  auto f = e->Encode(HalfImage(0, 37), 2);
  ASSERT_TRUE(f.ok());
  const QuantizedFeatureImage q = Quantize(*f);
  ASSERT_EQ(q.values.size(), f->values.size());
  Eigen::VectorXf sampled(q.dimension);
  for (int j = 0; j < f->grid_height; ++j) {
    for (int i = 0; i < f->grid_width; ++i) {
      // The center pixel of an interior patch of even size samples between four pixels' worth of
      // patch centers; the patch's own center is at (i·p + p/2 − ½ + ½).
      SampleFeature(q, i * q.patch_px + q.patch_px / 2, j * q.patch_px + q.patch_px / 2, sampled);
      const Eigen::Map<const Eigen::VectorXf> original(f->values.data() + (j * f->grid_width + i) * f->dimension,
                                                       f->dimension);
      EXPECT_GT(sampled.dot(original), 0.97) << i << "," << j;
    }
  }
  // Exactly at a patch center (patch_px odd): the patch itself.
  SimFeatureOptions odd;
  odd.patch_px = 11;
  auto e11 = Make(7, odd);
  auto f11 = e11->Encode(HalfImage(0, 37), 2);
  const QuantizedFeatureImage q11 = Quantize(*f11);
  SampleFeature(q11, 16, 5, sampled);  // patch (1, 0)
  const Eigen::Map<const Eigen::VectorXf> p10(f11->values.data() + f11->dimension, f11->dimension);
  EXPECT_GT(sampled.dot(p10), 0.9995);
}

TEST(SimFeatureEncoder, OracleIsNearTheTextFeature) {
  SimFeatureOptions o;
  o.oracle = true;
  auto e = Make(8, o);
  ASSERT_TRUE(e);
  const Eigen::VectorXf tag = e->vocabulary_features().col(e->object_kind(4));
  EXPECT_GT(CosAt(Quantize(*e->Encode(HalfImage(4, 100, 60), 3)), 50, 30, tag), 0.8);
}

TEST(SimFeatureEncoder, OptionsAndInputsAreValidated) {
  SimFeatureOptions o;
  EXPECT_TRUE(ValidateSimFeatureOptions(o).ok());
  o.patch_px = 0;
  EXPECT_FALSE(ValidateSimFeatureOptions(o).ok());
  o = {};
  o.fade_distance_m = 0;
  EXPECT_FALSE(ValidateSimFeatureOptions(o).ok());
  o = {};
  o.angle_weight = 2;
  EXPECT_FALSE(ValidateSimFeatureOptions(o).ok());
  o = {};
  o.own_weight = o.related_weight = o.generic_weight = o.self_weight = 0;
  EXPECT_FALSE(ValidateSimFeatureOptions(o).ok());
  EXPECT_FALSE(SimFeatureEncoder::Create(nullptr, Objects(), 1, {}).ok());
  auto e = Make(1);
  LabelImage bad = HalfImage(0, 10);
  bad.labels[0] = LandmarkLabel(99);
  EXPECT_EQ(e->Encode(bad, 1).status().code(), absl::StatusCode::kInvalidArgument);
  bad = HalfImage(0, 10);
  bad.depth.pop_back();
  EXPECT_EQ(e->Encode(bad, 1).status().code(), absl::StatusCode::kInvalidArgument);
}

// Over a drive through a generated town, the statistics docs/simulator.md calibrates against:
// own-tag cosine 0.2–0.35, the best wrong tag 0.02–0.08 below it, background small but positive.
TEST(SimFeatureEncoder, CalibrationOverADriveFallsInTheTargetRanges) {
  const std::string town = map::testing::TempPath("features_town.osm");
  map::TownOptions t;
  t.seed = 21;
  t.size_m = 500;
  t.landmark_density_per_km = 60;
  ASSERT_TRUE(map::WriteTown(t, town).ok());
  Scenario s;
  s.map_path = town;
  s.seed = 5;
  s.world.placement.seed = 5;
  auto world_map = map::RoadMap::Load(town);
  ASSERT_TRUE(world_map.ok());
  std::vector<geo::Pose2> poses = (*world_map)->SamplePoses(40, 11, true);
  for (auto& p : poses) p = geo::Pose2((*world_map)->index().Nearest(p.translation())->point, p.theta());
  s.start = poses[0];
  s.lidar_enabled = false;
  auto sim = Simulator::Create(s);
  ASSERT_TRUE(sim.ok()) << sim.status();
  double own = 0, other = 0, background = 0;
  int n = 0;
  for (const auto& p : poses) {
    ASSERT_TRUE((*sim)->Teleport(p).ok());
    const SensorFrame f = (*sim)->Sense();
    const FrameFeatureStatistics st = ComputeFeatureStatistics(
        f.camera, f.features, *(*sim)->feature_encoder(), (*sim)->world().objects(), {}, p.translation());
    for (const auto& o : st.objects) {
      if (o.distractor) continue;
      own += o.cos_own;
      other += o.cos_best_other;
      background += o.cos_background;
      ++n;
    }
  }
  ASSERT_GE(n, 1);
  own /= n;
  other /= n;
  background /= n;
  std::printf("%d objects in view: cos own %.3f, best other %.3f, background %.3f\n", n, own, other, background);
  EXPECT_GE(n, 15);
  EXPECT_GE(own, 0.20);
  EXPECT_LE(own, 0.35);
  EXPECT_GE(own - other, 0.02);
  EXPECT_LE(own - other, 0.08);
  EXPECT_GT(background, 0.0);
  EXPECT_LT(background, 0.12);
}

}  // namespace
}  // namespace altpilot::sim
