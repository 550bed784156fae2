#ifndef ALTPILOT_SERVICES_PERCEPTION_IMAGE_FEATURE_ENCODER_H_
#define ALTPILOT_SERVICES_PERCEPTION_IMAGE_FEATURE_ENCODER_H_

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "absl/status/statusor.h"
#include "services/perception/perception_types.h"

namespace altpilot::perception {

// Vision-language features at patch resolution as the camera delivers them (the wire format of
// vehicle.proto's FeatureImage): patch (i, j) covers pixels u ∈ [i·patch_px, (i+1)·patch_px),
// v ∈ [j·patch_px, (j+1)·patch_px); component k of patch (i, j) is
// scale · values[(j·grid_width + i)·dimension + k].
struct FeatureImage {
  int grid_width = 0, grid_height = 0, patch_px = 0, dimension = 0;
  float scale = 0.0f;
  std::vector<int8_t> values;
};

// A camera frame as perception receives it: the image size (pixels) and its features. A camera
// that sends RGB instead would be served by an ImageFeatureEncoder running a model on it.
struct CameraImage {
  int width = 0, height = 0;
  FeatureImage features;
};

// Cosine similarities between K queries and the features at N pixels.
struct PixelSimilarities {
  // K × N, row-major (each query's row contiguous for its argmax); 0 where a pixel has no feature.
  Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> cosines;
  std::vector<uint8_t> has_feature;  // per pixel: 1 when its feature is nonzero
};

// Vision-language features at given pixels, in the same space as the map's landmark tag features.
// This interface is where a real image encoder plugs in.
class ImageFeatureEncoder {
 public:
  virtual ~ImageFeatureEncoder() = default;
  virtual std::string name() const = 0;
  virtual int dimension() const = 0;
  // OK when the encoder can read `image` (perception checks each frame before it is matched).
  virtual absl::Status Validate(const CameraImage& /*image*/) const { return absl::OkStatus(); }
  // One unit-norm column per pixel (zero column where the encoder sees nothing). `frame_seed` makes
  // stochastic encoders reproducible. INVALID_ARGUMENT for pixels outside the image or an image
  // the encoder cannot read.
  virtual absl::StatusOr<Eigen::MatrixXf> EncodePixels(const CameraImage& image,
                                                       const std::vector<Eigen::Vector2i>& pixels,
                                                       uint64_t frame_seed) const = 0;
  // The cosine between each query (columns of `queries`, D × K, unit norm) and each pixel's feature:
  // queriesᵀ · EncodePixels(image, pixels, frame_seed), which is what this default computes. An
  // encoder whose features are linear in a coarser grid than the pixels computes it there
  // (FeatureImageEncoder), at a fraction of the cost; results agree to float rounding.
  // INVALID_ARGUMENT as EncodePixels, and when the queries' dimension is not dimension().
  virtual absl::StatusOr<PixelSimilarities> Similarities(const CameraImage& image,
                                                         const std::vector<Eigen::Vector2i>& pixels,
                                                         const Eigen::MatrixXf& queries, uint64_t frame_seed) const;
};

}  // namespace altpilot::perception

#endif  // ALTPILOT_SERVICES_PERCEPTION_IMAGE_FEATURE_ENCODER_H_
