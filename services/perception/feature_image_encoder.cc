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

namespace {

// The patches of the feature image that a pixel's feature interpolates, and their weights: a, b
// along u, c, d one row down (b = a + 1, c = a + grid_width, d = c + 1 whenever their weight is
// nonzero; at the border the clamp leaves their weights 0).
struct Quad {
  int a, b, c, d;
  float wa, wb, wc, wd;
};

absl::StatusOr<Quad> QuadAt(const CameraImage& image, size_t n, const Eigen::Vector2i& pixel) {
  const FeatureImage& f = image.features;
  const int u = pixel.x(), v = pixel.y();
  if (u < 0 || v < 0 || u >= image.width || v >= image.height) {
    return absl::InvalidArgumentError(absl::StrCat("pixel ", n, " at (", u, ", ", v, ") lies outside the ", image.width,
                                                   " x ", image.height, " image"));
  }
  const int gw = f.grid_width, gh = f.grid_height;
  const double x = std::clamp((u + 0.5) / f.patch_px - 0.5, 0.0, gw - 1.0);
  const double y = std::clamp((v + 0.5) / f.patch_px - 0.5, 0.0, gh - 1.0);
  const int i0 = static_cast<int>(x), j0 = static_cast<int>(y);
  const int i1 = std::min(i0 + 1, gw - 1), j1 = std::min(j0 + 1, gh - 1);
  const auto fx = static_cast<float>(x - i0), fy = static_cast<float>(y - j0);
  return Quad{j0 * gw + i0, j0 * gw + i1, j1 * gw + i0, j1 * gw + i1,
              (1 - fx) * (1 - fy), fx * (1 - fy), (1 - fx) * fy, fx * fy};
}

absl::Status CheckImage(const CameraImage& image, int dimension) {
  if (absl::Status s = ValidateFeatureImage(image); !s.ok()) return s;
  if (image.features.dimension != dimension) {
    return absl::InvalidArgumentError(
        absl::StrCat("feature image has dimension ", image.features.dimension, "; the encoder expects ", dimension));
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status FeatureImageEncoder::Validate(const CameraImage& image) const { return CheckImage(image, dimension_); }

absl::StatusOr<Eigen::MatrixXf> FeatureImageEncoder::EncodePixels(const CameraImage& image,
                                                                  const std::vector<Eigen::Vector2i>& pixels,
                                                                  uint64_t /*frame_seed*/) const {
  if (absl::Status s = CheckImage(image, dimension_); !s.ok()) return s;
  const FeatureImage& f = image.features;
  const int d = f.dimension;
  Eigen::MatrixXf out = Eigen::MatrixXf::Zero(d, static_cast<Eigen::Index>(pixels.size()));
  for (size_t n = 0; n < pixels.size(); ++n) {
    const absl::StatusOr<Quad> q = QuadAt(image, n, pixels[n]);
    if (!q.ok()) return q.status();
    auto column = out.col(static_cast<Eigen::Index>(n));
    const auto add = [&](int cell, float w) {
      if (w == 0) return;
      const int8_t* p = f.values.data() + static_cast<size_t>(cell) * d;
      for (int k = 0; k < d; ++k) column(k) += w * p[k];
    };
    add(q->a, q->wa);
    add(q->b, q->wb);
    add(q->c, q->wc);
    add(q->d, q->wd);
    const float norm = column.norm();
    if (norm > 0) column /= norm;  // the scale cancels in the normalization
  }
  return out;
}

absl::StatusOr<PixelSimilarities> FeatureImageEncoder::Similarities(const CameraImage& image,
                                                                    const std::vector<Eigen::Vector2i>& pixels,
                                                                    const Eigen::MatrixXf& queries,
                                                                    uint64_t /*frame_seed*/) const {
  if (absl::Status s = CheckImage(image, dimension_); !s.ok()) return s;
  if (queries.cols() > 0 && queries.rows() != dimension_) {
    return absl::InvalidArgumentError(absl::StrCat("queries have dimension ", queries.rows(), "; the image encoder's is ",
                                                   dimension_));
  }
  const FeatureImage& f = image.features;
  const int gw = f.grid_width, cells = f.grid_width * f.grid_height;
  std::vector<Quad> quads;
  quads.reserve(pixels.size());
  for (size_t n = 0; n < pixels.size(); ++n) {
    absl::StatusOr<Quad> q = QuadAt(image, n, pixels[n]);
    if (!q.ok()) return q.status();
    quads.push_back(*q);
  }
  // The patches as float columns (the int8 values; the scale cancels in the cosine). Their dot
  // products are sums of integer products, exact in float up to D = 1,040 (127² · D < 2^24).
  const Eigen::MatrixXf patches =
      Eigen::Map<const Eigen::Matrix<int8_t, Eigen::Dynamic, Eigen::Dynamic>>(f.values.data(), f.dimension, cells)
          .cast<float>();
  const Eigen::MatrixXf dots = queries.transpose() * patches;  // K × cells
  // Each patch's squared norm and its dot products with the patch to the right (r), below (dn),
  // below right (dr), and that of the right patch with the one below (x): every pair of a quad.
  std::vector<float> self(cells), r(cells, 0), dn(cells, 0), dr(cells, 0), x(cells, 0);
  for (int c = 0; c < cells; ++c) {
    const bool right = c % gw + 1 < gw, down = c + gw < cells;
    self[c] = patches.col(c).squaredNorm();
    if (right) r[c] = patches.col(c).dot(patches.col(c + 1));
    if (down) dn[c] = patches.col(c).dot(patches.col(c + gw));
    if (right && down) {
      dr[c] = patches.col(c).dot(patches.col(c + gw + 1));
      x[c] = patches.col(c + 1).dot(patches.col(c + gw));
    }
  }
  const Eigen::Index k = queries.cols(), n = static_cast<Eigen::Index>(pixels.size());
  PixelSimilarities out;
  out.cosines.setZero(k, n);
  out.has_feature.assign(pixels.size(), 0);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Quad& q = quads[static_cast<size_t>(i)];
    // |Σ w_p g_p|² over the quad's pairs; a zero weight's patch may be a clamped duplicate.
    const float norm2 = q.wa * q.wa * self[q.a] + q.wb * q.wb * self[q.b] + q.wc * q.wc * self[q.c] +
                        q.wd * q.wd * self[q.d] +
                        2 * (q.wa * q.wb * r[q.a] + q.wa * q.wc * dn[q.a] + q.wa * q.wd * dr[q.a] +
                             q.wb * q.wc * x[q.a] + q.wb * q.wd * dn[q.b] + q.wc * q.wd * r[q.c]);
    // A blend that cancels (neighbouring patches of opposite features) loses the Gram form's
    // precision: such a point's feature is blended and normed directly, as EncodePixels does.
    const float unmixed = q.wa * q.wa * self[q.a] + q.wb * q.wb * self[q.b] + q.wc * q.wc * self[q.c] +
                          q.wd * q.wd * self[q.d];
    if (norm2 < 1e-3f * unmixed) {
      const Eigen::VectorXf blend = q.wa * patches.col(q.a) + q.wb * patches.col(q.b) + q.wc * patches.col(q.c) +
                                    q.wd * patches.col(q.d);
      const float norm = blend.norm();
      if (!(norm > 0)) continue;
      out.has_feature[static_cast<size_t>(i)] = 1;
      out.cosines.col(i) = queries.transpose() * (blend / norm);
      continue;
    }
    if (!(norm2 > 0)) continue;
    out.has_feature[static_cast<size_t>(i)] = 1;
    const float inv = 1.0f / std::sqrt(norm2);
    for (Eigen::Index j = 0; j < k; ++j) {
      float dot = 0;
      if (q.wa != 0) dot += q.wa * dots(j, q.a);
      if (q.wb != 0) dot += q.wb * dots(j, q.b);
      if (q.wc != 0) dot += q.wc * dots(j, q.c);
      if (q.wd != 0) dot += q.wd * dots(j, q.d);
      out.cosines(j, i) = dot * inv;
    }
  }
  return out;
}

}  // namespace altpilot::perception
