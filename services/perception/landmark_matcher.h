#ifndef ALTPILOT_SERVICES_PERCEPTION_LANDMARK_MATCHER_H_
#define ALTPILOT_SERVICES_PERCEPTION_LANDMARK_MATCHER_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "services/perception/image_feature_encoder.h"
#include "services/perception/perception_types.h"

namespace altpilot::perception {

// Step 2 of Algorithm 1, once per frame: for each of K landmark text features (columns of
// `landmarks`, D × K), the point of L (columns of `point_features`, D × N, positions in `points`)
// with the highest cosine similarity, clamped to [0, 1]. Features are unit vectors, so the
// similarities are one matrix product SᵀF (K × N) and a column-wise max. INVALID_ARGUMENT when the
// dimensions differ or sizes disagree. An empty L gives matches with point = -1, similarity 0.
absl::StatusOr<std::vector<LandmarkMatch>> MatchLandmarks(const std::vector<FeaturePoint>& points,
                                                          const Eigen::MatrixXf& point_features,
                                                          const Eigen::MatrixXf& landmarks);

// How a match is scored. Raw cosines of a pixel-aligned vision-language model are low (0.2–0.35
// to the right text) and close together (a few hundredths to a related wrong text), so the best
// point's clamped cosine says little by itself. kSoftmax scores like an open-vocabulary segmenter
// (LSeg): per feature point, a softmax at `temperature` over the vocabulary of the frame's
// distinct landmark queries plus `background_texts`, p_c(i) = exp(s_ci / τ) / Σ_c' exp(s_c'i / τ);
// a landmark's match is the point with the highest probability of its class (ties: the lowest
// index) and its score is that probability. Queries with identical features are one class. The
// default temperature is CLIP's logit scale (100, τ = 0.01); docs/perception.md gives the
// calibration. kCosine is Algorithm 1's plain score (the best cosine, clamped).
struct LandmarkScoreOptions {
  enum class Score { kCosine, kSoftmax };
  Score score = Score::kCosine;
  double temperature = 0.01;  // > 0
  // The street scene's stuff and common things that are no landmarks (Cityscapes' classes less
  // the landmark-like ones): without them a point on a parked car puts its probability on the
  // nearest landmark text. A background text equal to a query is left out (the query counts).
  std::vector<std::string> background_texts = {"road", "sidewalk", "curb", "building", "wall", "fence", "pole",
                                               "tree",  "grass",    "sky",  "car",      "person"};
};

absl::Status ValidateLandmarkScoreOptions(const LandmarkScoreOptions& options);

// The kSoftmax score: `background` (D × B, unit columns, may have 0 columns) are the features of
// the background texts. Points with a zero feature belong to no class (probability 0). The
// match's `cosine` is the raw cosine at the chosen point. Errors as MatchLandmarks, and for a
// temperature that is not > 0 or a background of another dimension.
absl::StatusOr<std::vector<LandmarkMatch>> MatchLandmarksSoftmax(const std::vector<FeaturePoint>& points,
                                                                 const Eigen::MatrixXf& point_features,
                                                                 const Eigen::MatrixXf& landmarks,
                                                                 const Eigen::MatrixXf& background, double temperature);

// The same two scores from cosines computed elsewhere (ImageFeatureEncoder::Similarities, K × N
// or C × N): the matching half of MatchLandmarks, and of MatchLandmarksSoftmax over the classes of
// MakeSoftmaxClasses. INVALID_ARGUMENT when the cosines' shape does not fit the points or classes.
absl::StatusOr<std::vector<LandmarkMatch>> MatchLandmarksFromCosines(const std::vector<FeaturePoint>& points,
                                                                     const PixelSimilarities& cosines);
// The softmax's vocabulary: the distinct landmark columns, then the background texts that are no
// query (D × C), and each landmark's class.
struct SoftmaxClasses {
  Eigen::MatrixXf features;
  std::vector<Eigen::Index> class_of;  // per landmark
  Eigen::Index distinct = 0;           // classes [0, distinct) are landmark classes
};
SoftmaxClasses MakeSoftmaxClasses(const Eigen::MatrixXf& landmarks, const Eigen::MatrixXf& background);
absl::StatusOr<std::vector<LandmarkMatch>> MatchSoftmaxFromCosines(const std::vector<FeaturePoint>& points,
                                                                   const SoftmaxClasses& classes,
                                                                   const PixelSimilarities& cosines,
                                                                   double temperature);

// The same result by a direct loop over every (landmark, point) pair: the baseline for tests and
// the benchmark.
absl::StatusOr<std::vector<LandmarkMatch>> MatchLandmarksLoop(const std::vector<FeaturePoint>& points,
                                                              const Eigen::MatrixXf& point_features,
                                                              const Eigen::MatrixXf& landmarks);

}  // namespace altpilot::perception

#endif  // ALTPILOT_SERVICES_PERCEPTION_LANDMARK_MATCHER_H_
