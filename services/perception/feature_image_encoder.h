#ifndef ALTPILOT_SERVICES_PERCEPTION_FEATURE_IMAGE_ENCODER_H_
#define ALTPILOT_SERVICES_PERCEPTION_FEATURE_IMAGE_ENCODER_H_

#include <string>

#include "absl/status/status.h"
#include "services/perception/image_feature_encoder.h"

namespace altpilot::perception {

// OK when the feature image is well formed for a width × height camera image: grid and patch
// sizes >= 1, the grid covers the image exactly (grid_width = ⌈width / patch_px⌉, likewise the
// height), values.size() = grid_width · grid_height · dimension, scale finite and > 0.
absl::Status ValidateFeatureImage(const CameraImage& image);

// The ImageFeatureEncoder of a camera that delivers a feature image (the simulator's, or any
// pixel-aligned model run on the car): the feature at pixel (u, v) is the bilinear interpolation,
// at the pixel's center (u + 0.5, v + 0.5), between the four nearest patch centers
// ((i + 0.5)·patch_px, (j + 0.5)·patch_px) (clamped at the border), normalized; a zero sample
// gives a zero column. Stateless and deterministic (frame_seed is unused); thread-safe.
class FeatureImageEncoder : public ImageFeatureEncoder {
 public:
  explicit FeatureImageEncoder(int dimension) : dimension_(dimension) {}

  std::string name() const override { return "feature_image"; }
  int dimension() const override { return dimension_; }

  // INVALID_ARGUMENT when the image fails ValidateFeatureImage or its dimension differs from
  // dimension().
  absl::Status Validate(const CameraImage& image) const override;
  // INVALID_ARGUMENT as Validate, or when a pixel lies outside the image.
  absl::StatusOr<Eigen::MatrixXf> EncodePixels(const CameraImage& image, const std::vector<Eigen::Vector2i>& pixels,
                                               uint64_t frame_seed) const override;
  // Scored on the patch grid, not per pixel: the interpolated feature is a weighted sum of four
  // patch features, so its dot product with a query is the same sum of the patches' dot products,
  // and its norm follows from the patches' pairwise dot products (the four of a patch's quad).
  // One K × cells product and 5 dot products per cell instead of a D-vector per pixel and a
  // K × pixels product; the errors of EncodePixels.
  absl::StatusOr<PixelSimilarities> Similarities(const CameraImage& image, const std::vector<Eigen::Vector2i>& pixels,
                                                 const Eigen::MatrixXf& queries, uint64_t frame_seed) const override;

 private:
  int dimension_;
};

}  // namespace altpilot::perception

#endif  // ALTPILOT_SERVICES_PERCEPTION_FEATURE_IMAGE_ENCODER_H_
