#include "services/localization/localizer.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <utility>

#include "absl/strings/str_cat.h"
#include "services/localization/internal/model_math.h"

namespace altpilot::localization {
namespace {

bool Finite(const Eigen::Vector2f& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); }

absl::Status ValidateFrame(const FrameObservation& f) {
  for (const FrameMatch& m : f.matches) {
    if (!std::isfinite(m.similarity) || m.similarity < 0 || m.similarity > 1) {
      return absl::InvalidArgumentError(
          absl::StrCat("match '", m.id, "': similarity ", m.similarity, " is not in [0, 1]"));
    }
    if (m.found && !Finite(m.position)) {
      return absl::InvalidArgumentError(absl::StrCat("match '", m.id, "': position has NaN/Inf"));
    }
  }
  if (f.esdf) {
    const perception::Grid& g = *f.esdf;
    if (!(g.resolution_m > 0) || !std::isfinite(g.x_min) || !std::isfinite(g.y_min) || g.rows < 0 || g.cols < 0 ||
        g.data.size() != static_cast<size_t>(g.rows) * static_cast<size_t>(g.cols)) {
      return absl::InvalidArgumentError(absl::StrCat("ESDF grid is inconsistent: ", g.rows, "×", g.cols, " cells, ",
                                                     g.data.size(), " values, resolution ", g.resolution_m, " m"));
    }
    for (float v : g.data) {
      if (!std::isfinite(v)) return absl::InvalidArgumentError("ESDF grid has NaN/Inf values");
    }
  }
  for (const auto* set : {&f.road_samples, &f.offroad_samples}) {
    for (const auto& p : *set) {
      if (!Finite(p)) return absl::InvalidArgumentError("a ground sample has NaN/Inf coordinates");
    }
  }
  return absl::OkStatus();
}

std::string QueryKey(const LandmarkEntry& e) { return e.feature.empty() ? "tag:" + e.tag : "id:" + e.id; }

}  // namespace

absl::Status ValidateLocalizerOptions(const LocalizerOptions& o) {
  if (auto s = ValidateFilterOptions(o.filter); !s.ok()) return s;
  if (auto s = ValidateObservationOptions(o.observation); !s.ok()) return s;
  if (auto s = ValidateAuditorOptions(o.auditor); !s.ok()) return s;
  const CameraView& c = o.camera;
  if (!c.position.allFinite() || !std::isfinite(c.yaw) || !(c.horizontal_fov_rad > 0) ||
      !(c.horizontal_fov_rad <= 2 * M_PI) || !(c.max_range_m > 0) || !(c.max_range_m <= 500)) {
    return absl::InvalidArgumentError(
        "camera view: position and yaw must be finite, horizontal_fov_rad in (0, 2π], max_range_m in (0, 500]");
  }
  if (o.max_landmark_queries < 0 || o.max_landmark_queries > 1000) {
    return absl::InvalidArgumentError(
        absl::StrCat("max_landmark_queries ", o.max_landmark_queries, " is not in [0, 1000]"));
  }
  if (o.query_particles < 1) return absl::InvalidArgumentError("query_particles must be >= 1");
  if (o.feature_dimension < 1 || o.feature_dimension > 8192) {
    return absl::InvalidArgumentError(absl::StrCat("feature_dimension ", o.feature_dimension, " is not in [1, 8192]"));
  }
  if (!(o.odometry_check_ratio >= 0 && o.odometry_check_ratio <= 1) ||
      !(o.odometry_check_min_m >= 0 && o.odometry_check_min_m <= 100)) {
    return absl::InvalidArgumentError(absl::StrCat("odometry_check_ratio ", o.odometry_check_ratio,
                                                   " must be in [0, 1], odometry_check_min_m ",
                                                   o.odometry_check_min_m, " in [0, 100] m"));
  }
  if (!(o.min_update_distance_m >= 0 && o.min_update_distance_m <= 100) ||
      !(o.min_update_rotation_rad >= 0 && o.min_update_rotation_rad <= M_PI)) {
    return absl::InvalidArgumentError("min_update_distance_m must be in [0, 100], min_update_rotation_rad in [0, π]");
  }
  if (o.ground_samples < 0 || o.ground_samples > 5000) {
    return absl::InvalidArgumentError(absl::StrCat("ground_samples ", o.ground_samples, " is not in [0, 5000]"));
  }
  return absl::OkStatus();
}

