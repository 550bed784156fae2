// Landmark matching: the matrix product against the direct loop, clamping, empty inputs, errors.
#include "services/perception/landmark_matcher.h"

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

namespace altpilot::perception {
namespace {

// D × n matrix of random unit columns.
Eigen::MatrixXf RandomUnitColumns(int d, int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> g;
  Eigen::MatrixXf m(d, n);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < d; ++i) m(i, j) = g(rng);
    m.col(j).normalize();
  }
  return m;
}

std::vector<FeaturePoint> PointsAlongX(int n) {
  std::vector<FeaturePoint> points(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    points[static_cast<size_t>(i)].position = Eigen::Vector3f(static_cast<float>(i), 1.0f, 0.5f);
    points[static_cast<size_t>(i)].scan_index = i;
  }
  return points;
}

TEST(MatchLandmarks, MatrixAndLoopAgreeOnRandomUnitFeatures) {
  constexpr int kN = 5000, kK = 20, kD = 512;
  const Eigen::MatrixXf features = RandomUnitColumns(kD, kN, 1);
  const Eigen::MatrixXf landmarks = RandomUnitColumns(kD, kK, 2);
  const auto points = PointsAlongX(kN);

  auto fast = MatchLandmarks(points, features, landmarks);
  auto loop = MatchLandmarksLoop(points, features, landmarks);
  ASSERT_TRUE(fast.ok()) << fast.status();
  ASSERT_TRUE(loop.ok()) << loop.status();
  ASSERT_EQ(fast->size(), static_cast<size_t>(kK));
  ASSERT_EQ(loop->size(), static_cast<size_t>(kK));
  for (int j = 0; j < kK; ++j) {
    const LandmarkMatch& a = (*fast)[static_cast<size_t>(j)];
    const LandmarkMatch& b = (*loop)[static_cast<size_t>(j)];
    EXPECT_EQ(a.landmark, j);
    EXPECT_EQ(b.landmark, j);
    EXPECT_EQ(a.point, b.point) << "landmark " << j;
    EXPECT_NEAR(a.similarity, b.similarity, 1e-5f);
    ASSERT_GE(a.point, 0);
    EXPECT_EQ(a.position, points[static_cast<size_t>(a.point)].position);
    // The best point really is the maximum of the exact cosines.
    const Eigen::VectorXf exact = (features.transpose() * landmarks.col(j)).eval();
    Eigen::Index best = 0;
    exact.maxCoeff(&best);
    EXPECT_EQ(a.point, static_cast<int>(best));
    EXPECT_GT(a.similarity, 0.05f);  // the max of 5000 cosines of random 512-d directions
  }
}

TEST(MatchLandmarks, PicksTheAlignedPointAndItsPosition) {
  // Columns (1, 0, 0), (0, 1, 0), (0, 0.6, 0.8) and a zero column (the encoder saw nothing).
  Eigen::MatrixXf features(3, 4);
  features << 1, 0, 0, 0,  //
      0, 1, 0.6f, 0,       //
      0, 0, 0.8f, 0;
  Eigen::MatrixXf landmarks(3, 2);  // columns (0, 0, 1), (1, 0, 0)
  landmarks << 0, 1,  //
      0, 0,           //
      1, 0;
  const auto points = PointsAlongX(4);
  for (auto* match : {&MatchLandmarks, &MatchLandmarksLoop}) {
    auto m = match(points, features, landmarks);
    ASSERT_TRUE(m.ok()) << m.status();
    ASSERT_EQ(m->size(), 2u);
    EXPECT_EQ((*m)[0].point, 2);
    EXPECT_NEAR((*m)[0].similarity, 0.8f, 1e-6f);
    EXPECT_EQ((*m)[0].position, Eigen::Vector3f(2, 1, 0.5f));
    EXPECT_EQ((*m)[1].point, 0);
    EXPECT_NEAR((*m)[1].similarity, 1.0f, 1e-6f);
  }
}

