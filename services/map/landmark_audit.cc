#include "services/map/landmark_audit.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

#include "absl/strings/str_cat.h"
#include <nlohmann/json.hpp>

namespace altpilot::map {
namespace {

bool Finite(double v) { return std::isfinite(v); }

absl::Status ValidateId(std::string_view id, std::string_view what) {
  if (id.empty() || id.size() > 64) return absl::InvalidArgumentError(absl::StrCat(std::string(what), " must be 1-64 characters"));
  for (char c : id) {
    if (c <= ' ' || c > '~' || c == '/') {
      return absl::InvalidArgumentError(
          absl::StrCat(std::string(what), " may hold printable ASCII characters other than '/' only"));
    }
  }
  return absl::OkStatus();
}

double Logit(double p) { return std::log(p / (1 - p)); }
double Sigmoid(double x) { return 1 / (1 + std::exp(-x)); }

}  // namespace

std::string EvidenceBatch::Key() const { return absl::StrCat(vehicle_id, "/", drive_id, "/", sequence); }

absl::Status ValidateEvidenceBatch(const EvidenceBatch& batch) {
  if (auto s = ValidateId(batch.vehicle_id, "vehicle_id"); !s.ok()) return s;
  if (auto s = ValidateId(batch.drive_id, "drive_id"); !s.ok()) return s;
  if (batch.passes.size() > kMaxEvidencePerBatch || batch.detections.size() > kMaxEvidencePerBatch) {
    return absl::InvalidArgumentError(
        absl::StrCat("a batch holds at most ", kMaxEvidencePerBatch, " passes and as many detections"));
  }
  for (size_t i = 0; i < batch.passes.size(); ++i) {
    const LandmarkPass& p = batch.passes[i];
    const std::string where = absl::StrCat("passes[", i, "]");
    if (auto s = ValidateId(p.landmark_id, where + ".landmark_id"); !s.ok()) return s;
    if (auto s = ValidateTag(p.tag); !s.ok()) return absl::InvalidArgumentError(absl::StrCat(where, ": ", s.message()));
    if (p.expected_frames < 1 || p.matched_frames < 0 || p.matched_frames > p.expected_frames) {
      return absl::InvalidArgumentError(
          absl::StrCat(where, ": expected_frames must be ≥ 1 and matched_frames in [0, expected_frames]"));
    }
    if (!(p.detection_probability >= 0 && p.detection_probability <= 1)) {
      return absl::InvalidArgumentError(absl::StrCat(where, ".detection_probability must be in [0, 1]"));
    }
    if (!Finite(p.offset_east_m) || !Finite(p.offset_north_m) || std::hypot(p.offset_east_m, p.offset_north_m) > 1000 ||
        !(p.closest_range_m >= 0 && p.closest_range_m <= 1000)) {
      return absl::InvalidArgumentError(
          absl::StrCat(where, ": offsets must be finite and within 1 km, closest_range_m in [0, 1000]"));
    }
  }
  for (size_t i = 0; i < batch.detections.size(); ++i) {
    const UnexplainedDetection& d = batch.detections[i];
    const std::string where = absl::StrCat("detections[", i, "]");
    if (auto s = geo::ValidateLatLon(d.position, where + ".position"); !s.ok()) return s;
    if (auto s = ValidateTag(d.tag); !s.ok()) return absl::InvalidArgumentError(absl::StrCat(where, ": ", s.message()));
    if (!(d.similarity >= 0 && d.similarity <= 1) || d.frames < 1) {
      return absl::InvalidArgumentError(absl::StrCat(where, ": similarity must be in [0, 1] and frames ≥ 1"));
    }
  }
  return absl::OkStatus();
}

std::string EvidenceToJson(const EvidenceBatch& b) {
  nlohmann::json passes = nlohmann::json::array(), detections = nlohmann::json::array();
  for (const LandmarkPass& p : b.passes) {
    passes.push_back({p.landmark_id, p.tag, p.expected_frames, p.detection_probability, p.matched_frames,
                      p.offset_east_m, p.offset_north_m, p.closest_range_m});
  }
  for (const UnexplainedDetection& d : b.detections) {
    detections.push_back({d.position.lat, d.position.lon, d.tag, d.similarity, d.frames});
  }
  return nlohmann::json{{"vehicle", b.vehicle_id}, {"drive", b.drive_id},  {"sequence", b.sequence},
                        {"time_ms", b.time_ms},    {"passes", passes},     {"detections", detections}}
      .dump();
}

absl::StatusOr<EvidenceBatch> EvidenceFromJson(std::string_view text) {
  EvidenceBatch b;
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    b.vehicle_id = j.at("vehicle").get<std::string>();
    b.drive_id = j.at("drive").get<std::string>();
    b.sequence = j.at("sequence").get<uint64_t>();
    b.time_ms = j.at("time_ms").get<int64_t>();
    for (const auto& p : j.at("passes")) {
      b.passes.push_back({p.at(0).get<std::string>(), p.at(1).get<std::string>(), p.at(2).get<int>(),
                          p.at(3).get<double>(), p.at(4).get<int>(), p.at(5).get<double>(), p.at(6).get<double>(),
                          p.at(7).get<double>()});
    }
    for (const auto& d : j.at("detections")) {
      b.detections.push_back({{d.at(0).get<double>(), d.at(1).get<double>()}, d.at(2).get<std::string>(),
                              d.at(3).get<double>(), d.at(4).get<int>()});
    }
  } catch (const std::exception& e) {
    return absl::DataLossError(absl::StrCat("stored evidence batch is unreadable: ", e.what()));
  }
  if (auto s = ValidateEvidenceBatch(b); !s.ok()) {
    return absl::DataLossError(absl::StrCat("stored evidence batch is invalid: ", s.message()));
  }
  return b;
}

