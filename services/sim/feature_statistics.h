#ifndef ALTPILOT_SERVICES_SIM_FEATURE_STATISTICS_H_
#define ALTPILOT_SERVICES_SIM_FEATURE_STATISTICS_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "services/sim/sensors.h"
#include "services/sim/sim_feature_encoder.h"
#include "services/sim/world_types.h"

// How the delivered features of a frame relate to the truth (`altpilot sim render`'s
// features.json, the calibration tests): truth-side only, never seen by the car.
namespace altpilot::sim {

struct ObjectFeatureStatistics {
  int object = -1;            // world object index
  std::string tag;
  bool mapped = false;        // the object is a landmark of the car's given map
  bool distractor = false;    // not of a landmark kind (a parked car, a pole, a tree)
  double distance_m = 0.0;    // from the vehicle to the object's position
  int pixels = 0;             // the object's pixels in the label image
  // Means over the object's pixels of the cosine of the delivered feature (SampleFeature) to its
  // own tag, to the other landmark-kind tag of the vocabulary with the highest such mean
  // (`best_other_tag`), and the
  // mean over the frame's background pixels (surfaces hit, not sky) of the cosine to its own tag.
  double cos_own = 0.0, cos_best_other = 0.0, cos_background = 0.0;
  std::string best_other_tag;
};

struct FrameFeatureStatistics {
  std::vector<ObjectFeatureStatistics> objects;  // objects with >= min_pixels pixels, by index
  // Means over the landmark-kind (non-distractor) entries of `objects` (0 when there are none).
  int landmark_objects = 0;
  double cos_own_mean = 0.0, cos_best_other_mean = 0.0, cos_background_mean = 0.0;
};

// `labels` and `features` of one frame (the same size), `mapped[i]` for world object i (missing
// entries count as unmapped). An object is in view when it covers at least `min_pixels` pixels;
// the default, one patch's area, is the least a patch model can resolve (a smaller object never
// dominates a patch). A vocabulary without another landmark kind gives cos_best_other = 0.
FrameFeatureStatistics ComputeFeatureStatistics(const LabelImage& labels, const QuantizedFeatureImage& features,
                                                const SimFeatureEncoder& encoder,
                                                const std::vector<LandmarkObject>& objects,
                                                const std::vector<bool>& mapped, const Eigen::Vector2d& vehicle_xy,
                                                int min_pixels = -1);  // -1: patch_px²

}  // namespace altpilot::sim

#endif  // ALTPILOT_SERVICES_SIM_FEATURE_STATISTICS_H_
