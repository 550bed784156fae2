#include "services/perception/image_feature_encoder.h"

#include "absl/strings/str_cat.h"

namespace altpilot::perception {

absl::StatusOr<PixelSimilarities> ImageFeatureEncoder::Similarities(const CameraImage& image,
                                                                    const std::vector<Eigen::Vector2i>& pixels,
                                                                    const Eigen::MatrixXf& queries,
                                                                    uint64_t frame_seed) const {
  if (queries.cols() > 0 && queries.rows() != dimension()) {
    return absl::InvalidArgumentError(absl::StrCat("queries have dimension ", queries.rows(), "; the image encoder's is ",
                                                   dimension()));
  }
  auto features = EncodePixels(image, pixels, frame_seed);
  if (!features.ok()) return features.status();
  PixelSimilarities out;
  out.cosines = queries.transpose() * *features;
  out.has_feature.resize(pixels.size());
  for (size_t n = 0; n < pixels.size(); ++n) {
    out.has_feature[n] = features->col(static_cast<Eigen::Index>(n)).squaredNorm() > 0;
  }
  return out;
}

}  // namespace altpilot::perception
