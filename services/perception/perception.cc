#include "services/perception/perception.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "absl/strings/str_cat.h"

namespace altpilot::perception {
namespace {

double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

absl::Status ValidatePerceptionOptions(const PerceptionOptions& o) {
  if (auto s = ValidateRoadSegmentationOptions(o.segmentation); !s.ok()) return s;
  if (auto s = ValidateBevOptions(o.bev); !s.ok()) return s;
  if (o.max_points < 1) return absl::InvalidArgumentError("perception options: max_points must be >= 1");
  if (!(o.min_feature_depth_m >= 0)) return absl::InvalidArgumentError("perception options: min_feature_depth_m must be >= 0");
  if (auto s = ValidateOcclusionFilterOptions(o.occlusion); !s.ok()) return s;
  if (auto s = ValidateLandmarkScoreOptions(o.score); !s.ok()) return s;
  return absl::OkStatus();
}

absl::StatusOr<std::unique_ptr<Perception>> Perception::Create(const PerceptionOptions& options,
                                                               std::shared_ptr<const ImageFeatureEncoder> encoder,
                                                               std::shared_ptr<const text::TextEncoder> text_encoder) {
  if (auto s = ValidatePerceptionOptions(options); !s.ok()) return s;
  std::unique_ptr<Perception> p(new Perception(options, std::move(encoder)));
  const auto& texts = options.score.background_texts;
  if (text_encoder && p->encoder_ && options.score.score == LandmarkScoreOptions::Score::kSoftmax && !texts.empty()) {
    if (text_encoder->dimension() != p->encoder_->dimension()) {
      return absl::InvalidArgumentError(absl::StrCat("the text encoder's dimension ", text_encoder->dimension(),
                                                     " differs from the image encoder's ", p->encoder_->dimension()));
    }
    p->background_.resize(text_encoder->dimension(), static_cast<Eigen::Index>(texts.size()));
    for (size_t i = 0; i < texts.size(); ++i) {
      auto f = text_encoder->Encode(texts[i]);
      if (!f.ok()) return f.status();
      p->background_.col(static_cast<Eigen::Index>(i)) = *f;  // unit norm (TextEncoder contract)
    }
  }
  return p;
}

absl::StatusOr<PerceptionOutput> Perception::Process(const FrameInput& frame) const {
  PerceptionOutput out;
  auto t0 = std::chrono::steady_clock::now();
  internal::ScanSectors sectors;  // sorted once, read by the segmentation and the BEV mask
  auto labels = SegmentRoad(frame.scan, options_.segmentation, options_.max_points, &sectors);
  if (!labels.ok()) return labels.status();
  out.labels = std::move(*labels);
  for (PointLabel l : out.labels) out.road_points += l == PointLabel::kRoad;
  out.times.segmentation_ms = MsSince(t0);

  t0 = std::chrono::steady_clock::now();
  auto mask = BuildRoadMask(frame.scan, out.labels, options_.bev, &sectors);
  if (!mask.ok()) return mask.status();
  out.road_mask = std::move(*mask);
  out.times.bev_ms = MsSince(t0);

  t0 = std::chrono::steady_clock::now();
  out.esdf = ComputeEsdf(out.road_mask);
  out.times.esdf_ms = MsSince(t0);

  if (frame.image && encoder_) {
    t0 = std::chrono::steady_clock::now();
    if (auto s = ValidateCameraModel(frame.camera); !s.ok()) return s;
    if (auto s = encoder_->Validate(*frame.image); !s.ok()) return s;
    out.feature_points = ProjectIntoImage(frame.scan, frame.camera, options_.min_feature_depth_m);
    if (options_.filter_occluded) {
      out.feature_points = FilterOccludedPoints(out.feature_points, frame.camera, options_.occlusion);
    }
    out.times.features_ms = MsSince(t0);
  }
  return out;
}

absl::StatusOr<std::vector<LandmarkMatch>> Perception::Match(const FrameInput& frame, const PerceptionOutput& output,
                                                             const Eigen::MatrixXf& landmark_features) const {
  if (output.feature_points.empty() || !frame.image || !encoder_) {
    std::vector<LandmarkMatch> none(landmark_features.cols());
    for (int k = 0; k < static_cast<int>(none.size()); ++k) none[k].landmark = k;
    return none;
  }
  if (landmark_features.rows() != encoder_->dimension()) {
    return absl::InvalidArgumentError(absl::StrCat("landmark features have dimension ", landmark_features.rows(),
                                                   "; the image encoder's is ", encoder_->dimension()));
  }
  if (!landmark_features.allFinite()) {
    return absl::InvalidArgumentError("landmark matching: the landmark features have non-finite values");
  }
  std::vector<Eigen::Vector2i> pixels;
  pixels.reserve(output.feature_points.size());
  for (const auto& p : output.feature_points) pixels.emplace_back(p.u, p.v);
  if (options_.score.score == LandmarkScoreOptions::Score::kSoftmax) {
    const SoftmaxClasses classes = MakeSoftmaxClasses(landmark_features, background_);
    auto cosines = encoder_->Similarities(*frame.image, pixels, classes.features, frame.frame_seed);
    if (!cosines.ok()) return cosines.status();
    return MatchSoftmaxFromCosines(output.feature_points, classes, *cosines, options_.score.temperature);
  }
  auto cosines = encoder_->Similarities(*frame.image, pixels, landmark_features, frame.frame_seed);
  if (!cosines.ok()) return cosines.status();
  return MatchLandmarksFromCosines(output.feature_points, *cosines);
}

std::vector<Eigen::Vector2f> SampleObstaclePoints(const std::vector<ScanPoint>& scan,
                                                  const std::vector<PointLabel>& labels, double ox, double oy,
                                                  double range_m, double max_height_m, double cell_m) {
  std::vector<Eigen::Vector2f> out;
  if (!(range_m > 0) || !(cell_m > 0) || labels.size() != scan.size()) return out;
  const int half = static_cast<int>(std::ceil(range_m / cell_m));
  const int side = 2 * half + 1;
  std::vector<bool> taken(static_cast<size_t>(side) * side, false);
  for (size_t i = 0; i < scan.size(); ++i) {
    if (labels[i] != PointLabel::kObstacle || scan[i].xyz.z() > max_height_m) continue;
    const double dx = scan[i].xyz.x() - ox, dy = scan[i].xyz.y() - oy;
    if (dx * dx + dy * dy > range_m * range_m) continue;
    const int cx = std::clamp(static_cast<int>(std::floor(dx / cell_m)) + half, 0, side - 1);
    const int cy = std::clamp(static_cast<int>(std::floor(dy / cell_m)) + half, 0, side - 1);
    const size_t cell = static_cast<size_t>(cy) * side + cx;
    if (taken[cell]) continue;
    taken[cell] = true;
    out.push_back(scan[i].xyz.head<2>());
  }
  return out;
}

GroundSamples SampleGroundPoints(const std::vector<ScanPoint>& scan, const std::vector<PointLabel>& labels,
                                 int max_per_class) {
  GroundSamples out;
  if (max_per_class <= 0 || labels.size() != scan.size()) return out;
  size_t road = 0, offroad = 0;
  for (PointLabel l : labels) {
    road += l == PointLabel::kRoad;
    offroad += l == PointLabel::kCurb || l == PointLabel::kOffRoad;
  }
  // Take the k-th point of a class when floor(k·max/count) advances: exactly min(max, count) points.
  const auto take = [max_per_class](size_t k, size_t count) {
    const size_t m = static_cast<size_t>(max_per_class);
    return count <= m || (k * m) / count != ((k + 1) * m) / count;
  };
  size_t kr = 0, ko = 0;
  for (size_t i = 0; i < scan.size(); ++i) {
    const Eigen::Vector2f xy = scan[i].xyz.head<2>();
    if (labels[i] == PointLabel::kRoad) {
      if (take(kr++, road)) out.road.push_back(xy);
    } else if (labels[i] == PointLabel::kCurb || labels[i] == PointLabel::kOffRoad) {
      if (take(ko++, offroad)) out.offroad.push_back(xy);
    }
  }
  return out;
}

}  // namespace altpilot::perception
