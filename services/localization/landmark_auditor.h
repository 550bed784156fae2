#ifndef ALTPILOT_SERVICES_LOCALIZATION_LANDMARK_AUDITOR_H_
#define ALTPILOT_SERVICES_LOCALIZATION_LANDMARK_AUDITOR_H_

#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "absl/status/status.h"
#include "common/geo/geodesy.h"
#include "common/geo/se2.h"
#include "services/localization/localization_types.h"
#include "services/map/landmark_audit.h"

// The car's side of the landmark audit (docs/landmark_audit.md): while the filter is localized
// and consistent, every frame is read against the map's landmarks from the estimate. A landmark
// in view opens a pass that records whether a detection of its tag explained it and where; a
// confident detection no landmark of its tag explains starts or extends a detection track.
// Passes and tracks end when the car has left them behind, and are handed out as evidence.
namespace altpilot::localization {

struct AuditorOptions {
  // A detection of a landmark's tag explains it at this similarity, within gate_m +
  // gate_per_m × range of its map position (seen from the estimate).
  double match_min_similarity = 0.35;
  double gate_m = 6.0;
  double gate_per_m = 0.05;
  // A detection no landmark explains is evidence from this similarity.
  double detection_min_similarity = 0.40;
  // Landmarks count as expected only within this range of the camera (and its field of view);
  // a frame's detection probability falls linearly from frame_detection_probability at the camera
  // to 0 at this range.
  double expected_range_m = 25.0;
  double frame_detection_probability = 0.5;
  // Consistent: LOCALIZED, not recovering, position variance at most this (m²): a spread inside the
  // gate (σ ≈ 2 m a side).
  double max_position_variance_m2 = 9.0;
  // A pass or a track ends once it has had no frame for this many filter updates.
  int end_after_updates = 15;
  // Detections of one tag within this distance (m) of a track's mean extend it; a track becomes
  // evidence with at least min_track_frames frames.
  double track_merge_m = 4.0;
  int min_track_frames = 2;
  // Tags perception is also asked for while auditing, beyond the map's own (within the session's
  // max_landmark_queries): what lets a car see a landmark the map lacks or has mislabeled. The
  // common street objects of crowdsourced maps by default.
  std::vector<std::string> vocabulary = {"bench",        "street lamp",  "stop sign",         "traffic signals",
                                         "bus stop",     "fountain",     "mailbox",           "fire hydrant",
                                         "trash can",    "atm",          "information board", "bicycle parking",
                                         "telephone booth"};
};

// The query id of an audit vocabulary tag (Localizer::LandmarkQueries): "audit:<tag>".
inline constexpr const char* kAuditQueryPrefix = "audit:";

absl::Status ValidateAuditorOptions(const AuditorOptions& options);

struct LandmarkEntry;  // localizer.h

// Perception's answer for one query (the landmarks sharing it), vehicle frame.
struct AuditMatch {
  std::string tag;
  std::vector<const LandmarkEntry*> landmarks;  // the query's landmarks (all of its tag)
  float similarity = 0;
  Eigen::Vector2f point = Eigen::Vector2f::Zero();
  bool found = false;
};

class LandmarkAuditor {
 public:
  LandmarkAuditor(AuditorOptions options, CameraView camera, geo::MapProjection projection)
      : options_(options), camera_(camera), projection_(projection) {}

  // One filter update. `estimate`: the pose after it, with `scale` map meters per vehicle meter;
  // not `consistent`: every open pass and track ends (evidence is gathered only while localized).
  // `landmarks`: every map landmark; `matches`: this frame's answers.
  void Add(const geo::Pose2& estimate, double scale, bool consistent, const std::vector<const LandmarkEntry*>& landmarks,
           const std::vector<AuditMatch>& matches);
  // The evidence completed since the last call (vehicle and drive ids left for the caller);
  // `flush` ends every open pass and track first.
  map::EvidenceBatch Take(bool flush);

 private:
  struct OpenPass {
    map::LandmarkPass pass;
    double miss_product = 1.0;  // Π(1 − p_d)
    Eigen::Vector2d offset_sum = Eigen::Vector2d::Zero();
    int last_update = 0;
  };
  struct Track {
    std::string tag;
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    double similarity_sum = 0;
    int frames = 0;
    int last_update = 0;
    Eigen::Vector2d mean() const { return sum / frames; }
  };
  void Close(OpenPass& pass);
  void Close(const Track& track);
  void EndAll();

  AuditorOptions options_;
  CameraView camera_;
  geo::MapProjection projection_;
  int update_ = 0;
  std::map<std::string, OpenPass> passes_;  // by landmark id
  std::vector<Track> tracks_;
  map::EvidenceBatch out_;
};

}  // namespace altpilot::localization

#endif  // ALTPILOT_SERVICES_LOCALIZATION_LANDMARK_AUDITOR_H_
