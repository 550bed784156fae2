// Landmark ↔ point matching of Algorithm 1, step 2 (docs/localization.md).
//
// Features are unit vectors (zero columns where the encoder sees nothing), so the dot product is
// the cosine similarity and a zero column scores 0 against every landmark. The match of landmark
// j is argmax_i sᵢⱼ over the N points, ties broken by the lowest point index; its similarity is
// clamped to [0, 1]. MatchLandmarksSoftmax scores instead by per-point class probabilities over the
// distinct queries and the background texts (landmark_matcher.h); its softmax subtracts each
// point's top logit before exponentiating, so τ = 0.01 cannot overflow. The best point does not
// depend on the particle, so this runs once per frame.
#include "services/perception/landmark_matcher.h"

#include <algorithm>
#include <cmath>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"

namespace altpilot::perception {
namespace {

absl::Status ValidateInputs(const std::vector<FeaturePoint>& points, const Eigen::MatrixXf& point_features,
                            const Eigen::MatrixXf& landmarks) {
  if (static_cast<Eigen::Index>(points.size()) != point_features.cols()) {
    return absl::InvalidArgumentError(absl::StrCat("landmark matching: ", points.size(),
                                                   " feature points but the feature matrix has ",
                                                   point_features.cols(), " columns"));
  }
  // An empty side has no dimension to disagree with (a default-constructed 0 × 0 matrix is fine).
  if (point_features.cols() > 0 && landmarks.cols() > 0 && point_features.rows() != landmarks.rows()) {
    return absl::InvalidArgumentError(absl::StrCat("landmark matching: point features have dimension ",
                                                   point_features.rows(), " but landmark features have dimension ",
                                                   landmarks.rows()));
  }
  if (!point_features.allFinite()) {
    return absl::InvalidArgumentError(absl::StrCat("landmark matching: the ", point_features.rows(), " x ",
                                                   point_features.cols(),
                                                   " point feature matrix has non-finite values"));
  }
  if (!landmarks.allFinite()) {
    return absl::InvalidArgumentError(absl::StrCat("landmark matching: the ", landmarks.rows(), " x ",
                                                   landmarks.cols(), " landmark feature matrix has non-finite values"));
  }
  return absl::OkStatus();
}

LandmarkMatch MakeMatch(int landmark, int point, float similarity, const std::vector<FeaturePoint>& points) {
  LandmarkMatch m;
  m.landmark = landmark;
  m.point = point;
  if (point >= 0) {
    m.similarity = std::clamp(similarity, 0.0f, 1.0f);
    m.cosine = similarity;
    m.position = points[static_cast<size_t>(point)].position;
  }
  return m;
}

}  // namespace

absl::StatusOr<std::vector<LandmarkMatch>> MatchLandmarks(const std::vector<FeaturePoint>& points,
                                                          const Eigen::MatrixXf& point_features,
                                                          const Eigen::MatrixXf& landmarks) {
  if (absl::Status s = ValidateInputs(points, point_features, landmarks); !s.ok()) return s;
  PixelSimilarities cosines;
  if (point_features.cols() > 0) cosines.cosines = landmarks.transpose() * point_features;
  else cosines.cosines.resize(landmarks.cols(), 0);
  return MatchLandmarksFromCosines(points, cosines);
}

absl::StatusOr<std::vector<LandmarkMatch>> MatchLandmarksFromCosines(const std::vector<FeaturePoint>& points,
                                                                     const PixelSimilarities& cosines) {
  const Eigen::Index k = cosines.cosines.rows(), n = cosines.cosines.cols();
  if (n != static_cast<Eigen::Index>(points.size())) {
    return absl::InvalidArgumentError(
        absl::StrCat("landmark matching: ", points.size(), " feature points but ", n, " columns of cosines"));
  }
  std::vector<LandmarkMatch> matches;
  matches.reserve(static_cast<size_t>(k));
  for (Eigen::Index j = 0; j < k; ++j) {
    if (n == 0) {
      matches.push_back(MakeMatch(static_cast<int>(j), -1, 0.0f, points));
      continue;
    }
    const float* row = cosines.cosines.data() + j * n;  // row-major: landmark j's cosines
    Eigen::Index best = 0;
    for (Eigen::Index i = 1; i < n; ++i) {
      if (row[i] > row[best]) best = i;
    }
    matches.push_back(MakeMatch(static_cast<int>(j), static_cast<int>(best), row[best], points));
  }
  return matches;
}

absl::StatusOr<std::vector<LandmarkMatch>> MatchLandmarksLoop(const std::vector<FeaturePoint>& points,
                                                              const Eigen::MatrixXf& point_features,
                                                              const Eigen::MatrixXf& landmarks) {
  if (absl::Status s = ValidateInputs(points, point_features, landmarks); !s.ok()) return s;
  const Eigen::Index k = landmarks.cols(), n = point_features.cols(), d = point_features.rows();
  std::vector<LandmarkMatch> matches;
  matches.reserve(static_cast<size_t>(k));
  for (Eigen::Index j = 0; j < k; ++j) {
    int best = -1;
    float best_similarity = 0.0f;
    for (Eigen::Index i = 0; i < n; ++i) {
      float dot = 0.0f;
      for (Eigen::Index r = 0; r < d; ++r) dot += landmarks(r, j) * point_features(r, i);
      if (best < 0 || dot > best_similarity) {
        best = static_cast<int>(i);
        best_similarity = dot;
      }
    }
    matches.push_back(MakeMatch(static_cast<int>(j), best, best_similarity, points));
  }
  return matches;
}

absl::Status ValidateLandmarkScoreOptions(const LandmarkScoreOptions& o) {
  if (!std::isfinite(o.temperature) || o.temperature <= 0 || o.temperature > 10) {
    return absl::InvalidArgumentError(absl::StrCat("landmark score temperature must be in (0, 10], got ", o.temperature));
  }
  for (const std::string& t : o.background_texts) {
    if (t.find_first_not_of(" \t\n") == std::string::npos) {
      return absl::InvalidArgumentError("landmark score background_texts must not contain blank texts");
    }
  }
  return absl::OkStatus();
}

SoftmaxClasses MakeSoftmaxClasses(const Eigen::MatrixXf& landmarks, const Eigen::MatrixXf& background) {
  const Eigen::Index k = landmarks.cols();
  SoftmaxClasses out;
  out.class_of.resize(static_cast<size_t>(k));
  std::vector<Eigen::Index> distinct;
  for (Eigen::Index j = 0; j < k; ++j) {
    Eigen::Index c = 0;
    while (c < static_cast<Eigen::Index>(distinct.size()) && landmarks.col(distinct[c]) != landmarks.col(j)) ++c;
    if (c == static_cast<Eigen::Index>(distinct.size())) distinct.push_back(j);
    out.class_of[static_cast<size_t>(j)] = c;
  }
  const auto u = static_cast<Eigen::Index>(distinct.size());
  std::vector<Eigen::Index> kept_background;
  if (background.rows() == landmarks.rows()) {
    for (Eigen::Index b = 0; b < background.cols(); ++b) {
      bool is_query = false;
      for (Eigen::Index c = 0; c < u && !is_query; ++c) is_query = landmarks.col(distinct[c]) == background.col(b);
      if (!is_query) kept_background.push_back(b);
    }
  }
  out.features.resize(landmarks.rows(), u + static_cast<Eigen::Index>(kept_background.size()));
  for (Eigen::Index c = 0; c < u; ++c) out.features.col(c) = landmarks.col(distinct[c]);
  for (size_t b = 0; b < kept_background.size(); ++b) {
    out.features.col(u + static_cast<Eigen::Index>(b)) = background.col(kept_background[b]);
  }
  out.distinct = u;
  return out;
}

absl::StatusOr<std::vector<LandmarkMatch>> MatchLandmarksSoftmax(const std::vector<FeaturePoint>& points,
                                                                 const Eigen::MatrixXf& point_features,
                                                                 const Eigen::MatrixXf& landmarks,
                                                                 const Eigen::MatrixXf& background, double temperature) {
  if (absl::Status s = ValidateInputs(points, point_features, landmarks); !s.ok()) return s;
  const Eigen::Index n = point_features.cols();
  if (background.cols() > 0 && n > 0 && (background.rows() != point_features.rows() || !background.allFinite())) {
    return absl::InvalidArgumentError(absl::StrCat("landmark matching: background features have dimension ",
                                                   background.rows(), "; the points' is ", point_features.rows()));
  }
  const SoftmaxClasses classes = MakeSoftmaxClasses(landmarks, background);
  PixelSimilarities cosines;
  cosines.cosines.resize(classes.features.cols(), n);
  if (n > 0) cosines.cosines = classes.features.transpose() * point_features;
  cosines.has_feature.resize(static_cast<size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) cosines.has_feature[i] = point_features.col(i).squaredNorm() != 0;
  return MatchSoftmaxFromCosines(points, classes, cosines, temperature);
}

absl::StatusOr<std::vector<LandmarkMatch>> MatchSoftmaxFromCosines(const std::vector<FeaturePoint>& points,
                                                                   const SoftmaxClasses& classes,
                                                                   const PixelSimilarities& similarities,
                                                                   double temperature) {
  if (!std::isfinite(temperature) || temperature <= 0) {
    return absl::InvalidArgumentError(absl::StrCat("landmark matching: temperature must be > 0, got ", temperature));
  }
  const auto& cosines = similarities.cosines;  // C × N
  const Eigen::Index k = static_cast<Eigen::Index>(classes.class_of.size()), n = cosines.cols();
  if (n != static_cast<Eigen::Index>(points.size()) || static_cast<Eigen::Index>(similarities.has_feature.size()) != n ||
      (n > 0 && cosines.rows() != classes.features.cols())) {
    return absl::InvalidArgumentError(absl::StrCat("landmark matching: ", cosines.rows(), " x ", n, " cosines for ",
                                                   classes.features.cols(), " classes and ", points.size(), " points"));
  }
  std::vector<LandmarkMatch> matches;
  matches.reserve(static_cast<size_t>(k));
  if (n == 0 || k == 0) {
    for (Eigen::Index j = 0; j < k; ++j) matches.push_back(MakeMatch(static_cast<int>(j), -1, 0.0f, points));
    return matches;
  }
  const Eigen::Index u = classes.distinct;
  // Probability of each distinct landmark class at each point (0 for points without a feature).
  Eigen::MatrixXf probability = Eigen::MatrixXf::Zero(u, n);
  const double inv_t = 1.0 / temperature;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!similarities.has_feature[static_cast<size_t>(i)]) continue;
    const auto col = cosines.col(i);
    const float top = col.maxCoeff();
    double z = 0;
    for (Eigen::Index c = 0; c < col.size(); ++c) z += std::exp((col(c) - top) * inv_t);
    for (Eigen::Index c = 0; c < u; ++c) {
      probability(c, i) = static_cast<float>(std::exp((col(c) - top) * inv_t) / z);
    }
  }
  for (Eigen::Index j = 0; j < k; ++j) {
    const Eigen::Index c = classes.class_of[static_cast<size_t>(j)];
    Eigen::Index best = 0;
    for (Eigen::Index i = 1; i < n; ++i) {
      if (probability(c, i) > probability(c, best)) best = i;
    }
    LandmarkMatch m = MakeMatch(static_cast<int>(j), static_cast<int>(best), probability(c, best), points);
    m.cosine = cosines(c, best);
    matches.push_back(m);
  }
  return matches;
}

}  // namespace altpilot::perception