absl::StatusOr<std::unique_ptr<Localizer>> Localizer::Create(const LocalizerOptions& options,
                                                             std::shared_ptr<const map::RoadMap> map) {
  if (auto s = ValidateLocalizerOptions(options); !s.ok()) return s;
  if (map == nullptr) return absl::InvalidArgumentError("Localizer needs a map");
  const bool plain = options.method == "altpilot-plain";
  auto model = MakeObservationModel(plain ? "altpilot" : options.method, options.observation, map);
  if (!model.ok()) return model.status();
  FilterOptions filter_options = options.filter;
  if (plain) {  // the ablation of the mixture resampling and the tempering while unconfirmed
    filter_options.hypotheses = 0;
    filter_options.unconfirmed_tempering = 1.0;
  }
  auto filter = ParticleFilter::Create(filter_options, std::move(*model), map);
  if (!filter.ok()) return filter.status();
  return std::unique_ptr<Localizer>(new Localizer(options, std::move(*filter), std::move(map)));
}

absl::Status Localizer::ValidateEntry(const LandmarkEntry& e) const {
  if (e.id.empty()) return absl::InvalidArgumentError("a landmark has an empty id");
  if (!e.position.allFinite()) {
    return absl::InvalidArgumentError(absl::StrCat("landmark '", e.id, "': position has NaN/Inf"));
  }
  if (!e.feature.empty()) {
    if (static_cast<int>(e.feature.size()) != options_.feature_dimension) {
      return absl::InvalidArgumentError(absl::StrCat("landmark '", e.id, "': feature dimension ", e.feature.size(),
                                                     " does not match the text encoder's ",
                                                     options_.feature_dimension));
    }
    for (float v : e.feature) {
      if (!std::isfinite(v))
        return absl::InvalidArgumentError(absl::StrCat("landmark '", e.id, "': feature has NaN/Inf"));
    }
  }
  return absl::OkStatus();
}

absl::Status Localizer::SetLandmarks(std::vector<LandmarkEntry> landmarks) {
  for (const auto& e : landmarks) {
    if (auto s = ValidateEntry(e); !s.ok()) return s;
  }
  landmarks_.clear();
  for (auto& e : landmarks) {
    std::string id = e.id;
    landmarks_[id] = std::move(e);
  }
  RebuildGroups();
  return absl::OkStatus();
}

void Localizer::RebuildGroups() {
  groups_.clear();
  for (const auto& [id, e] : landmarks_) groups_[QueryKey(e)].push_back(&e);
}

absl::Status Localizer::UpsertLandmark(LandmarkEntry landmark) {
  if (auto s = ValidateEntry(landmark); !s.ok()) return s;
  std::string id = landmark.id;
  landmarks_[id] = std::move(landmark);
  RebuildGroups();
  return absl::OkStatus();
}

void Localizer::RemoveLandmark(const std::string& id) {
  if (landmarks_.erase(id) > 0) RebuildGroups();
}

absl::Status Localizer::InitializeGlobal() {
  unknown_matches_ = 0;
  pending_odometry_ = geo::Pose2();
  standing_ = false;
  return filter_->InitializeGlobal();
}

absl::Status Localizer::InitializeAround(const geo::Pose2& pose, const Eigen::Matrix3d& covariance) {
  unknown_matches_ = 0;
  pending_odometry_ = geo::Pose2();
  standing_ = false;
  return filter_->InitializeAround(pose, covariance);
}

