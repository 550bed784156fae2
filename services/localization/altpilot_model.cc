#include "services/localization/altpilot_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>

#include "absl/status/status.h"
#include "services/localization/internal/model_math.h"
#include "services/localization/internal/model_checks.h"

namespace altpilot::localization {

namespace {

using internal::CameraFrame;
using internal::ParticleFrame;

// One usable landmark of the frame, flattened for the inner loop.
// c: the similarity (Algorithm 1) or π(c) (the mixture); s2: σ² at the match's range (mixture).
struct FlatLandmark {
  double kx, ky, lx, ly, c, s2;
  double w = 1.0;  // LandmarkObservation::evidence_weight
};

// What a match contributes for the model's landmark term: (c or π(c), σ²); nullopt when it cannot
// contribute (no match, beyond the camera's range, or negligible).
std::optional<std::pair<double, double>> MatchWeight(const LandmarkObservation& l, const CameraView& camera,
                                                    const ObservationOptions& o) {
  if (!l.matched || l.similarity <= 0.0f) return std::nullopt;  // c·d = 0: contributes nothing
  const Eigen::Vector2d point = l.matched_point.cast<double>();
  if (!internal::WithinCameraRange(camera, point)) return std::nullopt;
  const double c = std::clamp(static_cast<double>(l.similarity), 0.0, 1.0);
  if (!o.mixture_landmarks) return std::make_pair(c, 0.0);
  const double pi = internal::MatchProbability(c, o);
  if (pi < 1e-4) return std::nullopt;  // adds < π·A/(2πσ²) ≈ 0.002 nats anywhere
  const double range = (point - camera.position).norm();
  const double sr = o.landmark_sigma_per_m * range;
  return std::make_pair(pi, o.landmark_sigma_m * o.landmark_sigma_m + sr * sr);
}

// The particle's log weight from its landmark sum (nats for the mixture, w units for Algorithm 1),
// expected-but-missed count and ESDF sum.
// w_yaw is λ's Σ E(r) (m), or with esdf_likelihood the sum of the points' log ratios (nats).
// (The linear term's expression is kept as it was, so its weights do not move by a rounding.)
double Combine(double w_lm, double w_miss, double w_yaw, const ObservationOptions& o) {
  const double rest = o.esdf_likelihood
                          ? -o.miss_penalty * w_miss / o.temperature + o.esdf_effective_points / o.road_points_v * w_yaw
                          : (-o.miss_penalty * w_miss + o.lambda * w_yaw) / o.temperature;
  return o.mixture_landmarks ? w_lm + rest : w_lm / o.temperature + rest;
}

// The view the yaw term reads: the ESDF (clamped as the options say), or with esdf_likelihood its
// log likelihood ratios, computed into `ratios`, which must outlive the view.
internal::EsdfView MakeEsdfView(const perception::Grid& esdf, const ObservationOptions& o, std::vector<float>* ratios) {
  if (!o.esdf_likelihood) return internal::EsdfView(esdf, o.esdf_clamp_m, o.esdf_road_cap_m);
  internal::EsdfLogRatios(esdf, o.esdf_outlier, ratios);
  return internal::EsdfView(esdf, ratios->data());
}

// A/(2π) of the mixture's clutter density: A the camera's view (a sector of its FOV and range).
double ViewAreaOver2Pi(const CameraView& camera) {
  return 0.5 * std::min(camera.horizontal_fov_rad, 2 * M_PI) * camera.max_range_m * camera.max_range_m / (2 * M_PI);
}

// Landmarks bucketed on a square grid (counting sort; one allocation set per call).
class LandmarkGrid {
 public:
  LandmarkGrid(const std::vector<FlatLandmark>& lms, double cell_m) : cell_m_(cell_m) {
    if (lms.empty()) return;
    double x0 = lms[0].kx, y0 = lms[0].ky, x1 = x0, y1 = y0;
    for (const auto& l : lms) {
      x0 = std::min(x0, l.kx), y0 = std::min(y0, l.ky), x1 = std::max(x1, l.kx), y1 = std::max(y1, l.ky);
    }
    x0_ = x0, y0_ = y0;
    nx_ = static_cast<int>((x1 - x0) / cell_m) + 1;
    ny_ = static_cast<int>((y1 - y0) / cell_m) + 1;
    start_.assign(static_cast<size_t>(nx_) * ny_ + 1, 0);
    std::vector<int> cell(lms.size());
    for (size_t i = 0; i < lms.size(); ++i) {
      cell[i] = CellX(lms[i].kx) * ny_ + CellY(lms[i].ky);
      ++start_[cell[i] + 1];
    }
    for (size_t i = 1; i < start_.size(); ++i) start_[i] += start_[i - 1];
    items_.resize(lms.size());
    std::vector<int> fill(start_.begin(), start_.end() - 1);
    for (size_t i = 0; i < lms.size(); ++i) items_[fill[cell[i]]++] = lms[i];
  }

