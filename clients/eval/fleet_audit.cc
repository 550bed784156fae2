#include "clients/eval/fleet_audit.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include <Eigen/Core>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "services/map/client/evidence_codec.h"
#include "services/map/road_map.h"

namespace altpilot::eval {
namespace {

// A map error counts as passed by the fleet when a drive came this close (m): the camera's
// expected range of the audit, with a margin.
constexpr double kPassedM = 20.0;
// A candidate (or the object a misplaced landmark stands for) is right when the world has an
// object of its tag this close (m); a landmark is wrong when the world has none of its tag this close.
constexpr double kCandidateM = 5.0;
constexpr double kWrongM = 8.0;
// A landmark is displaced when its map position is this far (m) from its object.
constexpr double kDisplacedM = 5.0;

Eigen::Vector2d Xy(const v1::Point2& p) { return {p.x(), p.y()}; }

int GivenIndex(const std::string& id) {
  int i = -1;
  if (id.rfind("lm-", 0) != 0 || !absl::SimpleAtoi(id.substr(3), &i)) return -1;
  return i;
}

constexpr map::FindingKind kKinds[] = {map::FindingKind::kMissing, map::FindingKind::kMisplaced,
                                       map::FindingKind::kMislabeled, map::FindingKind::kCandidateNew};

}  // namespace

FleetOutcome ScoreFindings(const v1::ResetResponse& world, const std::vector<map::Finding>& findings,
                           const std::vector<std::pair<double, double>>& driven, const geo::MapProjection& frame) {
  FleetOutcome out;
  for (map::FindingKind k : kKinds) out.scores[k] = {};
  const auto passed = [&](const Eigen::Vector2d& p) {
    for (const auto& [x, y] : driven) {
      if (std::hypot(x - p.x(), y - p.y()) <= kPassedM) return true;
    }
    return false;
  };
  const int n_given = world.given_landmarks_size(), n_world = world.world_landmarks_size();
  std::vector<char> has_entry(n_world, 0);
  for (const auto& g : world.given_landmarks()) {
    if (g.world_landmark() >= 0 && g.world_landmark() < n_world) has_entry[g.world_landmark()] = 1;
  }
  const auto world_has_tag_near = [&](const std::string& tag, const Eigen::Vector2d& p, double r, bool unmapped_only) {
    for (int k = 0; k < n_world; ++k) {
      const auto& w = world.world_landmarks(k);
      if (w.tag() == tag && (Xy(w.position()) - p).norm() <= r && (!unmapped_only || !has_entry[k])) return k;
    }
    return -1;
  };
  // What the fleet could have found.
  // The kind of error each given landmark is (0: none the fleet passed), and the world's objects
  // the map lacks that a drive passed.
  std::vector<int> relevant_given(n_given, 0);
  std::vector<char> relevant_world(n_world, 0);
  for (int i = 0; i < n_given; ++i) {
    const auto& g = world.given_landmarks(i);
    const Eigen::Vector2d p = Xy(g.position());
    if (!passed(p)) continue;
    const int w = g.world_landmark();
    if (g.relabeled()) {
      ++out.scores[map::FindingKind::kMislabeled].relevant;
      relevant_given[i] = static_cast<int>(map::FindingKind::kMislabeled);
    } else if (w >= 0 && w < n_world && (Xy(world.world_landmarks(w).position()) - p).norm() > kDisplacedM) {
      ++out.scores[map::FindingKind::kMisplaced].relevant;
      relevant_given[i] = static_cast<int>(map::FindingKind::kMisplaced);
    } else if (world_has_tag_near(g.tag(), p, kWrongM, false) < 0) {
      ++out.scores[map::FindingKind::kMissing].relevant;
      relevant_given[i] = static_cast<int>(map::FindingKind::kMissing);
    }
  }
  for (int k = 0; k < n_world; ++k) {
    if (!has_entry[k] && passed(Xy(world.world_landmarks(k).position()))) {
      relevant_world[k] = 1;
      ++out.scores[map::FindingKind::kCandidateNew].relevant;
    }
  }
  std::vector<char> found_world(n_world, 0);
  for (const map::Finding& f : findings) {
    FindingScore& s = out.scores[f.kind];
    ++s.proposed;
    const Eigen::Vector2d proposed = frame.ToMap(f.proposed_position);
    if (f.kind == map::FindingKind::kCandidateNew) {
      const int k = world_has_tag_near(f.proposed_tag, proposed, kCandidateM, true);
      if (k < 0) continue;
      ++s.correct;
      if (relevant_world[k] && !found_world[k]) found_world[k] = 1, ++s.recalled;
      continue;
    }
    const int i = GivenIndex(f.landmark_id);
    if (i < 0 || i >= n_given) continue;
    const auto& g = world.given_landmarks(i);
    const Eigen::Vector2d p = Xy(g.position());
    const int w = g.world_landmark();
    bool correct = false;
    switch (f.kind) {
      case map::FindingKind::kMissing:
        correct = world_has_tag_near(g.tag(), p, kWrongM, false) < 0;
        break;
      case map::FindingKind::kMislabeled:
        correct = g.relabeled() && w >= 0 && w < n_world && f.proposed_tag == world.world_landmarks(w).tag();
        break;
      case map::FindingKind::kMisplaced:
        if (!g.relabeled() && w >= 0 && w < n_world) {
          const Eigen::Vector2d truth = Xy(world.world_landmarks(w).position());
          correct = (proposed - truth).norm() <= 0.5 * (p - truth).norm();
        }
        break;
      case map::FindingKind::kCandidateNew: break;
    }
    if (!correct) continue;
    ++s.correct;
    if (relevant_given[i] == static_cast<int>(f.kind)) ++s.recalled;  // found as the error it is
  }
  return out;
}

absl::StatusOr<FleetOutcome> RunFleet(const RunSpec& world_spec, const std::vector<Scenario>& scenarios, int drives,
                                      RunBackend& backend, const std::string& work_dir,
                                      const OpenLoopOptions& options, const map::AuditOptions& audit_options) {
  if (scenarios.empty()) return absl::FailedPreconditionError("no scenario to drive the fleet on");
  if (auto s = map::ValidateAuditOptions(audit_options); !s.ok()) return s;
  map::LandmarkAudit audit(audit_options);
  std::vector<std::pair<double, double>> driven;
  v1::ResetResponse world;
  std::optional<geo::MapProjection> frame;
  std::vector<map::Landmark> landmarks;
  int batches = 0;
  for (int k = 0; k < drives; ++k) {
    RunSpec d = world_spec;
    d.method = "altpilot";
    d.mode = kModeOpenLoop;
    d.phase = "fleet";
    d.scenario = k % static_cast<int>(scenarios.size());
    d.drive_seed = world_spec.seed * 1000003ULL + 7919ULL * static_cast<uint64_t>(k + 1);
    std::vector<v1::EvidenceBatch> evidence;
    v1::ResetResponse reset;
    RunExtras extras;
    extras.audit = true;
    extras.evidence = &evidence;
    extras.world = &reset;
    auto record = RunOpenLoop(d, scenarios[d.scenario], backend, work_dir, options, extras);
    if (!record.ok()) return record.status();
    if (!frame) {
      auto given = map::RoadMap::Load(reset.given_osm_path());
      if (!given.ok()) return given.status();
      frame = (*given)->projection();
      world = reset;
      for (int i = 0; i < world.given_landmarks_size(); ++i) {
        map::Landmark lm;
        lm.id = GivenLandmarkId(i);
        lm.tag = world.given_landmarks(i).tag();
        lm.position = frame->ToLatLon(Xy(world.given_landmarks(i).position()));
        landmarks.push_back(std::move(lm));
      }
    }
    for (const TracePoint& t : record->trace) driven.emplace_back(t.true_x, t.true_y);
    uint64_t sequence = 0;
    for (const v1::EvidenceBatch& e : evidence) {
      map::EvidenceBatch b = map::client::EvidenceFromProto(e);
      b.vehicle_id = "fleet";
      b.drive_id = absl::StrCat("drive-", k);
      b.sequence = ++sequence;
      if (auto s = map::ValidateEvidenceBatch(b); !s.ok()) {
        return absl::InternalError(absl::StrCat("the car's audit evidence is invalid: ", s.message()));
      }
      audit.Add(b, 0);
      ++batches;
      // ALTPILOT_AUDIT_TRACE=1: every pass and detection of the fleet with the truth beside it (the
      // landmark's error, whether it was relabeled; the nearest object of the world), on stderr.
      if (std::getenv("ALTPILOT_AUDIT_TRACE") != nullptr) {
        for (const auto& p : b.passes) {
          const int i = GivenIndex(p.landmark_id);
          const auto& g = world.given_landmarks_size() > i && i >= 0 ? world.given_landmarks(i) : v1::GivenLandmark();
          double err = -1;
          if (g.world_landmark() >= 0 && g.world_landmark() < world.world_landmarks_size()) {
            err = (Xy(world.world_landmarks(g.world_landmark()).position()) - Xy(g.position())).norm();
          }
          std::fprintf(stderr, "pass %s %s k=%d frames=%d pd=%.2f matched=%d off=%.1f,%.1f relabeled=%d err=%.1f\n",
                       p.landmark_id.c_str(), p.tag.c_str(), k, p.expected_frames, p.detection_probability,
                       p.matched_frames, p.offset_east_m, p.offset_north_m, g.relabeled() ? 1 : 0, err);
        }
        for (const auto& det : b.detections) {
          const Eigen::Vector2d x = frame->ToMap(det.position);
          double best = 1e9;
          std::string best_tag;
          for (const auto& w : world.world_landmarks()) {
            const double dd = (Xy(w.position()) - x).norm();
            if (dd < best) best = dd, best_tag = w.tag();
          }
          std::fprintf(stderr, "det %s k=%d frames=%d sim=%.2f nearest_world=%.1f (%s)\n", det.tag.c_str(), k,
                       det.frames, det.similarity, best, best_tag.c_str());
        }
      }
    }
  }
  const std::vector<map::Finding> findings = audit.Findings(landmarks, {});
  FleetOutcome out = ScoreFindings(world, findings, driven, *frame);
  out.findings = findings;
  out.drives = drives;
  out.evidence_batches = batches;
  // Auto-apply: every finding the audit makes (they are made at AuditOptions::min_confidence).
  std::map<std::string, const map::Finding*> by_landmark;
  for (const map::Finding& f : findings) {
    if (!f.landmark_id.empty()) by_landmark[f.landmark_id] = &f;
  }
  for (int i = 0; i < world.given_landmarks_size(); ++i) {
    v1::SessionLandmark l;
    l.set_id(GivenLandmarkId(i));
    *l.mutable_position_map() = world.given_landmarks(i).position();
    l.set_tag(world.given_landmarks(i).tag());
    if (auto it = by_landmark.find(l.id()); it != by_landmark.end()) {
      const map::Finding& f = *it->second;
      if (f.kind == map::FindingKind::kMissing) continue;
      if (f.kind == map::FindingKind::kMislabeled) l.set_tag(f.proposed_tag);
      if (f.kind == map::FindingKind::kMisplaced) {
        const Eigen::Vector2d p = frame->ToMap(f.proposed_position);
        l.mutable_position_map()->set_x(p.x());
        l.mutable_position_map()->set_y(p.y());
      }
    }
    out.healed.push_back(std::move(l));
  }
  int added = 0;
  for (const map::Finding& f : findings) {
    if (f.kind != map::FindingKind::kCandidateNew) continue;
    v1::SessionLandmark l;
    l.set_id(absl::StrCat("audit-", added++));
    const Eigen::Vector2d p = frame->ToMap(f.proposed_position);
    l.mutable_position_map()->set_x(p.x());
    l.mutable_position_map()->set_y(p.y());
    l.set_tag(f.proposed_tag);
    out.healed.push_back(std::move(l));
  }
  return out;
}

std::string FindingsCsv(const std::map<std::string, std::map<map::FindingKind, FindingScore>>& by_map) {
  std::ostringstream out;
  out << "map,kind,proposed,correct,precision,recall\n";
  for (const auto& [name, scores] : by_map) {
    for (map::FindingKind k : kKinds) {
      const auto it = scores.find(k);
      const FindingScore s = it == scores.end() ? FindingScore{} : it->second;
      out << name << ',' << map::FindingKindName(k) << ',' << s.proposed << ',' << s.correct << ','
          << (s.proposed > 0 ? absl::StrFormat("%.3f", static_cast<double>(s.correct) / s.proposed) : "") << ','
          << (s.relevant > 0 ? absl::StrFormat("%.3f", static_cast<double>(s.recalled) / s.relevant) : "") << '\n';
    }
  }
  return out.str();
}

}  // namespace altpilot::eval
