#include "services/localization/landmark_auditor.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "services/localization/internal/model_math.h"
#include "services/localization/localizer.h"

namespace altpilot::localization {

absl::Status ValidateAuditorOptions(const AuditorOptions& o) {
  const auto in = [](double v, double lo, double hi) { return v >= lo && v <= hi; };
  if (!in(o.match_min_similarity, 0, 1) || !in(o.detection_min_similarity, 0, 1) ||
      !in(o.frame_detection_probability, 0, 1)) {
    return absl::InvalidArgumentError("audit: similarities and frame_detection_probability must be in [0, 1]");
  }
  if (!in(o.gate_m, 0, 100) || !in(o.gate_per_m, 0, 1) || !in(o.expected_range_m, 1, 500) ||
      !in(o.max_position_variance_m2, 0, 10000) || !in(o.track_merge_m, 0, 100)) {
    return absl::InvalidArgumentError(
        "audit: gate_m in [0, 100], gate_per_m in [0, 1], expected_range_m in [1, 500], "
        "max_position_variance_m2 in [0, 10000], track_merge_m in [0, 100]");
  }
  for (const std::string& tag : o.vocabulary) {
    if (tag.empty() || tag.size() > 64) return absl::InvalidArgumentError("audit: vocabulary tags must be 1-64 bytes");
  }
  if (o.end_after_updates < 1 || o.min_track_frames < 1) {
    return absl::InvalidArgumentError("audit: end_after_updates and min_track_frames must be ≥ 1");
  }
  return absl::OkStatus();
}

void LandmarkAuditor::Add(const geo::Pose2& estimate, double scale, bool consistent,
                          const std::vector<const LandmarkEntry*>& landmarks, const std::vector<AuditMatch>& matches) {
  ++update_;
  if (!consistent || !(scale > 0) || !estimate.IsFinite()) {
    EndAll();
    return;
  }
  const double c = std::cos(estimate.theta()), s = std::sin(estimate.theta());
  const Eigen::Vector2d t = estimate.translation();
  const auto to_map = [&](const Eigen::Vector2d& v) {
    return Eigen::Vector2d(t.x() + scale * (c * v.x() - s * v.y()), t.y() + scale * (s * v.x() + c * v.y()));
  };
  const Eigen::Vector2d cam = camera_.position;

  // The frame's detections on the map: each explains the nearest landmark of its query within the
  // gate, or is a candidate for a track.
  std::map<std::string, std::pair<float, Eigen::Vector2d>> explained;  // landmark id → (similarity, offset)
  std::vector<Eigen::Vector2d> explained_points;
  struct Candidate {
    const AuditMatch* match;
    Eigen::Vector2d position;
  };
  std::vector<Candidate> candidates;
  for (const AuditMatch& m : matches) {
    if (!m.found || m.similarity < options_.match_min_similarity || !m.point.allFinite()) continue;
    const Eigen::Vector2d v = m.point.cast<double>();
    const Eigen::Vector2d p = to_map(v);
    const double gate = options_.gate_m + options_.gate_per_m * (v - cam).norm();
    const LandmarkEntry* nearest = nullptr;
    double nearest_d = gate;
    for (const LandmarkEntry* e : m.landmarks) {
      const double d = (e->position - p).norm();
      if (d <= nearest_d) nearest_d = d, nearest = e;
    }
    if (nearest != nullptr) {
      auto [it, inserted] = explained.try_emplace(nearest->id, m.similarity, p - nearest->position);
      if (!inserted && m.similarity > it->second.first) it->second = {m.similarity, p - nearest->position};
      explained_points.push_back(p);
    } else if (m.similarity >= options_.detection_min_similarity) {
      candidates.push_back({&m, p});
    }
  }

  // Passes: every landmark the camera has in view within the expected range.
  const internal::CameraFrame view(camera_);
  const double cos_t = c / scale, sin_t = s / scale;
  for (const LandmarkEntry* e : landmarks) {
    const Eigen::Vector2d d = e->position - t;
    const Eigen::Vector2d v(cos_t * d.x() + sin_t * d.y(), -sin_t * d.x() + cos_t * d.y());
    if (!view.Sees(v)) continue;
    const double range = (v - cam).norm();
    if (range > options_.expected_range_m) continue;
    const double p_d = options_.frame_detection_probability * (1 - range / options_.expected_range_m);
    OpenPass& open = passes_[e->id];
    if (open.pass.expected_frames == 0) {
      open.pass.landmark_id = e->id;
      open.pass.tag = e->tag;
      open.pass.closest_range_m = range;
    }
    ++open.pass.expected_frames;
    open.miss_product *= 1 - p_d;
    open.pass.closest_range_m = std::min(open.pass.closest_range_m, range);
    open.last_update = update_;
    if (auto it = explained.find(e->id); it != explained.end()) {
      ++open.pass.matched_frames;
      open.offset_sum += it->second.second;
    }
  }

  // Tracks of unexplained detections: the most similar tag at a place, away from explained points.
  std::sort(candidates.begin(), candidates.end(),
            [](const Candidate& a, const Candidate& b) { return a.match->similarity > b.match->similarity; });
  std::vector<Eigen::Vector2d> taken = explained_points;
  for (const Candidate& cand : candidates) {
    bool near_taken = false;
    for (const auto& q : taken) near_taken |= (q - cand.position).norm() < options_.track_merge_m;
    if (near_taken) continue;
    taken.push_back(cand.position);
    Track* track = nullptr;
    double best = options_.track_merge_m;
    for (Track& tr : tracks_) {
      if (tr.tag != cand.match->tag) continue;
      const double d = (tr.mean() - cand.position).norm();
      if (d <= best) best = d, track = &tr;
    }
    if (track == nullptr) {
      Track started;
      started.tag = cand.match->tag;
      tracks_.push_back(std::move(started));
      track = &tracks_.back();
    }
    track->sum += cand.position;
    track->similarity_sum += cand.match->similarity;
    ++track->frames;
    track->last_update = update_;
  }

  // End what the car has left behind.
  for (auto it = passes_.begin(); it != passes_.end();) {
    if (update_ - it->second.last_update >= options_.end_after_updates) {
      Close(it->second);
      it = passes_.erase(it);
    } else {
      ++it;
    }
  }
  std::vector<Track> kept;
  for (Track& tr : tracks_) {
    if (update_ - tr.last_update >= options_.end_after_updates) {
      Close(tr);
    } else {
      kept.push_back(std::move(tr));
    }
  }
  tracks_ = std::move(kept);
}

void LandmarkAuditor::Close(OpenPass& open) {
  map::LandmarkPass p = open.pass;
  p.detection_probability = std::clamp(1 - open.miss_product, 0.0, 1.0);
  if (p.matched_frames > 0) {
    p.offset_east_m = open.offset_sum.x() / p.matched_frames;
    p.offset_north_m = open.offset_sum.y() / p.matched_frames;
  }
  out_.passes.push_back(std::move(p));
}

void LandmarkAuditor::Close(const Track& track) {
  if (track.frames < options_.min_track_frames) return;
  map::UnexplainedDetection d;
  d.position = projection_.ToLatLon(track.mean());
  d.tag = track.tag;
  d.similarity = std::clamp(track.similarity_sum / track.frames, 0.0, 1.0);
  d.frames = track.frames;
  out_.detections.push_back(std::move(d));
}

void LandmarkAuditor::EndAll() {
  for (auto& [id, open] : passes_) Close(open);
  passes_.clear();
  for (const Track& tr : tracks_) Close(tr);
  tracks_.clear();
}

map::EvidenceBatch LandmarkAuditor::Take(bool flush) {
  if (flush) EndAll();
  map::EvidenceBatch out = std::move(out_);
  out_ = {};
  return out;
}

}  // namespace altpilot::localization
