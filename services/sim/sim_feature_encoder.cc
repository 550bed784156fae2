// Simulated pixel-aligned vision-language features (the model of docs/simulator.md,
// "Vision-language features").
//
// Persistent (drawn once per world from the world seed, counter-based so nothing depends on
// draw order): each object's appearance and related kind, each surface's appearance. Per frame:
// the label image is reduced to patches (a patch's content is the area-weighted mix of what
// covers it; an object pixel contributes contrast·a + (1 − contrast)·background), a spatially
// correlated noise field seeded by the frame seed is added, and every patch is normalized.
#include "services/sim/sim_feature_encoder.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "common/random.h"

namespace altpilot::sim {
namespace {

constexpr uint64_t kRelatedSalt = 0x72656c617465642dULL;
constexpr uint64_t kSelfSalt = 0x73656c662d646972ULL;
constexpr uint64_t kJitterSalt = 0x6a69747465722d31ULL;
constexpr uint64_t kSurfaceSalt = 0x737572666163652dULL;
constexpr uint64_t kNoiseSalt = 0x6e6f6973652d7069ULL;
constexpr int kSurfaceCount = static_cast<int>(SurfaceClass::kLandmark) + 1;

uint64_t Hash(uint64_t seed, uint64_t salt, uint64_t index) {
  return random::SplitMix64(random::SplitMix64(seed ^ salt) ^ index);
}

// Standard normal samples by inversion: the 4096 quantiles Φ⁻¹((k + ½) / 4096) (|g| ≤ 3.7),
// rescaled to unit variance, picked by 12-bit fields of a SplitMix64 stream (five per draw).
constexpr int kQuantileBits = 12;
constexpr int kQuantiles = 1 << kQuantileBits;
constexpr int kSamplesPerDraw = 64 / kQuantileBits;
constexpr uint64_t kWeylStep = 0x9e3779b97f4a7c15ULL;

const std::array<float, kQuantiles>& NormalQuantiles() {
  static const std::array<float, kQuantiles>* const table = [] {
    auto* t = new std::array<float, kQuantiles>();  // never destroyed: no exit-time order
    double sum_sq = 0;
    for (int k = 0; k < kQuantiles; ++k) {
      const double p = (k + 0.5) / kQuantiles;
      double lo = -10, hi = 10;  // bisection on Φ(x) = ½ erfc(−x / √2)
      for (int it = 0; it < 64; ++it) {
        const double mid = (lo + hi) / 2;
        (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p ? lo : hi) = mid;
      }
      (*t)[k] = static_cast<float>((lo + hi) / 2);
      sum_sq += (lo + hi) / 2 * (lo + hi) / 2;
    }
    const auto scale = static_cast<float>(1 / std::sqrt(sum_sq / kQuantiles));
    for (float& v : *t) v *= scale;
    return t;
  }();
  return *table;
}

class GaussianStream {
 public:
  explicit GaussianStream(uint64_t state) : state_(state), quantiles_(NormalQuantiles()) {}
  float Next() {
    if (left_ == 0) {
      state_ += kWeylStep;
      bits_ = random::SplitMix64(state_);
      left_ = kSamplesPerDraw;
    }
    const float g = quantiles_[bits_ & (kQuantiles - 1)];
    bits_ >>= kQuantileBits;
    --left_;
    return g;
  }

