// Sampling a delivered feature image at pixels: patch centers, bilinear blend, normalization,
// validation, and agreement with the simulator's own reading of its features.
#include "services/perception/feature_image_encoder.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "services/sim/sim_feature_encoder.h"

namespace altpilot::perception {
namespace {

// A 40 × 20 image of 10 px patches (4 × 2 grid), dimension 4: patch (i, j) is the basis vector
// e_((i + j) mod 4) times 100 (scale 0.01 → unit).
CameraImage Basis() {
  CameraImage img;
  img.width = 40;
  img.height = 20;
  img.features = {4, 2, 10, 4, 0.01f, {}};
  for (int j = 0; j < 2; ++j) {
    for (int i = 0; i < 4; ++i) {
      for (int k = 0; k < 4; ++k) img.features.values.push_back(static_cast<int8_t>(k == (i + j) % 4 ? 100 : 0));
    }
  }
  return img;
}

TEST(FeatureImageEncoder, SamplesPatchCentersAndBlendsBetweenThem) {
  const FeatureImageEncoder enc(4);
  EXPECT_EQ(enc.name(), "feature_image");
  // Pixel (4, 4) has its center at 4.5: half a pixel before patch (0, 0)'s center (5, 5), so it
  // clamps to the border patch.
  auto f = enc.EncodePixels(Basis(), {{4, 4}, {9, 4}, {0, 19}, {39, 0}}, 0);
  ASSERT_TRUE(f.ok()) << f.status();
  ASSERT_EQ(f->rows(), 4);
  ASSERT_EQ(f->cols(), 4);
  EXPECT_NEAR((*f)(0, 0), 1.0f, 1e-6);
  // (9, 4): x = 9.5 / 10 − 0.5 = 0.45 between patch 0 (e0) and patch 1 (e1), y clamped:
  // normalize(0.55 e0 + 0.45 e1).
  const float norm = std::sqrt(0.55f * 0.55f + 0.45f * 0.45f);
  EXPECT_NEAR((*f)(0, 1), 0.55f / norm, 1e-5);
  EXPECT_NEAR((*f)(1, 1), 0.45f / norm, 1e-5);
  // (0, 19): bottom-left patch (0, 1) = e1. (39, 0): top-right patch (3, 0) = e3.
  EXPECT_NEAR((*f)(1, 2), 1.0f, 1e-6);
  EXPECT_NEAR((*f)(3, 3), 1.0f, 1e-6);
  for (int c = 0; c < 4; ++c) EXPECT_NEAR(f->col(c).norm(), 1.0f, 1e-5);
}

TEST(FeatureImageEncoder, ZeroPatchesGiveZeroColumnsAndBadInputsAreRefused) {
  const FeatureImageEncoder enc(4);
  CameraImage zero = Basis();
  std::fill(zero.features.values.begin(), zero.features.values.end(), 0);
  auto f = enc.EncodePixels(zero, {{20, 10}}, 0);
  ASSERT_TRUE(f.ok());
  EXPECT_EQ(f->col(0).norm(), 0.0f);

  EXPECT_EQ(enc.EncodePixels(Basis(), {{40, 0}}, 0).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(enc.EncodePixels(Basis(), {{0, -1}}, 0).status().code(), absl::StatusCode::kInvalidArgument);
  CameraImage bad = Basis();
  bad.features.values.pop_back();
  EXPECT_FALSE(ValidateFeatureImage(bad).ok());
  bad = Basis();
  bad.features.grid_width = 3;  // does not cover 40 px
  EXPECT_FALSE(ValidateFeatureImage(bad).ok());
  bad = Basis();
  bad.features.scale = 0;
  EXPECT_FALSE(ValidateFeatureImage(bad).ok());
  EXPECT_EQ(FeatureImageEncoder(8).EncodePixels(Basis(), {{0, 0}}, 0).status().code(),
            absl::StatusCode::kInvalidArgument);
}

// The codec end to end: the simulator encodes and quantizes, perception decodes and samples, and
// both read the same feature at every pixel.
TEST(FeatureImageEncoder, ReadsWhatTheSimulatorDelivers) {
  auto text = text::MakeTextEncoder({});
  ASSERT_TRUE(text.ok());
  std::shared_ptr<const text::TextEncoder> shared(std::move(*text));
  sim::LandmarkObject bench;
  bench.tag = "bench";
  auto sim_encoder = sim::SimFeatureEncoder::Create(shared, {bench}, 3, {});
  ASSERT_TRUE(sim_encoder.ok()) << sim_encoder.status();
  sim::LabelImage labels;
  labels.width = 64;
  labels.height = 36;
  for (int v = 0; v < labels.height; ++v) {
    for (int u = 0; u < labels.width; ++u) {
      labels.labels.push_back(u > 20 && u < 40 && v > 10 ? sim::LandmarkLabel(0) : sim::LabelOf(sim::SurfaceClass::kRoad));
      labels.depth.push_back(10.0f);
      labels.incidence.push_back(0.8f);
    }
  }
  auto features = (*sim_encoder)->Encode(labels, 11);
  ASSERT_TRUE(features.ok()) << features.status();
  const sim::QuantizedFeatureImage q = sim::Quantize(*features);
  const CameraImage image{labels.width, labels.height,
                          {q.grid_width, q.grid_height, q.patch_px, q.dimension, q.scale, q.values}};
  std::vector<Eigen::Vector2i> pixels;
  for (int v = 0; v < labels.height; v += 5) {
    for (int u = 0; u < labels.width; u += 3) pixels.emplace_back(u, v);
  }
  const FeatureImageEncoder enc(shared->dimension());
  auto sampled = enc.EncodePixels(image, pixels, 0);
  ASSERT_TRUE(sampled.ok()) << sampled.status();
  Eigen::VectorXf truth(q.dimension);
  for (size_t n = 0; n < pixels.size(); ++n) {
    sim::SampleFeature(q, pixels[n].x(), pixels[n].y(), truth);
    EXPECT_GT(sampled->col(static_cast<Eigen::Index>(n)).dot(truth), 0.9999f) << n;
  }
  // Against the unquantized feature of a patch, the codec loses little.
  const Eigen::Map<const Eigen::VectorXf> patch(features->values.data() + (2 * q.grid_width + 3) * q.dimension,
                                                q.dimension);
  auto center = enc.EncodePixels(image, {{3 * q.patch_px + q.patch_px / 2, 2 * q.patch_px + q.patch_px / 2}}, 0);
  ASSERT_TRUE(center.ok());
  EXPECT_GT(center->col(0).dot(patch), 0.97f);
}

}  // namespace
}  // namespace altpilot::perception
