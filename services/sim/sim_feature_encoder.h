#ifndef ALTPILOT_SERVICES_SIM_SIM_FEATURE_ENCODER_H_
#define ALTPILOT_SERVICES_SIM_SIM_FEATURE_ENCODER_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "absl/status/statusor.h"
#include "common/text/text_encoder.h"
#include "services/sim/sensors.h"
#include "services/sim/world_types.h"

namespace altpilot::sim {

// A simulated pixel-aligned vision-language model (LSeg / OpenSeg / CLIP patch features): what a
// car with a camera and such a model would deliver, in the space of the map's tag features. The
// model, its defaults and their calibration are described in docs/simulator.md
// ("Vision-language features"). Every weight below is of a unit vector before normalization.
struct SimFeatureOptions {
  // A near-oracle model for ablation: an object's appearance is its kind's text feature, a
  // surface's is its text's, no fading, iid per-patch noise of `oracle_noise` (cos ≈ 0.9 to the
  // own tag). Patch size and sampling stay as configured.
  bool oracle = false;
  double oracle_noise = 0.5;  // norm of the per-patch noise relative to the signal
  // Side of a square feature patch, pixels (the model's output stride); >= 1.
  int patch_px = 10;
  // Per-object appearance a = normalize(w_own·s·t_kind + w_rel·t_related + w_gen·g + w_self·r):
  // t_kind its tag's text feature, t_related the text feature of a related kind of the world's
  // vocabulary (drawn once per object, nearer kinds likelier), g the normalized mean of the
  // vocabulary's features (what every "thing" shares), r the object's own random direction;
  // s ∈ [1 − jitter, 1 + jitter] a per-object recognizability.
  double own_weight = 0.50;
  double related_weight = 0.30;
  double generic_weight = 0.10;
  double self_weight = 0.85;
  double appearance_jitter = 0.3;
  // Temperature of the related-kind draw: P(kind) ∝ exp(cos(t_kind, t_other) / temperature).
  double related_temperature = 0.1;
  // Surfaces (road, sidewalk, curb, building, grass, sky): b = normalize(w_surf·t_surface +
  // w_gen·g + r_surface), persistent per world.
  double surface_weight = 0.30;
  double surface_generic_weight = 0.20;
  // Contrast of an object pixel at depth d: 1 / (1 + (d / fade_distance_m)²), times
  // (1 − angle_weight·(1 − |cos incidence|)); the pixel is that mix of the object's appearance and
  // the scene's mean background.
  double fade_distance_m = 45.0;
  double angle_weight = 0.3;
  // Per-frame noise: a field of Gaussian vectors at nodes every `noise_correlation_px` pixels,
  // interpolated bilinearly over the patches (spatially correlated), of norm ≈ temporal_noise
  // relative to a unit feature.
  double temporal_noise = 0.35;
  int noise_correlation_px = 40;
  // Kinds a related appearance may come from when the world's vocabulary has a single kind.
  std::vector<std::string> fallback_related_tags = {"seat", "post", "sign", "box", "pole"};
};

absl::Status ValidateSimFeatureOptions(const SimFeatureOptions& options);

// Text of each surface class as a vision-language model would name it (kNone: "sky").
std::string SurfaceText(SurfaceClass c);

// Features at patch resolution: patch (i, j) covers pixels u ∈ [i·patch_px, (i+1)·patch_px),
// v ∈ [j·patch_px, (j+1)·patch_px) (the last row/column may be cut by the image's edge).
// `values` is row-major over patches with the dimension fastest:
// values[(j·grid_width + i)·dimension + k]. Each patch's feature is unit-norm.
struct FeatureImage {
  int grid_width = 0, grid_height = 0, patch_px = 0, dimension = 0;
  int image_width = 0, image_height = 0;
  std::vector<float> values;
};

// The same, quantized as it crosses to perception: value = scale · q, q ∈ [−127, 127].
struct QuantizedFeatureImage {
  int grid_width = 0, grid_height = 0, patch_px = 0, dimension = 0;
  int image_width = 0, image_height = 0;
  float scale = 0.0f;
  std::vector<int8_t> values;
};

// scale = max |value| / 127 (1 for an all-zero image); q = round(value / scale).
QuantizedFeatureImage Quantize(const FeatureImage& image);

// The delivered feature at pixel (u, v) (its center), as a consumer reads it: bilinear in the
// patch centers (clamped at the border) of the dequantized values, normalized (zero when the
// sample is zero). `out` must have `dimension` rows.
void SampleFeature(const QuantizedFeatureImage& image, int u, int v, Eigen::Ref<Eigen::VectorXf> out);

class SimFeatureEncoder {
 public:
  // `objects` are the world's landmark objects (object i has label LandmarkLabel(i)); the
  // appearances are drawn from `world_seed`. `options` must pass ValidateSimFeatureOptions.
  // Errors: INVALID_ARGUMENT for a null encoder or invalid options; the text encoder's errors.
  static absl::StatusOr<std::unique_ptr<SimFeatureEncoder>> Create(std::shared_ptr<const text::TextEncoder> encoder,
                                                                   const std::vector<LandmarkObject>& objects,
                                                                   uint64_t world_seed, SimFeatureOptions options);

  int dimension() const { return dimension_; }
  const SimFeatureOptions& options() const { return options_; }
  // Distinct tags of the world's objects (the vocabulary, distractor kinds included), with their
  // text features (columns); landmark_kind(k): some non-distractor object has tag k.
  const std::vector<std::string>& vocabulary() const { return vocabulary_; }
  bool landmark_kind(int kind) const { return landmark_kind_[static_cast<size_t>(kind)]; }
  const Eigen::MatrixXf& vocabulary_features() const { return vocabulary_features_; }
  // Index into vocabulary() of object i's tag, and of the related kind its appearance borrows
  // (-1 when it came from fallback_related_tags).
  int object_kind(size_t object) const { return object_kind_[object]; }
  int related_kind(size_t object) const { return related_kind_[object]; }
  const Eigen::MatrixXf& object_appearances() const { return appearances_; }

  // The feature image of a rendered frame. `frame_seed` draws the frame's noise (a frame does not
  // depend on other frames). INVALID_ARGUMENT when the image is malformed (sizes, missing depth
  // or incidence) or shows a landmark label beyond the objects.
  absl::StatusOr<FeatureImage> Encode(const LabelImage& image, uint64_t frame_seed) const;

 private:
  SimFeatureEncoder() = default;

  SimFeatureOptions options_;
  int dimension_ = 0;
  std::vector<std::string> vocabulary_;
  Eigen::MatrixXf vocabulary_features_;  // D × |vocabulary|
  std::vector<int> object_kind_, related_kind_;
  std::vector<bool> landmark_kind_;
  Eigen::MatrixXf appearances_;        // D × objects
  Eigen::MatrixXf surfaces_;           // D × (kLandmark + 1), indexed by SurfaceClass
  Eigen::VectorXf mean_background_;    // what a faded object tends to
};

}  // namespace altpilot::sim

#endif  // ALTPILOT_SERVICES_SIM_SIM_FEATURE_ENCODER_H_