std::string_view FindingKindName(FindingKind kind) {
  switch (kind) {
    case FindingKind::kMissing: return "likely_missing";
    case FindingKind::kMisplaced: return "likely_misplaced";
    case FindingKind::kMislabeled: return "likely_mislabeled";
    case FindingKind::kCandidateNew: return "candidate_new";
  }
  return "likely_missing";
}

absl::StatusOr<FindingKind> ParseFindingKind(std::string_view name) {
  for (FindingKind k : {FindingKind::kMissing, FindingKind::kMisplaced, FindingKind::kMislabeled,
                        FindingKind::kCandidateNew}) {
    if (name == FindingKindName(k)) return k;
  }
  return absl::InvalidArgumentError(absl::StrCat(
      "finding kind '", std::string(name), "' is not one of likely_missing, likely_misplaced, likely_mislabeled, candidate_new"));
}

std::string_view FindingStatusName(FindingStatus status) {
  switch (status) {
    case FindingStatus::kOpen: return "open";
    case FindingStatus::kAccepted: return "accepted";
    case FindingStatus::kRejected: return "rejected";
  }
  return "open";
}

FindingStatus ParseFindingStatus(std::string_view name) {
  if (name == "accepted") return FindingStatus::kAccepted;
  if (name == "rejected") return FindingStatus::kRejected;
  return FindingStatus::kOpen;
}

absl::Status ValidateAuditOptions(const AuditOptions& o) {
  const auto in = [](double v, double lo, double hi) { return v >= lo && v <= hi; };
  if (!(o.prior_wrong > 0 && o.prior_wrong < 1) || !(o.false_match_rate > 0 && o.false_match_rate < 0.5) ||
      !(o.min_confidence > 0 && o.min_confidence < 1) || !(o.detection_precision > 0 && o.detection_precision < 1)) {
    return absl::InvalidArgumentError(
        "audit: prior_wrong, min_confidence and detection_precision must be in (0, 1), false_match_rate in (0, 0.5)");
  }
  if (!in(o.min_pass_detection, 0, 1) || o.min_passes < 1 || o.min_seen_passes < 2 || o.candidate_min_detections < 1 ||
      o.candidate_min_drives < 1) {
    return absl::InvalidArgumentError(
        "audit: min_pass_detection in [0, 1], min_passes ≥ 1, min_seen_passes ≥ 2, candidate minimums ≥ 1");
  }
  if (!in(o.misplaced_min_m, 0, 100) || !in(o.cluster_radius_m, 0.5, 100) || !in(o.relabel_radius_m, 0, 100) ||
      !in(o.move_radius_m, 0, 500)) {
    return absl::InvalidArgumentError("audit: radii must be in [0, 100] m (cluster ≥ 0.5 m, move ≤ 500 m)");
  }
  return absl::OkStatus();
}

Eigen::Vector2d LandmarkAudit::Local(const geo::LatLon& p) const { return frame_->ToMap(p); }
geo::LatLon LandmarkAudit::Global(const Eigen::Vector2d& p) const { return frame_->ToLatLon(p); }

