#ifndef ALTPILOT_SERVICES_PERCEPTION_PERCEPTION_H_
#define ALTPILOT_SERVICES_PERCEPTION_PERCEPTION_H_

#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "absl/status/statusor.h"
#include "common/text/text_encoder.h"
#include "services/perception/bev.h"
#include "services/perception/feature_points.h"
#include "services/perception/image_feature_encoder.h"
#include "services/perception/landmark_matcher.h"
#include "services/perception/road_segmentation.h"

namespace altpilot::perception {

struct PerceptionOptions {
  RoadSegmentationOptions segmentation;
  BevOptions bev;
  // Scans with more points are refused (INVALID_ARGUMENT): a guard against garbage input.
  size_t max_points = 500000;
  // LiDAR points nearer than this to the camera are not projected (meters).
  double min_feature_depth_m = 0.5;
  // Drop points the camera cannot see (the LiDAR, mounted higher, sees behind objects).
  bool filter_occluded = true;
  OcclusionFilterOptions occlusion;
  // How landmark matches are scored (Match).
  LandmarkScoreOptions score;
};

absl::Status ValidatePerceptionOptions(const PerceptionOptions& options);

// One frame as perception sees it: the scan in the vehicle frame, and optionally a camera image.
struct FrameInput {
  std::vector<ScanPoint> scan;
  std::optional<CameraImage> image;
  CameraModel camera;
  uint64_t frame_seed = 0;
};

struct StageTimes {
  double segmentation_ms = 0, bev_ms = 0, esdf_ms = 0, features_ms = 0, matching_ms = 0;
};

struct PerceptionOutput {
  std::vector<PointLabel> labels;       // one per scan point
  Grid road_mask;                       // 1 = road
  Grid esdf;                            // meters, positive on road
  std::vector<FeaturePoint> feature_points;  // the set L (their features: Perception::Match)
  int road_points = 0;
  StageTimes times;
};

// Ground-level LiDAR points by class, vehicle frame (x, y): road, and curb or off-road.
struct GroundSamples {
  std::vector<Eigen::Vector2f> road, offroad;
};
// Up to `max_per_class` points of each class, evenly strided over the scan (deterministic; the
// scan order is the sensor's firing order, so the stride spreads them over the sweep).
GroundSamples SampleGroundPoints(const std::vector<ScanPoint>& scan, const std::vector<PointLabel>& labels,
                                 int max_per_class);

// Obstacle points (PointLabel::kObstacle, at most max_height_m above the vehicle frame's ground:
// what the car cannot pass under) within range_m horizontally of (ox, oy), one per cell_m × cell_m
// cell (the first in scan order), vehicle frame (x, y). Empty for range_m <= 0 or mismatched labels.
std::vector<Eigen::Vector2f> SampleObstaclePoints(const std::vector<ScanPoint>& scan,
                                                  const std::vector<PointLabel>& labels, double ox, double oy,
                                                  double range_m, double max_height_m, double cell_m);

// The perception pipeline: road segmentation → BEV road mask → ESDF, and the feature points L
// with their vision-language features. Stateless between frames; thread-safe (const methods).
class Perception {
 public:
  // `image_encoder` may be null (no camera features: matching then finds nothing). `text_encoder`
  // encodes the score's background texts once (kSoftmax); when null the softmax runs over the
  // landmark queries alone. Errors: invalid options, the text encoder's errors, a text encoder
  // whose dimension differs from the image encoder's.
  static absl::StatusOr<std::unique_ptr<Perception>> Create(const PerceptionOptions& options,
                                                           std::shared_ptr<const ImageFeatureEncoder> image_encoder,
                                                           std::shared_ptr<const text::TextEncoder> text_encoder = nullptr);

  absl::StatusOr<PerceptionOutput> Process(const FrameInput& frame) const;
  // Algorithm 1's matching step for K landmark features (columns, D × K, unit norm) against a
  // processed frame (`output` of Process(frame)), scored as options().score says: the cosines of
  // the queries with the features at L's pixels, from the image encoder
  // (ImageFeatureEncoder::Similarities; no D × |L| feature matrix is built).
  absl::StatusOr<std::vector<LandmarkMatch>> Match(const FrameInput& frame, const PerceptionOutput& output,
                                                   const Eigen::MatrixXf& landmark_features) const;

  int feature_dimension() const { return encoder_ ? encoder_->dimension() : 0; }
  const PerceptionOptions& options() const { return options_; }

 private:
  Perception(PerceptionOptions options, std::shared_ptr<const ImageFeatureEncoder> encoder)
      : options_(std::move(options)), encoder_(std::move(encoder)) {}
  PerceptionOptions options_;
  std::shared_ptr<const ImageFeatureEncoder> encoder_;
  Eigen::MatrixXf background_;  // D × |background_texts| (kSoftmax with a text encoder)
};

}  // namespace altpilot::perception

#endif  // ALTPILOT_SERVICES_PERCEPTION_PERCEPTION_H_
