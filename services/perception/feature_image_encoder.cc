// Bilinear sampling of a delivered feature image at pixels (see feature_image_encoder.h).
#include "services/perception/feature_image_encoder.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"

namespace altpilot::perception {

absl::Status ValidateFeatureImage(const CameraImage& image) {
  const FeatureImage& f = image.features;
  if (image.width < 1 || image.height < 1 || f.patch_px < 1 || f.dimension < 1 || f.grid_width < 1 ||
      f.grid_height < 1) {
    return absl::InvalidArgumentError(absl::StrCat("feature image: sizes must be >= 1 (image ", image.width, " x ",
                                                   image.height, ", grid ", f.grid_width, " x ", f.grid_height,
                                                   ", patch ", f.patch_px, " px, dimension ", f.dimension, ")"));
  }
  if (f.grid_width != (image.width + f.patch_px - 1) / f.patch_px ||
      f.grid_height != (image.height + f.patch_px - 1) / f.patch_px) {
    return absl::InvalidArgumentError(absl::StrCat("feature image: a ", f.grid_width, " x ", f.grid_height,
                                                   " grid of ", f.patch_px, " px patches does not cover a ",
                                                   image.width, " x ", image.height, " image"));
  }
  const size_t expected = static_cast<size_t>(f.grid_width) * f.grid_height * f.dimension;
  if (f.values.size() != expected) {
    return absl::InvalidArgumentError(
        absl::StrCat("feature image: ", f.values.size(), " values; the grid and dimension need ", expected));
  }
  if (!std::isfinite(f.scale) || f.scale <= 0) {
    return absl::InvalidArgumentError(absl::StrCat("feature image: scale must be finite and > 0, got ", f.scale));
  }
  return absl::OkStatus();
}

absl::StatusOr<Eigen::MatrixXf> FeatureImageEncoder::EncodePixels(const CameraImage& image,
                                                                  const std::vector<Eigen::Vector2i>& pixels,
                                                                  uint64_t /*frame_seed*/) const {
  if (absl::Status s = ValidateFeatureImage(image); !s.ok()) return s;
  const FeatureImage& f = image.features;
  if (f.dimension != dimension_) {
    return absl::InvalidArgumentError(
        absl::StrCat("feature image has dimension ", f.dimension, "; the encoder expects ", dimension_));
  }
  const int d = f.dimension, gw = f.grid_width, gh = f.grid_height;
  Eigen::MatrixXf out = Eigen::MatrixXf::Zero(d, static_cast<Eigen::Index>(pixels.size()));
  for (size_t n = 0; n < pixels.size(); ++n) {
    const int u = pixels[n].x(), v = pixels[n].y();
    if (u < 0 || v < 0 || u >= image.width || v >= image.height) {
      return absl::InvalidArgumentError(absl::StrCat("pixel ", n, " at (", u, ", ", v, ") lies outside the ",
                                                     image.width, " x ", image.height, " image"));
    }
    const double x = std::clamp((u + 0.5) / f.patch_px - 0.5, 0.0, gw - 1.0);
    const double y = std::clamp((v + 0.5) / f.patch_px - 0.5, 0.0, gh - 1.0);
    const int i0 = static_cast<int>(x), j0 = static_cast<int>(y);
    const int i1 = std::min(i0 + 1, gw - 1), j1 = std::min(j0 + 1, gh - 1);
    const auto fx = static_cast<float>(x - i0), fy = static_cast<float>(y - j0);
    auto column = out.col(static_cast<Eigen::Index>(n));
    const auto add = [&](int i, int j, float w) {
      if (w == 0) return;
      const int8_t* p = f.values.data() + (static_cast<size_t>(j) * gw + i) * d;
      for (int k = 0; k < d; ++k) column(k) += w * p[k];
    };
    add(i0, j0, (1 - fx) * (1 - fy));
    add(i1, j0, fx * (1 - fy));
    add(i0, j1, (1 - fx) * fy);
    add(i1, j1, fx * fy);
    const float norm = column.norm();
    if (norm > 0) column /= norm;  // the scale cancels in the normalization
  }
  return out;
}

}  // namespace altpilot::perception