bool LandmarkAudit::Add(const EvidenceBatch& batch, uint64_t store_revision) {
  const std::string key = batch.Key();
  if (!batches_.insert(key).second) return false;
  const std::string drive = absl::StrCat(batch.vehicle_id, "/", batch.drive_id);
  for (const LandmarkPass& p : batch.passes) passes_[p.landmark_id].push_back({p, drive, store_revision});
  if (!frame_ && !batch.detections.empty()) {
    auto f = geo::MapProjection::ForCenter(batch.detections.front().position);
    if (f.ok()) frame_ = *f;
  }
  for (size_t i = 0; i < batch.detections.size(); ++i) {
    const UnexplainedDetection& d = batch.detections[i];
    const Eigen::Vector2d x = Local(d.position);
    // Greedy clustering in arrival order: the nearest cluster of the tag within the radius, else
    // a new one named after this detection (so a cluster's id never changes).
    Cluster* best = nullptr;
    double best_d = options_.cluster_radius_m;
    for (Cluster& c : clusters_) {
      if (c.tag != d.tag) continue;
      const double dist = (c.mean() - x).norm();
      if (dist <= best_d) best_d = dist, best = &c;
    }
    if (best == nullptr) {
      Cluster founded;
      founded.id = absl::StrCat(key, "#", i);
      founded.tag = d.tag;
      clusters_.push_back(std::move(founded));
      best = &clusters_.back();
    }
    const double w = d.frames;
    best->sum += w * x;
    best->sum_sq += w * x.cwiseProduct(x);
    best->weight += w;
    ++best->detections;
    best->drives.insert(drive);
  }
  return true;
}

double LandmarkAudit::DetectionEfficiency() const {
  double seen = 0, expected = 0;
  for (const auto& [id, records] : passes_) {
    bool any = false;
    for (const PassRecord& r : records) any |= r.pass.matched_frames > 0;
    if (!any) continue;
    for (const PassRecord& r : records) {
      if (r.pass.detection_probability < options_.min_pass_detection) continue;
      seen += r.pass.matched_frames > 0;
      expected += r.pass.detection_probability;
    }
  }
  if (expected < 10) return 1.0;  // too little evidence to recalibrate
  return std::clamp(seen / expected, 0.05, 1.0);
}