 private:
  uint64_t state_;
  const std::array<float, kQuantiles>& quantiles_;
  uint64_t bits_ = 0;
  int left_ = 0;
};

// A Gaussian vector of `dim` components with E|v|² = norm², from `seed`.
Eigen::VectorXf GaussianVector(int dim, uint64_t seed, double norm) {
  GaussianStream g(seed);
  Eigen::VectorXf v(dim);
  const auto sigma = static_cast<float>(norm / std::sqrt(static_cast<double>(dim)));
  for (int k = 0; k < dim; ++k) v(k) = sigma * g.Next();
  return v;
}

Eigen::VectorXf Normalized(const Eigen::VectorXf& v) {
  const float n = v.norm();
  return n > 0 ? Eigen::VectorXf(v / n) : v;
}

// Lower-case, whitespace-collapsed form for "is this the same kind" comparisons.
std::string Canonical(const std::string& s) {
  std::string out;
  bool space = false;
  for (const char c : s) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (std::isspace(u)) {
      space = !out.empty();
      continue;
    }
    if (space) out.push_back(' ');
    space = false;
    out.push_back(static_cast<char>(std::tolower(u)));
  }
  return out;
}

absl::Status CheckRange(const char* name, double v, double lo, double hi) {
  if (!std::isfinite(v) || v < lo || v > hi) {
    return absl::InvalidArgumentError(absl::StrCat("sim feature ", name, " must be in [", lo, ", ", hi, "], got ", v));
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status ValidateSimFeatureOptions(const SimFeatureOptions& o) {
  if (o.patch_px < 1 || o.patch_px > 256) return absl::InvalidArgumentError("sim feature patch_px must be in [1, 256]");
  if (o.noise_correlation_px < 1 || o.noise_correlation_px > 4096) {
    return absl::InvalidArgumentError("sim feature noise_correlation_px must be in [1, 4096]");
  }
  const std::pair<const char*, double> weights[] = {
      {"oracle_noise", o.oracle_noise},       {"own_weight", o.own_weight},
      {"related_weight", o.related_weight},   {"generic_weight", o.generic_weight},
      {"self_weight", o.self_weight},         {"surface_weight", o.surface_weight},
      {"surface_generic_weight", o.surface_generic_weight}, {"temporal_noise", o.temporal_noise}};
  for (const auto& [name, v] : weights) {
    if (auto s = CheckRange(name, v, 0, 100); !s.ok()) return s;
  }
  if (o.own_weight + o.related_weight + o.generic_weight + o.self_weight <= 0) {
    return absl::InvalidArgumentError("sim feature appearance weights must not all be 0");
  }
  if (auto s = CheckRange("appearance_jitter", o.appearance_jitter, 0, 1); !s.ok()) return s;
  if (auto s = CheckRange("angle_weight", o.angle_weight, 0, 1); !s.ok()) return s;
  if (auto s = CheckRange("related_temperature", o.related_temperature, 1e-3, 100); !s.ok()) return s;
  if (auto s = CheckRange("fade_distance_m", o.fade_distance_m, 1e-3, 1e6); !s.ok()) return s;
  if (o.fallback_related_tags.empty()) {
    return absl::InvalidArgumentError("sim feature fallback_related_tags must not be empty");
  }
  for (const std::string& tag : o.fallback_related_tags) {
    if (Canonical(tag).empty()) return absl::InvalidArgumentError("sim feature fallback_related_tags has a blank tag");
  }
  return absl::OkStatus();
}

std::string SurfaceText(SurfaceClass c) {
  switch (c) {
    case SurfaceClass::kNone: return "sky";
    case SurfaceClass::kRoad: return "road";
    case SurfaceClass::kSidewalk: return "sidewalk";
    case SurfaceClass::kCurb: return "curb";
    case SurfaceClass::kBuilding: return "building";
    case SurfaceClass::kGround: return "grass";
    case SurfaceClass::kLandmark: return "object";  // a landmark pixel without an instance
  }
  return "";
}

QuantizedFeatureImage Quantize(const FeatureImage& image) {
  QuantizedFeatureImage q;
  q.grid_width = image.grid_width;
  q.grid_height = image.grid_height;
  q.patch_px = image.patch_px;
  q.dimension = image.dimension;
  q.image_width = image.image_width;
  q.image_height = image.image_height;
  // Eigen's reduction vectorizes the first pass over the frame's values (~300k).
  const Eigen::Map<const Eigen::ArrayXf> values(image.values.data(), static_cast<Eigen::Index>(image.values.size()));
  const float max_abs = values.size() > 0 ? values.abs().maxCoeff() : 0.0f;
  q.scale = max_abs > 0 ? max_abs / 127.0f : 1.0f;
  q.values.resize(image.values.size());
  // Rounded half away from zero (std::lround's rule) without its libm call: |v| / scale <= 127,
  // and v ± 0.5 is exact in double, so the truncation rounds as lround does.
  for (size_t i = 0; i < image.values.size(); ++i) {
    const double v = std::clamp(image.values[i] / q.scale, -127.0f, 127.0f);
    q.values[i] = static_cast<int8_t>(static_cast<int>(v + std::copysign(0.5, v)));  // no branch to mispredict
  }
  return q;
}

void SampleFeature(const QuantizedFeatureImage& image, int u, int v, Eigen::Ref<Eigen::VectorXf> out) {
  out.setZero();
  if (image.grid_width < 1 || image.grid_height < 1 || image.patch_px < 1) return;
  const double x = std::clamp((u + 0.5) / image.patch_px - 0.5, 0.0, image.grid_width - 1.0);
  const double y = std::clamp((v + 0.5) / image.patch_px - 0.5, 0.0, image.grid_height - 1.0);
  const int i0 = static_cast<int>(x), j0 = static_cast<int>(y);
  const int i1 = std::min(i0 + 1, image.grid_width - 1), j1 = std::min(j0 + 1, image.grid_height - 1);
  const auto fx = static_cast<float>(x - i0), fy = static_cast<float>(y - j0);
  const int d = image.dimension;
  const auto add = [&](int i, int j, float w) {
    if (w == 0) return;
    const int8_t* p = image.values.data() + (static_cast<size_t>(j) * image.grid_width + i) * d;
    for (int k = 0; k < d; ++k) out(k) += w * p[k];
  };
  add(i0, j0, (1 - fx) * (1 - fy));
  add(i1, j0, fx * (1 - fy));
  add(i0, j1, (1 - fx) * fy);
  add(i1, j1, fx * fy);
  const float n = out.norm();
  if (n > 0) out /= n;
}

absl::StatusOr<std::unique_ptr<SimFeatureEncoder>> SimFeatureEncoder::Create(
    std::shared_ptr<const text::TextEncoder> encoder, const std::vector<LandmarkObject>& objects, uint64_t world_seed,
    SimFeatureOptions options) {
  if (encoder == nullptr) return absl::InvalidArgumentError("sim feature encoder: null text encoder");
  if (auto s = ValidateSimFeatureOptions(options); !s.ok()) return s;
  std::unique_ptr<SimFeatureEncoder> e(new SimFeatureEncoder());
  e->options_ = std::move(options);
  const SimFeatureOptions& o = e->options_;
  const int dim = e->dimension_ = encoder->dimension();

  // The vocabulary: distinct tags in object order.
  std::vector<std::string> canonical;
  std::vector<Eigen::VectorXf> features;
  for (const LandmarkObject& object : objects) {
    const std::string c = Canonical(object.tag);
    auto it = std::find(canonical.begin(), canonical.end(), c);
    if (it == canonical.end()) {
      absl::StatusOr<text::Feature> f = encoder->Encode(object.tag);
      if (!f.ok()) return f.status();
      canonical.push_back(c);
      e->vocabulary_.push_back(object.tag);
      features.push_back(Normalized(*f));
      it = canonical.end() - 1;
      e->landmark_kind_.push_back(false);
    }
    e->object_kind_.push_back(static_cast<int>(it - canonical.begin()));
    if (!object.distractor) e->landmark_kind_[static_cast<size_t>(it - canonical.begin())] = true;
  }
  const int kinds = static_cast<int>(features.size());
  e->vocabulary_features_.resize(dim, kinds);
  Eigen::VectorXf generic = Eigen::VectorXf::Zero(dim);
  for (int k = 0; k < kinds; ++k) {
    e->vocabulary_features_.col(k) = features[k];
    generic += features[k];
  }
  generic = Normalized(generic);
  std::vector<Eigen::VectorXf> fallback;
  if (kinds < 2) {
    for (const std::string& tag : o.fallback_related_tags) {
      absl::StatusOr<text::Feature> f = encoder->Encode(tag);
      if (!f.ok()) return f.status();
      fallback.push_back(Normalized(*f));
    }
  }

  // Object appearances (see SimFeatureOptions).
  e->appearances_.resize(dim, static_cast<Eigen::Index>(objects.size()));
  for (size_t i = 0; i < objects.size(); ++i) {
    const int kind = e->object_kind_[i];
    const Eigen::VectorXf own = e->vocabulary_features_.col(kind);
    if (o.oracle) {
      e->related_kind_.push_back(kind);
      e->appearances_.col(static_cast<Eigen::Index>(i)) = own;
      continue;
    }
    Eigen::VectorXf related;
    const double u = random::Uniform01(Hash(world_seed, kRelatedSalt, i));
    if (kinds >= 2) {
      std::vector<double> w(kinds, 0.0);
      double total = 0;
      for (int k = 0; k < kinds; ++k) {
        if (k == kind) continue;
        w[k] = std::exp((own.dot(e->vocabulary_features_.col(k)) - 1.0) / o.related_temperature);
        total += w[k];
      }
      int pick = kind == 0 ? 1 : 0;
      double acc = 0;
      for (int k = 0; k < kinds; ++k) {
        if (w[k] <= 0) continue;
        acc += w[k] / total;
        pick = k;
        if (u < acc) break;
      }
      e->related_kind_.push_back(pick);
      related = e->vocabulary_features_.col(pick);
    } else {
      const size_t pick = std::min(static_cast<size_t>(u * fallback.size()), fallback.size() - 1);
      e->related_kind_.push_back(-1);
      related = fallback[pick];
    }
    const double s = 1 + o.appearance_jitter * (2 * random::Uniform01(Hash(world_seed, kJitterSalt, i)) - 1);
    const Eigen::VectorXf self = Normalized(GaussianVector(dim, Hash(world_seed, kSelfSalt, i), 1.0));
    e->appearances_.col(static_cast<Eigen::Index>(i)) =
        Normalized(static_cast<float>(o.own_weight * s) * own + static_cast<float>(o.related_weight) * related +
                   static_cast<float>(o.generic_weight) * generic + static_cast<float>(o.self_weight) * self);
  }

  // Surface appearances and the scene's mean background.
  e->surfaces_.resize(dim, kSurfaceCount);
  e->mean_background_ = Eigen::VectorXf::Zero(dim);
  for (int c = 0; c < kSurfaceCount; ++c) {
    absl::StatusOr<text::Feature> t = encoder->Encode(SurfaceText(static_cast<SurfaceClass>(c)));
    if (!t.ok()) return t.status();
    Eigen::VectorXf b = Normalized(*t);
    if (!o.oracle) {
      b = Normalized(static_cast<float>(o.surface_weight) * b + static_cast<float>(o.surface_generic_weight) * generic +
                     Normalized(GaussianVector(dim, Hash(world_seed, kSurfaceSalt, c), 1.0)));
    }
    e->surfaces_.col(c) = b;
    const auto sc = static_cast<SurfaceClass>(c);
    if (sc != SurfaceClass::kNone && sc != SurfaceClass::kLandmark) e->mean_background_ += b;
  }
  e->mean_background_ = Normalized(e->mean_background_);
  return e;
}

absl::StatusOr<FeatureImage> SimFeatureEncoder::Encode(const LabelImage& image, uint64_t frame_seed) const {
  const int w = image.width, h = image.height;
  const size_t n = static_cast<size_t>(std::max(w, 0)) * static_cast<size_t>(std::max(h, 0));
  if (w < 1 || h < 1 || image.labels.size() != n || image.depth.size() != n ||
      (!image.incidence.empty() && image.incidence.size() != n)) {
    return absl::InvalidArgumentError(absl::StrCat("sim feature encoder: malformed ", w, " x ", h, " label image"));
  }
  const SimFeatureOptions& o = options_;
  const int p = o.patch_px, dim = dimension_;
  FeatureImage out;
  out.patch_px = p;
  out.dimension = dim;
  out.image_width = w;
  out.image_height = h;
  out.grid_width = (w + p - 1) / p;
  out.grid_height = (h + p - 1) / p;
  const int gw = out.grid_width, gh = out.grid_height;

  // What covers each patch: source = object index, or −1 − surface class; weight = pixel count,
  // contrast = sum of the object pixels' contrasts.
  struct Source {
    int id;
    float weight, contrast;
  };
  std::vector<std::vector<Source>> cover(static_cast<size_t>(gw) * gh);
  const auto objects = static_cast<size_t>(appearances_.cols());
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const size_t i = static_cast<size_t>(v) * w + u;
      const Label label = image.labels[i];
      int id;
      float contrast = 1;
      if (IsLandmarkLabel(label)) {
        const size_t object = label - kFirstLandmarkLabel;
        if (object >= objects) {
          return absl::InvalidArgumentError(
              absl::StrCat("pixel label ", label, " is landmark object ", object, " of ", objects));
        }
        id = static_cast<int>(object);
        if (!o.oracle) {
          const double d = image.depth[i] / o.fade_distance_m;
          const double incidence = image.incidence.empty() ? 1.0 : std::abs(image.incidence[i]);
          contrast = static_cast<float>(1 / (1 + d * d) * (1 - o.angle_weight * (1 - incidence)));
        }
      } else {
        if (label >= kSurfaceCount) return absl::InvalidArgumentError(absl::StrCat("pixel label ", label, " is no class"));
        id = -1 - static_cast<int>(label);
      }
      auto& list = cover[static_cast<size_t>(v / p) * gw + u / p];
      auto it = std::find_if(list.begin(), list.end(), [id](const Source& s) { return s.id == id; });
      if (it == list.end()) {
        list.push_back({id, 1.0f, contrast});
      } else {
        it->weight += 1;
        it->contrast += contrast;
      }
    }
  }

  // The noise nodes (every noise_correlation_px pixels; oracle: one node per patch, iid).
  const int step = o.oracle ? p : o.noise_correlation_px;
  const double noise_norm = o.oracle ? o.oracle_noise : o.temporal_noise;
  const int nx = (w + step - 1) / step + 1, ny = (h + step - 1) / step + 1;
  const uint64_t noise_seed = random::SplitMix64(frame_seed ^ kNoiseSalt);
  std::vector<Eigen::VectorXf> nodes;
  if (noise_norm > 0) {
    nodes.reserve(static_cast<size_t>(nx) * ny);
    for (int k = 0; k < nx * ny; ++k) nodes.push_back(GaussianVector(dim, Hash(noise_seed, 0, k), noise_norm));
  }

  out.values.assign(static_cast<size_t>(gw) * gh * dim, 0.0f);
  Eigen::VectorXf f(dim);
  for (int j = 0; j < gh; ++j) {
    for (int i = 0; i < gw; ++i) {
      f.setZero();
      const auto& list = cover[static_cast<size_t>(j) * gw + i];
      float total = 0;
      for (const Source& s : list) total += s.weight;
      for (const Source& s : list) {
        const float share = s.weight / total;
        if (s.id >= 0) {
          const float c = s.contrast / s.weight;
          f += share * c * appearances_.col(s.id);
          if (c < 1) f += share * (1 - c) * mean_background_;
        } else {
          f += share * surfaces_.col(-1 - s.id);
        }
      }
      if (!nodes.empty()) {
        if (o.oracle) {
          f += nodes[static_cast<size_t>(j) * nx + i];
        } else {
          const double x = ((i + 0.5) * p) / step, y = ((j + 0.5) * p) / step;
          const int x0 = std::min(static_cast<int>(x), nx - 2), y0 = std::min(static_cast<int>(y), ny - 2);
          const auto ax = static_cast<float>(x - x0), ay = static_cast<float>(y - y0);
          const auto node = [&](int a, int b) -> const Eigen::VectorXf& { return nodes[static_cast<size_t>(b) * nx + a]; };
          f += (1 - ax) * (1 - ay) * node(x0, y0) + ax * (1 - ay) * node(x0 + 1, y0) + (1 - ax) * ay * node(x0, y0 + 1) +
               ax * ay * node(x0 + 1, y0 + 1);
        }
      }
      const float norm = f.norm();
      if (norm > 0) f /= norm;
      std::copy(f.data(), f.data() + dim, out.values.data() + (static_cast<size_t>(j) * gw + i) * dim);
    }
  }
  return out;
}

}  // namespace altpilot::sim