absl::Status Localizer::Update(const geo::Pose2& reported_delta, const FrameObservation* frame,
                               std::optional<double> wheel_distance_m) {
  if (!filter_->initialized()) {
    return absl::FailedPreconditionError("the session is not initialized: call Initialize first");
  }
  if (frame != nullptr) {
    if (auto s = ValidateFrame(*frame); !s.ok()) return s;
  }
  if (!reported_delta.IsFinite()) return absl::InvalidArgumentError("odometry delta has NaN/Inf");
  if (wheel_distance_m.has_value() && !(std::isfinite(*wheel_distance_m) && *wheel_distance_m >= 0)) {
    return absl::InvalidArgumentError("wheel distance must be finite and >= 0");
  }
  geo::Pose2 odometry_delta = reported_delta;
  const double reported = reported_delta.translation().norm();
  const bool replace = wheel_distance_m.has_value() && options_.odometry_check_ratio > 0 &&
      *wheel_distance_m >= options_.odometry_check_min_m && reported < options_.odometry_check_ratio * *wheel_distance_m;
  if (replace) {
    const Eigen::Vector2d direction = reported > 1e-6 ? Eigen::Vector2d(reported_delta.translation() / reported)
                                                      : Eigen::Vector2d(std::cos(0.5 * reported_delta.theta()),
                                                                        std::sin(0.5 * reported_delta.theta()));
    const Eigen::Vector2d t = direction * *wheel_distance_m;
    odometry_delta = geo::Pose2(t.x(), t.y(), reported_delta.theta());
  }
  const geo::Pose2 moved = pending_odometry_ * odometry_delta;
  if (moved.translation().norm() < options_.min_update_distance_m &&
      std::abs(moved.theta()) < options_.min_update_rotation_rad && filter_->estimate().updates > 0) {
    pending_odometry_ = moved;
    standing_ = true;
    odometry_replacements_ += replace ? 1 : 0;
    return absl::OkStatus();
  }
  Observation obs;
  int unknown = 0;
  if (frame != nullptr) {
    obs.camera = options_.camera;
    obs.landmarks.reserve(frame->matches.size());
    for (const FrameMatch& m : frame->matches) {
      auto it = groups_.find(m.id);
      if (it == groups_.end()) {
        unknown += m.id.rfind(kAuditQueryPrefix, 0) != 0;  // the audit's own queries are not the filter's
        continue;
      }
      const int detection = static_cast<int>(obs.detections.size());
      obs.detections.push_back({m.similarity, m.position, m.found});
      for (const LandmarkEntry* e : it->second) {
        LandmarkObservation lo;
        lo.detection = detection;
        lo.map_position = e->position;
        lo.similarity = m.similarity;
        lo.matched_point = m.position;
        lo.matched = m.found;
        obs.landmarks.push_back(lo);
      }
    }
    if (frame->esdf) obs.esdf = &*frame->esdf;
    obs.road_points = frame->road_samples;
    obs.offroad_points = frame->offroad_samples;
    obs.displacement_m = filter_->estimate().updates > 0 ? moved.translation().norm() : std::nan("");
  }
  if (auto s = filter_->Predict(moved); !s.ok()) return s;
  if (auto s = filter_->Update(frame != nullptr ? &obs : nullptr); !s.ok()) return s;
  if (auditor_ && frame != nullptr) Audit(*frame);
  pending_odometry_ = geo::Pose2();
  standing_ = false;
  unknown_matches_ = unknown;
  odometry_replacements_ += replace ? 1 : 0;
  return absl::OkStatus();
}

Localizer::Localizer(LocalizerOptions options, std::unique_ptr<ParticleFilter> filter,
                     std::shared_ptr<const map::RoadMap> map)
    : options_(std::move(options)), filter_(std::move(filter)), map_(std::move(map)) {
  if (options_.audit) {
    auditor_ = std::make_unique<LandmarkAuditor>(options_.auditor, options_.camera, map_->projection());
  }
}

void Localizer::Audit(const FrameObservation& frame) {
  const Estimate e = filter_->estimate();
  const bool consistent = e.health == Health::kLocalized && !e.recovering &&
                          e.position_variance_m2 <= options_.auditor.max_position_variance_m2;
  std::vector<const LandmarkEntry*> all;
  std::vector<AuditMatch> matches;
  if (consistent) {
    all.reserve(landmarks_.size());
    for (const auto& [id, entry] : landmarks_) all.push_back(&entry);
    for (const FrameMatch& m : frame.matches) {
      if (m.id.rfind(kAuditQueryPrefix, 0) == 0) {
        matches.push_back({m.id.substr(std::string_view(kAuditQueryPrefix).size()), {}, m.similarity, m.position,
                           m.found});
        continue;
      }
      auto it = groups_.find(m.id);
      if (it == groups_.end() || it->second.empty()) continue;
      matches.push_back({it->second.front()->tag, it->second, m.similarity, m.position, m.found});
    }
  }
  auditor_->Add(e.mean, e.odometry_scale, consistent, all, matches);
}