TEST(MatchLandmarks, SimilarityIsClampedToZeroAndOne) {
  // Every point opposes the landmark: the best cosine is negative and is reported as 0.
  Eigen::MatrixXf features(2, 2);  // columns (−1, 0), (−0.8, −0.6)
  features << -1, -0.8f,  //
      0, -0.6f;
  // Columns (1, 0) and (0, 2); the second is not unit, so a raw product can exceed 1.
  Eigen::MatrixXf landmarks(2, 2);
  landmarks << 1, 0,  //
      0, 2;
  const auto points = PointsAlongX(2);
  for (auto* match : {&MatchLandmarks, &MatchLandmarksLoop}) {
    auto m = match(points, features, landmarks);
    ASSERT_TRUE(m.ok()) << m.status();
    EXPECT_EQ((*m)[0].point, 1);  // −0.8 beats −1
    EXPECT_EQ((*m)[0].similarity, 0.0f);
    EXPECT_EQ((*m)[1].point, 0);  // 0 beats −1.2
    EXPECT_EQ((*m)[1].similarity, 0.0f);
  }
  features(0, 1) = 0;
  features(1, 1) = 1;  // column 1 is now (0, 1): product 2 with landmark 1
  auto m = MatchLandmarks(points, features, landmarks);
  ASSERT_TRUE(m.ok());
  EXPECT_EQ((*m)[1].point, 1);
  EXPECT_EQ((*m)[1].similarity, 1.0f);
}

TEST(MatchLandmarks, EmptyPointSetGivesUnmatchedLandmarks) {
  const Eigen::MatrixXf landmarks = RandomUnitColumns(8, 3, 3);
  for (const Eigen::MatrixXf& features : {Eigen::MatrixXf(8, 0), Eigen::MatrixXf()}) {
    for (auto* match : {&MatchLandmarks, &MatchLandmarksLoop}) {
      auto m = match({}, features, landmarks);
      ASSERT_TRUE(m.ok()) << m.status();
      ASSERT_EQ(m->size(), 3u);
      for (int j = 0; j < 3; ++j) {
        EXPECT_EQ((*m)[static_cast<size_t>(j)].landmark, j);
        EXPECT_EQ((*m)[static_cast<size_t>(j)].point, -1);
        EXPECT_EQ((*m)[static_cast<size_t>(j)].similarity, 0.0f);
      }
    }
  }
}

TEST(MatchLandmarks, NoLandmarksGiveNoMatches) {
  auto m = MatchLandmarks(PointsAlongX(5), RandomUnitColumns(8, 5, 4), Eigen::MatrixXf(8, 0));
  ASSERT_TRUE(m.ok()) << m.status();
  EXPECT_TRUE(m->empty());
}

