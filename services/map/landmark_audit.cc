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
  if (id.empty() || id.size() > 64) {
    return absl::InvalidArgumentError(absl::StrCat(std::string(what), " must be 1-64 characters"));
  }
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
      "finding kind '", std::string(name),
      "' is not one of likely_missing, likely_misplaced, likely_mislabeled, candidate_new"));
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
      !in(o.move_radius_m, 0, 500) || !(o.candidate_ratio > 0)) {
    return absl::InvalidArgumentError(
        "audit: radii must be in [0, 100] m (cluster ≥ 0.5 m, move ≤ 500 m), candidate_ratio > 0");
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

std::vector<const LandmarkPass*> LandmarkAudit::Counted(const Landmark& lm, std::set<std::string>* drives) const {
  std::vector<const LandmarkPass*> out;
  const auto it = passes_.find(lm.id);
  if (it == passes_.end()) return out;
  for (const PassRecord& r : it->second) {
    // Evidence about the landmark before its last change was about another position or tag.
    if (r.revision < lm.revision || r.pass.detection_probability < options_.min_pass_detection) continue;
    out.push_back(&r.pass);
    if (drives != nullptr) drives->insert(r.drive);
  }
  return out;
}

double LandmarkAudit::LogRatio(const std::vector<const LandmarkPass*>& passes, const Calibration& c) {
  double lr = 0;
  for (const LandmarkPass* p : passes) {
    const double there = std::clamp(c.efficiency * p->detection_probability, 0.02, 0.98);
    const double clutter = std::clamp(c.clutter * p->detection_probability, 0.005, there - 0.01);
    lr += p->matched_frames > 0 ? std::log(clutter / there) : std::log((1 - clutter) / (1 - there));
  }
  return lr;
}

LandmarkAudit::Calibration LandmarkAudit::Calibrate(const std::vector<Landmark>& landmarks) const {
  Calibration c;
  c.clutter = options_.false_match_rate;
  c.prior_wrong = options_.prior_wrong;
  struct Evidence {
    std::vector<const LandmarkPass*> passes;
    double seen = 0, expected = 0;  // matched passes, Σ p_pass
  };
  std::vector<Evidence> data;
  for (const Landmark& lm : landmarks) {
    Evidence e{Counted(lm)};
    if (e.passes.empty()) continue;
    for (const LandmarkPass* p : e.passes) e.seen += p->matched_frames > 0, e.expected += p->detection_probability;
    data.push_back(std::move(e));
  }
  c.landmarks = static_cast<int>(data.size());
  if (data.size() < 10) return c;
  // EM: responsibilities of "wrong", then the rates as matched passes over Σ p_pass in each part
  // (the proportional model's estimate), the wrong part's rate kept below the right one's.
  for (int iteration = 0; iteration < 50; ++iteration) {
    double wrong = 0, s_there = 0, e_there = 0, s_wrong = 0, e_wrong = 0;
    for (const Evidence& e : data) {
      const double r = Sigmoid(Logit(c.prior_wrong) + LogRatio(e.passes, c));
      wrong += r;
      s_wrong += r * e.seen, e_wrong += r * e.expected;
      s_there += (1 - r) * e.seen, e_there += (1 - r) * e.expected;
    }
    c.prior_wrong = std::clamp(wrong / data.size(), 0.02, 0.8);
    c.efficiency = std::clamp(e_there > 0 ? s_there / e_there : 1.0, 0.05, 2.0);
    c.clutter = std::clamp(e_wrong > 0 ? s_wrong / e_wrong : options_.false_match_rate, 0.005, 0.5 * c.efficiency);
  }
  return c;
}

std::vector<Finding> LandmarkAudit::Findings(const std::vector<Landmark>& landmarks,
                                             const std::map<std::string, FindingDecision>& decisions) const {
  const AuditOptions& o = options_;
  const Calibration calibration = Calibrate(landmarks);

  // Per landmark: its counted passes, how many saw it, and the posterior that it is not there.
  struct State {
    const Landmark* landmark = nullptr;
    int counted = 0, seen = 0;
    std::set<std::string> drives;
    std::vector<Eigen::Vector2d> offsets;
    double p_wrong = 0;
    bool assigned = false;  // a finding is about it already
    Eigen::Vector2d local = Eigen::Vector2d::Zero();  // in the clusters' frame (when there are clusters)
  };
  std::vector<State> states;
  std::map<std::string, int> mapped_of_tag;
  for (const Landmark& lm : landmarks) {
    ++mapped_of_tag[lm.tag];
    State st;
    st.landmark = &lm;
    const std::vector<const LandmarkPass*> counted = Counted(lm, &st.drives);
    st.counted = static_cast<int>(counted.size());
    for (const LandmarkPass* p : counted) {
      if (p->matched_frames == 0) continue;
      ++st.seen;
      st.offsets.emplace_back(p->offset_east_m, p->offset_north_m);
    }
    st.p_wrong = Sigmoid(Logit(calibration.prior_wrong) + LogRatio(counted, calibration));
    if (frame_) st.local = Local(lm.position);
    states.push_back(std::move(st));
  }

  std::vector<Finding> out;
  const auto emit = [&](Finding f) {
    if (f.confidence < o.min_confidence) return;
    f.id = f.kind == FindingKind::kCandidateNew ? f.id : absl::StrCat(std::string(FindingKindName(f.kind)), ":",
                                                                     f.landmark_id);
    if (auto it = decisions.find(f.id); it != decisions.end()) {
      f.status = it->second.status;
      f.resolved_by = it->second.by;
      f.applied_revision = it->second.revision;
    }
    out.push_back(std::move(f));
  };
  const auto about = [](const State& st, FindingKind kind, double confidence) {
    Finding f;
    f.kind = kind;
    f.landmark_id = st.landmark->id;
    f.tag = st.landmark->tag;
    f.position = f.proposed_position = st.landmark->position;
    f.passes = st.counted;
    f.seen = st.seen;
    f.drives = static_cast<int>(st.drives.size());
    f.confidence = confidence;
    return f;
  };

  // Clusters of unexplained detections. A kind seen unexplained far more often than the map has
  // it is clutter more than missing landmarks (parked cars read as "car dealership"): its
  // detections are trusted in proportion (AuditOptions::candidate_ratio).
  std::map<std::string, int> clusters_of_tag;
  for (const Cluster& c : clusters_) ++clusters_of_tag[c.tag];
  std::vector<const Cluster*> eligible;
  for (const Cluster& c : clusters_) {
    if (c.detections >= o.candidate_min_detections && static_cast<int>(c.drives.size()) >= o.candidate_min_drives) {
      eligible.push_back(&c);
    }
  }
  std::stable_sort(eligible.begin(), eligible.end(),
                   [](const Cluster* a, const Cluster* b) { return a->drives.size() > b->drives.size(); });
  const auto cluster_sd = [](const Cluster& c) {
    const Eigen::Vector2d m = c.mean();
    const Eigen::Vector2d var = (c.sum_sq / c.weight - m.cwiseProduct(m)).cwiseMax(0.0);
    return std::sqrt(var.sum() / 2 / std::max(1, c.detections));
  };
  for (const Cluster* c : eligible) {
    const double trust = std::min(1.0, o.candidate_ratio * (mapped_of_tag[c->tag] + 1) / clusters_of_tag[c->tag]);
    const double confidence = 1 - std::pow(1 - o.detection_precision * trust, static_cast<double>(c->drives.size()));
    const Eigen::Vector2d x = c->mean();
    State* nearest = nullptr;  // the nearest landmark within relabel_radius_m
    State* same = nullptr;     // the nearest of the cluster's tag within move_radius_m
    double nearest_d = o.relabel_radius_m, same_d = o.move_radius_m;
    for (State& st : states) {
      const double d = (st.local - x).norm();
      if (d <= nearest_d) nearest_d = d, nearest = &st;
      if (st.landmark->tag == c->tag && d <= same_d) same_d = d, same = &st;
    }
    if (nearest != nullptr && nearest->landmark->tag == c->tag) continue;  // that landmark, seen from a pose off
    if (nearest != nullptr && !nearest->assigned && nearest->counted > 0 && nearest->seen == 0) {
      // Its own tag is never seen there and another is, consistently: mislabeled.
      nearest->assigned = true;
      Finding f = about(*nearest, FindingKind::kMislabeled, confidence * nearest->p_wrong);
      f.proposed_tag = c->tag;
      f.detections = c->detections;
      emit(std::move(f));
      continue;
    }
    if (same != nullptr) {
      if (!same->assigned && same->counted > 0 && same->seen == 0) {
        // Never seen where the map has it, and its tag is seen consistently nearby: moved.
        same->assigned = true;
        Finding f = about(*same, FindingKind::kMisplaced, confidence * same->p_wrong);
        f.proposed_position = Global(x);
        f.position_sd_m = cluster_sd(*c);
        f.detections = c->detections;
        emit(std::move(f));
        continue;
      }
      if (same->seen == 0) continue;  // no pass says whether it is that landmark or another
    }
    Finding f;
    f.id = absl::StrCat("new:", c->id);
    f.kind = FindingKind::kCandidateNew;
    f.tag = f.proposed_tag = c->tag;
    f.position = f.proposed_position = Global(x);
    f.position_sd_m = cluster_sd(*c);
    f.detections = c->detections;
    f.drives = static_cast<int>(c->drives.size());
    f.confidence = confidence;
    emit(std::move(f));
  }

  for (State& st : states) {
    if (st.assigned || st.counted < o.min_passes) continue;
    if (st.p_wrong >= o.min_confidence) {
      emit(about(st, FindingKind::kMissing, st.p_wrong));  // not there, and nothing like it nearby
      continue;
    }
    // Seen: is it where the map says? Hotelling's T² of the per-pass offsets against zero.
    const int k = static_cast<int>(st.offsets.size());
    if (k < o.min_seen_passes) continue;
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const auto& v : st.offsets) mean += v;
    mean /= k;
    if (mean.norm() < o.misplaced_min_m) continue;
    Eigen::Matrix2d cov = Eigen::Matrix2d::Identity();  // (1 m)² floor: the car's own error
    for (const auto& v : st.offsets) cov += (v - mean) * (v - mean).transpose() / std::max(1, k - 1);
    const double t2 = k * mean.dot(cov.ldlt().solve(mean));
    auto here = geo::MapProjection::ForCenter(st.landmark->position);  // east/north meters about it
    if (!here.ok()) continue;
    Finding f = about(st, FindingKind::kMisplaced, 1 - std::exp(-t2 / 2));  // χ²(2) CDF
    f.proposed_position = here->ToLatLon(mean);
    f.position_sd_m = std::sqrt(cov.trace() / 2 / k);
    emit(std::move(f));
  }
  std::sort(out.begin(), out.end(), [](const Finding& a, const Finding& b) { return a.id < b.id; });
  return out;
}

}  // namespace altpilot::map