map::EvidenceBatch Localizer::TakeAuditEvidence(bool flush) {
  if (!auditor_) return {};
  return auditor_->Take(flush);
}

void Localizer::SetProbe(const std::optional<geo::Pose2>& pose) {
  if (!pose.has_value()) return filter_->SetProbe(std::nullopt);
  filter_->SetProbe(Particle{pose->x(), pose->y(), pose->theta(), 1.0, filter_->estimate().odometry_scale});
}

int Localizer::wanted_ground_samples() const {
  // ALT-Pilot's two-sided road term reads the same samples (not ALT-Pilot(L): landmarks only).
  const bool edges = options_.observation.road_edge_weight > 0 && MethodUsesLandmarks(options_.method) &&
                     options_.method != "altpilot-l";
  return options_.method == "maplite" || edges ? options_.ground_samples : 0;
}

std::vector<LandmarkQueryItem> Localizer::LandmarkQueries() const {
  std::vector<LandmarkQueryItem> out;
  const std::string& m = options_.method;
  if (!MethodUsesLandmarks(m) || options_.max_landmark_queries == 0 || landmarks_.empty() ||
      !filter_->initialized()) {
    return out;
  }
  // Landmarks bucketed on a grid whose cell covers the camera's reach, so a particle reads 3×3
  // cells; the weight of every examined particle that sees a landmark is added to its score.
  const double reach = options_.camera.max_range_m + options_.camera.position.norm();
  const auto CellKey = [reach](double x, double y) {
    return (static_cast<int64_t>(std::floor(x / reach)) << 32) ^
           static_cast<int64_t>(static_cast<uint32_t>(static_cast<int32_t>(std::floor(y / reach))));
  };
  std::vector<const LandmarkEntry*> entries;
  std::vector<int> group_of;  // entry → index into `keys`
  std::vector<const std::string*> keys;
  std::unordered_map<int64_t, std::vector<int>> cells;
  for (const auto& [key, members] : groups_) {
    for (const LandmarkEntry* e : members) {
      cells[CellKey(e->position.x(), e->position.y())].push_back(static_cast<int>(entries.size()));
      entries.push_back(e);
      group_of.push_back(static_cast<int>(keys.size()));
    }
    keys.push_back(&key);
  }
  std::vector<double> score(keys.size(), 0.0);
  const internal::CameraFrame cam(options_.camera);
  const auto& particles = filter_->particles();
  const size_t stride = std::max<size_t>(1, particles.size() / static_cast<size_t>(options_.query_particles));
  for (size_t i = 0; i < particles.size(); i += stride) {
    const Particle& p = particles[i];
    const internal::ParticleFrame pf(p, /*scaled=*/true);
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        auto it = cells.find(CellKey(p.x + dx * reach, p.y + dy * reach));
        if (it == cells.end()) continue;
        for (int j : it->second) {
          if (cam.Sees(pf.ToVehicle(entries[j]->position.x(), entries[j]->position.y()))) {
            score[group_of[j]] += p.weight > 0 ? p.weight : 1e-300;
          }
        }
      }
    }
  }
  // Every query, the visible ones first (highest score first; ties by key, deterministic). The
  // others are asked too while there is room: their detections are what reveals a wrong pose
  // where the map expects nothing in view (AltPilotModel::Agreement), and with one query per
  // distinct tag a map rarely has more than max_landmark_queries of them.
  std::vector<int> order;
  for (size_t g = 0; g < keys.size(); ++g) order.push_back(static_cast<int>(g));
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return score[a] > score[b]; });
  if (order.size() > static_cast<size_t>(options_.max_landmark_queries)) order.resize(options_.max_landmark_queries);
  out.reserve(order.size());
  for (int g : order) {
    const LandmarkEntry* first = groups_.at(*keys[g]).front();
    out.push_back({*keys[g], first->tag, first->feature});
  }
  if (auditor_) {
    // The audit's vocabulary, where the map has no landmark of the tag, while there is room.
    for (const std::string& tag : options_.auditor.vocabulary) {
      if (out.size() >= static_cast<size_t>(options_.max_landmark_queries)) break;
      if (groups_.count("tag:" + tag)) continue;
      out.push_back({kAuditQueryPrefix + tag, tag, {}});
    }
  }
  return out;
}

}  // namespace altpilot::localization