TEST(MatchLandmarks, RejectsDimensionAndSizeMismatchesAndNonFiniteValues) {
  const Eigen::MatrixXf features = RandomUnitColumns(8, 5, 5);
  const Eigen::MatrixXf landmarks = RandomUnitColumns(8, 2, 6);
  const auto points = PointsAlongX(5);
  for (auto* match : {&MatchLandmarks, &MatchLandmarksLoop}) {
    auto dim = match(points, features, RandomUnitColumns(16, 2, 7));
    ASSERT_EQ(dim.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_NE(dim.status().message().find("dimension 8"), std::string::npos) << dim.status();
    EXPECT_NE(dim.status().message().find("dimension 16"), std::string::npos) << dim.status();

    auto size = match(PointsAlongX(4), features, landmarks);
    ASSERT_EQ(size.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_NE(size.status().message().find("4 feature points"), std::string::npos) << size.status();
    EXPECT_NE(size.status().message().find("5 columns"), std::string::npos) << size.status();

    Eigen::MatrixXf nan_features = features;
    nan_features(3, 2) = std::numeric_limits<float>::quiet_NaN();
    EXPECT_EQ(match(points, nan_features, landmarks).status().code(), absl::StatusCode::kInvalidArgument);
    Eigen::MatrixXf inf_landmarks = landmarks;
    inf_landmarks(0, 1) = std::numeric_limits<float>::infinity();
    EXPECT_EQ(match(points, features, inf_landmarks).status().code(), absl::StatusCode::kInvalidArgument);
  }
}

// Three orthonormal "texts" a, b, road; points mixing them with chosen cosines.
struct SoftmaxScene {
  Eigen::MatrixXf landmarks, background, features;
  std::vector<FeaturePoint> points;
};

SoftmaxScene MakeSoftmaxScene() {
  SoftmaxScene s;
  const int d = 8;
  const Eigen::MatrixXf basis = Eigen::MatrixXf::Identity(d, d);
  s.landmarks.resize(d, 3);
  s.landmarks << basis.col(0), basis.col(1), basis.col(0);  // queries 0 and 2 are the same tag
  s.background = basis.col(2);
  // Point 0: cos 0.30 to a, 0.25 to b (an a-object that looks a bit like b). Point 1: cos 0.33 to
  // a but 0.32 to road (a generic, road-like point). Point 2: b-object. Point 3: no feature.
  const float rows[4][3] = {{0.30f, 0.25f, 0.05f}, {0.33f, 0.10f, 0.32f}, {0.10f, 0.28f, 0.05f}, {0, 0, 0}};
  s.features = Eigen::MatrixXf::Zero(d, 4);
  for (int i = 0; i < 4; ++i) {
    for (int c = 0; c < 3; ++c) s.features(c, i) = rows[i][c];
    const float rest = 1 - s.features.col(i).squaredNorm();
    if (i < 3) s.features(3 + i, i) = std::sqrt(rest);
  }
  s.points = PointsAlongX(4);
  return s;
}

TEST(MatchLandmarksSoftmax, ScoresTheConfidentPointNotTheHighestCosine) {
  const SoftmaxScene s = MakeSoftmaxScene();
  auto m = MatchLandmarksSoftmax(s.points, s.features, s.landmarks, s.background, 0.01);
  ASSERT_TRUE(m.ok()) << m.status();
  ASSERT_EQ(m->size(), 3u);
  // Landmark a: point 1 has the highest cosine (0.33) but is as much road; point 0 wins.
  EXPECT_EQ((*m)[0].point, 0);
  EXPECT_NEAR((*m)[0].cosine, 0.30f, 1e-5);
  const double z0 = std::exp(30.0) + std::exp(25.0) + std::exp(5.0);
  EXPECT_NEAR((*m)[0].similarity, std::exp(30.0) / z0, 1e-4);
  // The duplicate query is the same class: the same point and score, not half of it.
  EXPECT_EQ((*m)[2].point, 0);
  EXPECT_FLOAT_EQ((*m)[2].similarity, (*m)[0].similarity);
  EXPECT_EQ((*m)[1].point, 2);
  EXPECT_GT((*m)[1].similarity, 0.99f);
  // Plain cosine scoring picks point 1 for landmark a.
  auto plain = MatchLandmarks(s.points, s.features, s.landmarks);
  ASSERT_TRUE(plain.ok());
  EXPECT_EQ((*plain)[0].point, 1);
  EXPECT_NEAR((*plain)[0].cosine, 0.33f, 1e-5);
}

TEST(MatchLandmarksSoftmax, TemperatureAndBackgroundShapeTheScore) {
  const SoftmaxScene s = MakeSoftmaxScene();
  auto hot = MatchLandmarksSoftmax(s.points, s.features, s.landmarks, s.background, 1.0);
  auto cold = MatchLandmarksSoftmax(s.points, s.features, s.landmarks, s.background, 0.01);
  ASSERT_TRUE(hot.ok() && cold.ok());
  EXPECT_LT((*hot)[0].similarity, 0.4f);  // nearly uniform over 3 classes
  EXPECT_GT((*cold)[0].similarity, 0.99f);
  // Without the background texts, the road-like point 1 is a confident "a".
  auto no_background = MatchLandmarksSoftmax(s.points, s.features, s.landmarks, Eigen::MatrixXf(), 0.01);
  ASSERT_TRUE(no_background.ok());
  EXPECT_EQ((*no_background)[0].point, 1);
  // A background text equal to a query is the query's class, not a rival.
  Eigen::MatrixXf with_query(s.background.rows(), 2);
  with_query << s.background, s.landmarks.col(0);
  auto deduped = MatchLandmarksSoftmax(s.points, s.features, s.landmarks, with_query, 0.01);
  ASSERT_TRUE(deduped.ok());
  EXPECT_FLOAT_EQ((*deduped)[0].similarity, (*cold)[0].similarity);
  // Errors.
  EXPECT_FALSE(MatchLandmarksSoftmax(s.points, s.features, s.landmarks, s.background, 0).ok());
  EXPECT_FALSE(MatchLandmarksSoftmax(s.points, s.features, s.landmarks, Eigen::MatrixXf::Ones(3, 1), 0.01).ok());
  LandmarkScoreOptions o;
  EXPECT_TRUE(ValidateLandmarkScoreOptions(o).ok());
  o.temperature = -1;
  EXPECT_FALSE(ValidateLandmarkScoreOptions(o).ok());
  o = {};
  o.background_texts.push_back("  ");
  EXPECT_FALSE(ValidateLandmarkScoreOptions(o).ok());
}

}  // namespace
}  // namespace altpilot::perception