  // Σ over landmarks in the 3×3 cells around (x, y) of f(landmark).
  template <typename F>
  double SumNear(double x, double y, F&& f) const {
    if (items_.empty()) return 0.0;
    const int cx = static_cast<int>(std::floor((x - x0_) / cell_m_));
    const int cy = static_cast<int>(std::floor((y - y0_) / cell_m_));
    double sum = 0.0;
    for (int i = std::max(cx - 1, 0); i <= std::min(cx + 1, nx_ - 1); ++i) {
      for (int j = std::max(cy - 1, 0); j <= std::min(cy + 1, ny_ - 1); ++j) {
        const int c = i * ny_ + j;
        for (int k = start_[c]; k < start_[c + 1]; ++k) sum += f(items_[k]);
      }
    }
    return sum;
  }

 private:
  int CellX(double x) const { return static_cast<int>((x - x0_) / cell_m_); }
  int CellY(double y) const { return static_cast<int>((y - y0_) / cell_m_); }
  double cell_m_;
  double x0_ = 0, y0_ = 0;
  int nx_ = 0, ny_ = 0;
  std::vector<int> start_;
  std::vector<FlatLandmark> items_;
};

}  // namespace

AltPilotModel::AltPilotModel(std::string name, const ObservationOptions& options,
                             std::shared_ptr<const map::RoadMap> map)
    : name_(std::move(name)), options_(options), map_(map),
      cache_(map, options.road_points_v, options.road_cache_cell_m) {
  if (options_.road_edge_weight > 0) {
    edges_ = std::make_unique<MapLiteModel>(options_, std::move(map), options_.road_edge_tolerance_m);
  }
}

absl::Status AltPilotModel::LogWeights(const std::vector<Particle>& particles, const Observation& observation,
                                       std::vector<double>* log_weights) const {
  if (absl::Status s = internal::CheckParticles(particles); !s.ok()) return s;
  if (absl::Status s = internal::CheckCamera(observation.camera); !s.ok()) return s;
  const bool use_esdf = options_.lambda != 0.0 && observation.esdf != nullptr;
  if (use_esdf) {
    if (absl::Status s = internal::CheckGrid(*observation.esdf); !s.ok()) return s;
  }
  std::vector<FlatLandmark> lms, missed;
  lms.reserve(observation.landmarks.size());
  for (const LandmarkObservation& l : observation.landmarks) {
    if (!l.map_position.allFinite() || !l.matched_point.allFinite() || !std::isfinite(l.similarity)) {
      return absl::InvalidArgumentError("landmark observation has a non-finite position or similarity");
    }
    if (options_.negative_information && options_.miss_penalty > 0.0 &&
        !(l.matched && l.similarity >= options_.agreement_min_similarity)) {
      missed.push_back({l.map_position.x(), l.map_position.y(), 0.0, 0.0, 0.0, 0.0, 1.0});
    }
    if (!(l.evidence_weight >= 0.0 && l.evidence_weight <= 1.0)) {
      return absl::InvalidArgumentError("landmark observation's evidence weight is not in [0, 1]");
    }
    const auto weight = MatchWeight(l, observation.camera, options_);
    if (!weight.has_value()) continue;
    if (observation.weighted_by_object && l.evidence_weight == 0.0) continue;
    lms.push_back({l.map_position.x(), l.map_position.y(), l.matched_point.x(), l.matched_point.y(), weight->first,
                   weight->second, l.evidence_weight});
  }
  const double area_over_2pi = ViewAreaOver2Pi(observation.camera);
  const double kappa = internal::EvidenceFactor(observation.displacement_m, options_);
  const CameraFrame cam(observation.camera);
  // A landmark visible from p is within max_range of the camera, so within range + |offset| of p.
  const double reach = observation.camera.max_range_m + observation.camera.position.norm();
  const LandmarkGrid grid(lms, std::max(reach, 1.0));
  const LandmarkGrid miss_grid(missed, std::max(reach, 1.0));
  const double miss_range_sq = options_.miss_range_m * options_.miss_range_m;

  const perception::Grid empty;
  std::vector<float> ratios;
  const internal::EsdfView esdf_view =
      MakeEsdfView(use_esdf ? *observation.esdf : empty, options_, &ratios);  // binds a reference, no copy
  log_weights->resize(particles.size());
  RoadPointCache::Scratch scratch;
  const double shared_scale = options_.shared_sensor_scale ? internal::MeanScale(particles) : 0.0;
  for (size_t i = 0; i < particles.size(); ++i) {
    Particle placed = particles[i];
    if (options_.shared_sensor_scale) placed.scale = shared_scale;
    const ParticleFrame pf(placed, /*scaled=*/true);
    const ParticleFrame road(particles[i], /*scaled=*/false);
    const ParticleFrame& view = options_.scale_free_visibility ? road : pf;
    const auto term = [&](const FlatLandmark& l) {
      return options_.mixture_landmarks
                 ? internal::MixtureLandmarkTerm(pf, view, cam, l.kx, l.ky, l.lx, l.ly, l.c, area_over_2pi, l.s2)
                 : internal::LandmarkTerm(pf, view, cam, l.kx, l.ky, l.lx, l.ly, l.c, options_);
    };
    const double w_lm =
        observation.weighted_by_object
            ? grid.SumNear(particles[i].x, particles[i].y, [&](const FlatLandmark& l) { return l.w * term(l); })
            : grid.SumNear(particles[i].x, particles[i].y, term);
    const double w_miss = miss_grid.SumNear(particles[i].x, particles[i].y, [&](const FlatLandmark& l) {
      return internal::ExpectedInView(view, cam, l.kx, l.ky, miss_range_sq) ? 1.0 : 0.0;
    });
    double w_yaw = 0.0;
    if (use_esdf) {
      const Eigen::Vector2d p(particles[i].x, particles[i].y);
      const RoadPointCache::Split r = cache_.LookupSplit(p, &scratch);
      w_yaw = internal::YawTerm(esdf_view, road, r.sure.data, r.sure.size);
      const int need = std::min(cache_.v() - r.sure.size, r.boundary.size);
      if (need == r.boundary.size) {
        w_yaw += internal::YawTerm(esdf_view, road, r.boundary.data, r.boundary.size);
      } else if (need > 0) {
        // The `need` nearest boundary candidates (ties: lowest index, as RoadPointCache::Lookup).
        std::vector<double>& d2 = scratch.d2;
        d2.resize(r.boundary.size);
        for (int b = 0; b < r.boundary.size; ++b) d2[b] = (r.boundary.data[b] - p).squaredNorm();
        for (int k = 0; k < need; ++k) {
          int best = 0;
          for (int b = 1; b < r.boundary.size; ++b) best = d2[b] < d2[best] ? b : best;
          w_yaw += internal::EsdfAt(esdf_view, road, r.boundary.data[best]);
          d2[best] = std::numeric_limits<double>::infinity();
        }
      }
    }
    // Per object, the landmark terms carry their own weights; the frame's factor weighs the rest.
    (*log_weights)[i] = observation.weighted_by_object
                            ? Combine(w_lm, 0.0, 0.0, options_) + kappa * Combine(0.0, w_miss, w_yaw, options_)
                            : kappa * Combine(w_lm, w_miss, w_yaw, options_);
  }
  if (edges_ != nullptr && !(observation.road_points.empty() && observation.offroad_points.empty())) {
    std::vector<double> edge;
    if (absl::Status s = edges_->LogWeights(particles, observation, &edge); !s.ok()) return s;
    for (size_t i = 0; i < particles.size(); ++i) (*log_weights)[i] += kappa * options_.road_edge_weight * edge[i];
  }
  return absl::OkStatus();
}

std::optional<AgreementResult> AltPilotModel::Agreement(const Particle& state, const Observation& observation,
                                                       bool count_unmapped) const {
  const ParticleFrame pf(state, /*scaled=*/true);
  const CameraFrame cam(observation.camera);
  const double range_sq = observation.camera.max_range_m * observation.camera.max_range_m;
  int evidence = 0, explained = 0;
  AgreementResult result;
  for (size_t d = 0; d < observation.detections.size(); ++d) {
    const Detection& det = observation.detections[d];
    if (!det.found || !(det.similarity >= options_.agreement_min_similarity)) continue;
    const Eigen::Vector2d point = det.point.cast<double>();
    if ((point - observation.camera.position).squaredNorm() > range_sq) continue;
    // Explained: a landmark of the query lies at the detected point. Contradicted: the map has
    // one in view but elsewhere. Neither: an object the map does not have here (unmapped, or
    // removed from the map: the paper's false negatives), evidence only with count_unmapped.
    bool hit = false, expected = false;
    const double radius =
        options_.agreement_radius_m + options_.agreement_radius_per_m * (point - observation.camera.position).norm();
    for (const LandmarkObservation& l : observation.landmarks) {
      if (l.detection != static_cast<int>(d)) continue;
      const Eigen::Vector2d q = pf.ToVehicle(l.map_position.x(), l.map_position.y());
      if ((q - point).norm() <= radius) {
        hit = true;
        result.explained.push_back(l.map_position);
        break;
      }
      expected = expected || cam.Sees(q);
    }
    const bool against = !hit && (expected || (count_unmapped && options_.negative_information));
    if (against) {
      // The detected point in the map frame, seen from the state (its scale: vehicle meters are
      // world meters, the map's are scale times larger).
      const double c = std::cos(state.theta) * state.scale, s = std::sin(state.theta) * state.scale;
      result.contradicted.emplace_back(state.x + c * point.x() - s * point.y(), state.y + s * point.x() + c * point.y());
    }
    evidence += hit || against;
    explained += hit;
  }
  if (evidence == 0) return std::nullopt;
  result.fraction = static_cast<double>(explained) / evidence;
  return result;
}

perception::LandmarkMatch BruteForceMatch(const Eigen::MatrixXf& landmark_features, int j,
                                          const Eigen::MatrixXf& point_features,
                                          const std::vector<Eigen::Vector3f>& point_positions) {
  perception::LandmarkMatch best;
  best.landmark = j;
  const int dim = static_cast<int>(landmark_features.rows());
  float best_cos = -2.0f;
  for (int n = 0; n < static_cast<int>(point_features.cols()); ++n) {
    float dot = 0.0f, na = 0.0f, nb = 0.0f;
    for (int d = 0; d < dim; ++d) {
      const float a = landmark_features(d, j), b = point_features(d, n);
      dot += a * b, na += a * a, nb += b * b;
    }
    const float cosine = (na > 0.0f && nb > 0.0f) ? dot / std::sqrt(na * nb) : 0.0f;
    if (cosine > best_cos) best_cos = cosine, best.point = n;
  }
  if (best.point >= 0) {
    best.similarity = std::clamp(best_cos, 0.0f, 1.0f);
    best.position = point_positions[best.point];
  }
  return best;
}

absl::StatusOr<std::vector<double>> DirectAlgorithm1(const std::vector<Particle>& particles,
                                                     const Eigen::MatrixXf& landmark_features,
                                                     const Eigen::MatrixXf& point_features,
                                                     const std::vector<Eigen::Vector3f>& point_positions,
                                                     const std::vector<Eigen::Vector2d>& landmark_positions,
                                                     const CameraView& camera, const perception::Grid* esdf,
                                                     const map::RoadMap& map, const ObservationOptions& options,
                                                     const RoadPointCache* road_points) {
  if (landmark_features.cols() != static_cast<int>(landmark_positions.size()) ||
      point_features.cols() != static_cast<int>(point_positions.size()) ||
      (point_features.cols() > 0 && point_features.rows() != landmark_features.rows())) {
    return absl::InvalidArgumentError("direct Algorithm 1: feature and position counts or dimensions differ");
  }
  const CameraFrame cam(camera);
  const bool use_esdf = options.lambda != 0.0 && esdf != nullptr;
  const perception::Grid empty;
  std::vector<float> ratios;
  const internal::EsdfView esdf_view = MakeEsdfView(use_esdf ? *esdf : empty, options, &ratios);  // no copy of the grid
  std::vector<double> out(particles.size());
  RoadPointCache::Scratch scratch;
  const double shared_scale = options.shared_sensor_scale ? internal::MeanScale(particles) : 0.0;
  for (size_t i = 0; i < particles.size(); ++i) {
    Particle placed = particles[i];
    if (options.shared_sensor_scale) placed.scale = shared_scale;
    const ParticleFrame pf(placed, /*scaled=*/true);
    const ParticleFrame road(particles[i], /*scaled=*/false);
    const ParticleFrame& view = options.scale_free_visibility ? road : pf;
    double w_lm = 0.0, w_miss = 0.0;
    for (int j = 0; j < static_cast<int>(landmark_positions.size()); ++j) {
      const Eigen::Vector2d& k = landmark_positions[j];
      if (!cam.Sees(view.ToVehicle(k.x(), k.y()))) continue;  // step 1: k_j ∉ K̃
      const perception::LandmarkMatch m = BruteForceMatch(landmark_features, j, point_features, point_positions);
      if (options.negative_information && options.miss_penalty > 0.0 && !(m.point >= 0 && m.similarity >= options.agreement_min_similarity) &&
          internal::ExpectedInView(view, cam, k.x(), k.y(), options.miss_range_m * options.miss_range_m)) {
        w_miss += 1.0;
      }
      LandmarkObservation lo;
      lo.matched = m.point >= 0;
      lo.similarity = m.similarity;
      lo.matched_point = m.position.head<2>();
      const auto weight = MatchWeight(lo, camera, options);
      if (!weight.has_value()) continue;
      w_lm += options.mixture_landmarks
                  ? internal::MixtureLandmarkTerm(pf, view, cam, k.x(), k.y(), lo.matched_point.x(),
                                                  lo.matched_point.y(), weight->first, ViewAreaOver2Pi(camera),
                                                  weight->second)
                  : internal::LandmarkTerm(pf, view, cam, k.x(), k.y(), lo.matched_point.x(), lo.matched_point.y(),
                                           weight->first, options);
    }
    double w_yaw = 0.0;
    if (use_esdf) {
      if (road_points != nullptr) {
        const RoadPointCache::Span r = road_points->Lookup({particles[i].x, particles[i].y}, &scratch);
        w_yaw = internal::YawTerm(esdf_view, road, r.data, r.size);
      } else {
        scratch.points = map.index().ClosestSamples({particles[i].x, particles[i].y}, options.road_points_v);
        w_yaw = internal::YawTerm(esdf_view, road, scratch.points.data(), static_cast<int>(scratch.points.size()));
      }
    }
    out[i] = Combine(w_lm, w_miss, w_yaw, options);
  }
  return out;
}

}  // namespace altpilot::localization
