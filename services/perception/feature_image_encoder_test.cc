// Sampling a delivered feature image at pixels: patch centers, bilinear blend, normalization,
// validation, and agreement with the simulator's own reading of its features.
#include "services/perception/feature_image_encoder.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <random>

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

// The patch-grid cosines equal the product with the sampled features: random int8 patches (some
// zero, some exact negatives of their neighbour so a blend cancels), grids of one column or row,
// every pixel of the image including the clamped border ones.
TEST(FeatureImageEncoder, SimilaritiesOnThePatchGridEqualTheSampledFeatures) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> value(-127, 127);
  int without = 0;
  for (const auto& [w, h, patch, dim] : {std::array{37, 23, 5, 16}, std::array{8, 30, 10, 8}, std::array{30, 4, 6, 5}}) {
    CameraImage img;
    img.width = w;
    img.height = h;
    const int gw = (w + patch - 1) / patch, gh = (h + patch - 1) / patch;
    img.features = {gw, gh, patch, dim, 0.01f, {}};
    for (int c = 0; c < gw * gh; ++c) {
      for (int k = 0; k < dim; ++k) {
        const bool zero = c % 7 == 3, negated = c % 5 == 1 && c > 0;
        const int8_t v = zero ? 0 : negated ? static_cast<int8_t>(-img.features.values[(c - 1) * dim + k])
                                            : static_cast<int8_t>(value(rng));
        img.features.values.push_back(v);
      }
    }
    std::vector<Eigen::Vector2i> pixels;
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) pixels.emplace_back(u, v);
    }
    Eigen::MatrixXf queries = Eigen::MatrixXf::Random(dim, 6);
    queries.colwise().normalize();
    const FeatureImageEncoder enc(dim);
    auto features = enc.EncodePixels(img, pixels, 0);
    ASSERT_TRUE(features.ok()) << features.status();
    auto fast = enc.Similarities(img, pixels, queries, 0);
    ASSERT_TRUE(fast.ok()) << fast.status();
    const Eigen::MatrixXf direct = queries.transpose() * *features;
    ASSERT_EQ(fast->cosines.rows(), 6);
    ASSERT_EQ(fast->cosines.cols(), static_cast<Eigen::Index>(pixels.size()));
    for (size_t n = 0; n < pixels.size(); ++n) {
      const bool has = features->col(static_cast<Eigen::Index>(n)).norm() > 1e-4f;
      if (!has) ++without;
      if (has) {
        EXPECT_TRUE(fast->has_feature[n]) << n;
      }
      for (int k = 0; k < 6; ++k) {
        EXPECT_NEAR(fast->cosines(k, static_cast<Eigen::Index>(n)), direct(k, static_cast<Eigen::Index>(n)), 2e-4f)
            << "image " << w << " x " << h << ", pixel " << n << ", query " << k;
      }
    }
    // The base class's generic path (what an encoder without a patch grid gets) agrees too.
    auto generic = enc.ImageFeatureEncoder::Similarities(img, pixels, queries, 0);
    ASSERT_TRUE(generic.ok());
    EXPECT_LT((generic->cosines - fast->cosines).cwiseAbs().maxCoeff(), 2e-4f);
  }
  EXPECT_GT(without, 0) << "the fixtures should hold pixels whose feature is zero";
  const FeatureImageEncoder enc(4);
  EXPECT_EQ(enc.Similarities(Basis(), {{40, 0}}, Eigen::MatrixXf::Identity(4, 2), 0).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(enc.Similarities(Basis(), {{0, 0}}, Eigen::MatrixXf::Identity(5, 2), 0).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_TRUE(enc.Validate(Basis()).ok());
  EXPECT_FALSE(FeatureImageEncoder(8).Validate(Basis()).ok());
}

}  // namespace
}  // namespace altpilot::perception