std::vector<Finding> LandmarkAudit::Findings(const std::vector<Landmark>& landmarks,
                                             const std::map<std::string, FindingDecision>& decisions) const {
  const AuditOptions& o = options_;
  const double eta = DetectionEfficiency();
  // Clusters with enough support, and their confidence of being a real object of their tag.
  std::vector<const Cluster*> eligible;
  for (const Cluster& c : clusters_) {
    if (c.detections >= o.candidate_min_detections && static_cast<int>(c.drives.size()) >= o.candidate_min_drives) {
      eligible.push_back(&c);
    }
  }
  const auto cluster_confidence = [&](const Cluster& c) {
    return 1 - std::pow(1 - o.detection_precision, static_cast<double>(c.drives.size()));
  };
  const auto cluster_sd = [](const Cluster& c) {
    const Eigen::Vector2d m = c.mean();
    const Eigen::Vector2d var = (c.sum_sq / c.weight - m.cwiseProduct(m)).cwiseMax(0.0);
    return std::sqrt(var.sum() / 2 / std::max(1, c.detections));
  };
  std::set<const Cluster*> consumed;
  std::vector<Finding> out;
  const auto decide = [&](Finding f) {
    if (auto it = decisions.find(f.id); it != decisions.end()) {
      f.status = it->second.status;
      f.resolved_by = it->second.by;
      f.applied_revision = it->second.revision;
    }
    out.push_back(std::move(f));
  };

  for (const Landmark& lm : landmarks) {
    const auto it = passes_.find(lm.id);
    if (it == passes_.end()) continue;
    int counted = 0, seen = 0;
    std::set<std::string> drives;
    double log_odds = Logit(o.prior_wrong);
    std::vector<Eigen::Vector2d> offsets;
    for (const PassRecord& r : it->second) {
      if (r.revision < lm.revision) continue;  // evidence about the landmark before its last change
      const LandmarkPass& p = r.pass;
      if (p.detection_probability < o.min_pass_detection) continue;
      ++counted;
      drives.insert(r.drive);
      const double q = std::clamp(eta * p.detection_probability, o.false_match_rate + 0.01, 0.98);
      if (p.matched_frames > 0) {
        ++seen;
        log_odds += std::log(o.false_match_rate / q);
        offsets.emplace_back(p.offset_east_m, p.offset_north_m);
      } else {
        log_odds += std::log((1 - o.false_match_rate) / (1 - q));
      }
    }
    if (counted < o.min_passes) continue;
    Finding f;
    f.landmark_id = lm.id;
    f.tag = lm.tag;
    f.position = f.proposed_position = lm.position;
    f.passes = counted;
    f.seen = seen;
    f.drives = static_cast<int>(drives.size());
    const double p_wrong = Sigmoid(log_odds);
    if (p_wrong >= o.min_confidence) {
      // Not where the map says with its tag. A cluster of another tag at its place: mislabeled;
      // one of its own tag nearby (outside the car's gate): moved; else gone.
      if (!frame_) {
        f.kind = FindingKind::kMissing;
      } else {
        const Eigen::Vector2d x = Local(lm.position);
        const Cluster* relabel = nullptr;
        const Cluster* moved = nullptr;
        for (const Cluster* c : eligible) {
          if (consumed.count(c)) continue;
          const double d = (c->mean() - x).norm();
          if (c->tag != lm.tag && d <= o.relabel_radius_m &&
              (relabel == nullptr || c->detections > relabel->detections)) {
            relabel = c;
          } else if (c->tag == lm.tag && d <= o.move_radius_m && (moved == nullptr || c->detections > moved->detections)) {
            moved = c;
          }
        }
        if (relabel != nullptr) {
          f.kind = FindingKind::kMislabeled;
          f.proposed_tag = relabel->tag;
          f.detections = relabel->detections;
          consumed.insert(relabel);
        } else if (moved != nullptr) {
          f.kind = FindingKind::kMisplaced;
          f.proposed_position = Global(moved->mean());
          f.position_sd_m = cluster_sd(*moved);
          f.detections = moved->detections;
          consumed.insert(moved);
        } else {
          f.kind = FindingKind::kMissing;
        }
      }
      f.confidence = p_wrong;
      f.id = absl::StrCat(std::string(FindingKindName(f.kind)), ":", lm.id);
      decide(std::move(f));
      continue;
    }
    // Seen: is it where the map says? Hotelling's T² of the per-pass offsets against zero.
    const int k = static_cast<int>(offsets.size());
    if (k < o.min_seen_passes) continue;
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const auto& v : offsets) mean += v;
    mean /= k;
    if (mean.norm() < o.misplaced_min_m) continue;
    Eigen::Matrix2d cov = Eigen::Matrix2d::Identity();  // (1 m)² floor: the car's own error
    for (const auto& v : offsets) cov += (v - mean) * (v - mean).transpose() / std::max(1, k - 1);
    const double t2 = k * mean.dot(cov.ldlt().solve(mean));
    const double confidence = 1 - std::exp(-t2 / 2);  // χ²(2) CDF
    if (confidence < o.min_confidence) continue;
    f.kind = FindingKind::kMisplaced;
    f.confidence = confidence;
    auto here = geo::MapProjection::ForCenter(lm.position);  // east/north meters about the landmark
    if (!here.ok()) continue;
    f.proposed_position = here->ToLatLon(mean);
    f.position_sd_m = std::sqrt(cov.trace() / 2 / k);
    f.id = absl::StrCat(std::string(FindingKindName(f.kind)), ":", lm.id);
    decide(std::move(f));
  }
  for (const Cluster* c : eligible) {
    if (consumed.count(c)) continue;
    const double confidence = cluster_confidence(*c);
    if (confidence < o.min_confidence) continue;
    Finding f;
    f.id = absl::StrCat("new:", c->id);
    f.kind = FindingKind::kCandidateNew;
    f.tag = f.proposed_tag = c->tag;
    f.position = f.proposed_position = Global(c->mean());
    f.position_sd_m = cluster_sd(*c);
    f.detections = c->detections;
    f.drives = static_cast<int>(c->drives.size());
    f.confidence = confidence;
    decide(std::move(f));
  }
  std::sort(out.begin(), out.end(), [](const Finding& a, const Finding& b) { return a.id < b.id; });
  return out;
}

}  // namespace altpilot::map
