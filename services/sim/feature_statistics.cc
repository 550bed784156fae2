// Per-object cosine statistics of a frame's delivered features (see feature_statistics.h). The
// mean cosine of unit features to a tag is the cosine of their (unnormalized) mean to the tag, so
// each object and the background keep one summed feature.
#include "services/sim/feature_statistics.h"

#include <map>

namespace altpilot::sim {

FrameFeatureStatistics ComputeFeatureStatistics(const LabelImage& labels, const QuantizedFeatureImage& features,
                                                const SimFeatureEncoder& encoder,
                                                const std::vector<LandmarkObject>& objects,
                                                const std::vector<bool>& mapped, const Eigen::Vector2d& vehicle_xy,
                                                int min_pixels) {
  FrameFeatureStatistics out;
  const int d = encoder.dimension();
  if (labels.width != features.image_width || labels.height != features.image_height || features.dimension != d ||
      labels.labels.size() != static_cast<size_t>(labels.width) * labels.height) {
    return out;
  }
  struct Sum {
    Eigen::VectorXf feature;
    int pixels = 0;
  };
  std::map<int, Sum> by_object;
  Sum background{Eigen::VectorXf::Zero(d), 0};
  Eigen::VectorXf f(d);
  for (int v = 0; v < labels.height; ++v) {
    for (int u = 0; u < labels.width; ++u) {
      const Label l = labels.at(u, v);
      const bool landmark = IsLandmarkLabel(l) && static_cast<size_t>(l - kFirstLandmarkLabel) < objects.size();
      const bool surface = !IsLandmarkLabel(l) && l != LabelOf(SurfaceClass::kNone);
      if (!landmark && !surface) continue;
      SampleFeature(features, u, v, f);
      Sum& s = landmark ? by_object[l - kFirstLandmarkLabel] : background;
      if (s.feature.size() == 0) s.feature = Eigen::VectorXf::Zero(d);
      s.feature += f;
      ++s.pixels;
    }
  }
  if (background.pixels > 0) background.feature /= static_cast<float>(background.pixels);
  const Eigen::MatrixXf& vocabulary = encoder.vocabulary_features();
  if (min_pixels < 0) min_pixels = features.patch_px * features.patch_px;
  for (const auto& [object, sum] : by_object) {
    if (sum.pixels < min_pixels) continue;
    ObjectFeatureStatistics s;
    s.object = object;
    s.tag = objects[static_cast<size_t>(object)].tag;
    s.mapped = static_cast<size_t>(object) < mapped.size() && mapped[static_cast<size_t>(object)];
    s.distractor = objects[static_cast<size_t>(object)].distractor;
    s.distance_m = (objects[static_cast<size_t>(object)].position - vehicle_xy).norm();
    s.pixels = sum.pixels;
    const Eigen::VectorXf mean = sum.feature / static_cast<float>(sum.pixels);
    const Eigen::VectorXf cosines = vocabulary.transpose() * mean;
    const int own = encoder.object_kind(static_cast<size_t>(object));
    s.cos_own = cosines(own);
    s.cos_background = background.pixels > 0 ? vocabulary.col(own).dot(background.feature) : 0.0;
    int best = -1;
    for (int k = 0; k < cosines.size(); ++k) {
      if (k != own && encoder.landmark_kind(k) && (best < 0 || cosines(k) > cosines(best))) best = k;
    }
    if (best >= 0) {
      s.cos_best_other = cosines(best);
      s.best_other_tag = encoder.vocabulary()[static_cast<size_t>(best)];
    }
    out.objects.push_back(std::move(s));
  }
  for (const auto& s : out.objects) {
    if (s.distractor) continue;
    ++out.landmark_objects;
    out.cos_own_mean += s.cos_own;
    out.cos_best_other_mean += s.cos_best_other;
    out.cos_background_mean += s.cos_background;
  }
  if (out.landmark_objects > 0) {
    const auto n = static_cast<double>(out.landmark_objects);
    out.cos_own_mean /= n;
    out.cos_best_other_mean /= n;
    out.cos_background_mean /= n;
  }
  return out;
}

}  // namespace altpilot::sim
