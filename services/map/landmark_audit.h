#ifndef ALTPILOT_SERVICES_MAP_LANDMARK_AUDIT_H_
#define ALTPILOT_SERVICES_MAP_LANDMARK_AUDIT_H_

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "common/geo/geodesy.h"
#include "services/map/landmark.h"

// The landmark audit (docs/landmark_audit.md): localized cars report what they saw of the map's
// landmarks, and the map service turns the evidence of many drives into findings an operator (or
// an explicit policy) accepts into the landmark store.
namespace altpilot::map {

// One pass of a car by one map landmark (the frames it had the landmark in view while localized).
struct LandmarkPass {
  std::string landmark_id;
  std::string tag;  // as the car's map had it
  int expected_frames = 0;
  // P(at least one match in this pass | the landmark is where the map says), from the car's
  // detection model; the aggregate recalibrates it against what the fleet sees.
  double detection_probability = 0;
  int matched_frames = 0;
  // Mean offset of the matches from the landmark (meters east, north; zero without matches).
  double offset_east_m = 0, offset_north_m = 0;
  double closest_range_m = 0;
};

// A tag detected at one place over consecutive frames that no mapped landmark of the tag explains.
struct UnexplainedDetection {
  geo::LatLon position;
  std::string tag;
  double similarity = 0;  // mean over the frames, [0, 1]
  int frames = 0;
};

// A car's evidence for a stretch of one drive, identified by (vehicle_id, drive_id, sequence).
struct EvidenceBatch {
  std::string vehicle_id, drive_id;
  uint64_t sequence = 0;
  int64_t time_ms = 0;
  std::vector<LandmarkPass> passes;
  std::vector<UnexplainedDetection> detections;
  std::string Key() const;  // "vehicle/drive/sequence"
};

inline constexpr size_t kMaxEvidencePerBatch = 4096;

// The stored form of a batch (JSON); EvidenceFromJson validates what it reads back.
std::string EvidenceToJson(const EvidenceBatch& batch);
absl::StatusOr<EvidenceBatch> EvidenceFromJson(std::string_view json);

// Ids 1–64 printable ASCII characters without '/', finite values in range, tags valid
// (ValidateTag), at most kMaxEvidencePerBatch passes and detections.
absl::Status ValidateEvidenceBatch(const EvidenceBatch& batch);

enum class FindingKind { kMissing = 1, kMisplaced = 2, kMislabeled = 3, kCandidateNew = 4 };
// "likely_missing", "likely_misplaced", "likely_mislabeled", "candidate_new".
std::string_view FindingKindName(FindingKind kind);
absl::StatusOr<FindingKind> ParseFindingKind(std::string_view name);

enum class FindingStatus { kOpen = 1, kAccepted = 2, kRejected = 3 };
std::string_view FindingStatusName(FindingStatus status);  // "open", "accepted", "rejected"
FindingStatus ParseFindingStatus(std::string_view name);    // kOpen for anything else

// An operator's (or the policy's) decision about a finding, as stored.
struct FindingDecision {
  std::string finding_id;
  FindingStatus status = FindingStatus::kOpen;
  std::string by;
  uint64_t revision = 0;  // of the landmark change an accept applied (0: none)
  int64_t time_ms = 0;
};

struct Finding {
  std::string id;  // "<kind>:<landmark id>" or "new:<founding detection>": stable as evidence grows
  FindingKind kind = FindingKind::kMissing;
  std::string landmark_id;  // empty for a candidate
  std::string tag;
  geo::LatLon position;           // the landmark's (a candidate's: its cluster's)
  geo::LatLon proposed_position;  // misplaced and candidates; else the position
  std::string proposed_tag;       // mislabeled and candidates
  double confidence = 0;          // posterior probability that the finding is right
  int passes = 0, seen = 0, drives = 0, detections = 0;
  double position_sd_m = 0;       // of the proposed position
  FindingStatus status = FindingStatus::kOpen;
  std::string resolved_by;
  uint64_t applied_revision = 0;
};

struct AuditOptions {
  // Prior probability that a mapped landmark is not (or no longer) where the map says, and
  // P(a pass matches the landmark's tag inside the car's gate | no such object there) per unit of
  // the pass's detection probability (clutter): the starting point of the fleet's own fit
  // (Calibrate), and what is used while there is too little evidence for one.
  double prior_wrong = 0.2;
  double false_match_rate = 0.1;
  // Passes whose detection probability is below this say too little and are not counted.
  double min_pass_detection = 0.2;
  // A finding is made at this confidence, with at least min_passes counted passes (min_seen_passes
  // seen ones for a displacement).
  double min_confidence = 0.9;
  int min_passes = 3;
  int min_seen_passes = 3;
  // Smallest displacement (m) proposed for a landmark that is seen.
  double misplaced_min_m = 3.0;
  // Unexplained detections of one tag within this radius (m) form one cluster; a cluster needs
  // candidate_min_detections detections from candidate_min_drives drives to count.
  double cluster_radius_m = 5.0;
  int candidate_min_detections = 2;
  int candidate_min_drives = 2;
  // A landmark never seen on its passes and a cluster: within relabel_radius_m (m) a cluster of
  // another tag makes it mislabeled; within move_radius_m one of its own tag makes it misplaced.
  double relabel_radius_m = 8.0;
  double move_radius_m = 20.0;
  // A tag's clusters are trusted fully while they number at most candidate_ratio × (landmarks of
  // the tag + 1), and in proportion beyond: a kind the fleet sees unexplained far more often than
  // the map has it is clutter (a look-alike) more than missing landmarks.
  double candidate_ratio = 3.0;
  // P(a detection track of one drive is a real object of its tag): a cluster seen on k drives
  // is real with confidence 1 − (1 − p)^k (clutter does not come back to the same place on
  // another drive). 0.75: perception's measured precision at similarity ≥ 0.40, the car's
  // threshold for an unexplained detection (docs/perception.md).
  double detection_precision = 0.75;
};

absl::Status ValidateAuditOptions(const AuditOptions& options);

// The aggregate of every batch received: per landmark its passes, and the unexplained detections
// clustered by tag. Replaying a batch changes nothing. Not thread-safe (the catalog serializes).
class LandmarkAudit {
 public:
  explicit LandmarkAudit(AuditOptions options = {}) : options_(options) {}

  // Adds a valid batch that arrived at landmark store revision `store_revision`; false (and
  // nothing changed) when its key was added before.
  bool Add(const EvidenceBatch& batch, uint64_t store_revision);
  bool Contains(const std::string& key) const { return batches_.count(key) > 0; }
  size_t batch_count() const { return batches_.size(); }

  // The findings the evidence supports about `landmarks` (the store's current ones), each with
  // its decision from `decisions` (by finding id) applied, by id. A landmark changed since
  // its evidence was gathered (revision newer than the evidence) starts over: its passes before
  // the change are about another position or tag.
  std::vector<Finding> Findings(const std::vector<Landmark>& landmarks,
                                const std::map<std::string, FindingDecision>& decisions) const;

  // What the fleet's passes say about its own detector, fitted by EM over the landmarks with
  // counted passes (a two-part mixture: the landmark is where the map says, and a pass matches it
  // with probability efficiency × p_pass; or it is not, and a pass matches clutter in the car's
  // gate with probability clutter × p_pass). The car's detection model is thereby recalibrated
  // against what cars actually see, and so is the clutter rate, which depends on the scene. With
  // evidence on fewer than 10 landmarks: efficiency 1, the options' false_match_rate and
  // prior_wrong.
  struct Calibration {
    double efficiency = 1.0;
    double clutter = 0.1;
    double prior_wrong = 0.2;
    int landmarks = 0;  // landmarks the fit used
  };
  Calibration Calibrate(const std::vector<Landmark>& landmarks) const;

  const AuditOptions& options() const { return options_; }

 private:
  // The passes of `lm` that count: after its last change, with enough detection probability;
  // `drives` (when given) receives the drives they came from.
  std::vector<const LandmarkPass*> Counted(const Landmark& lm, std::set<std::string>* drives = nullptr) const;
  // log P(passes | wrong) − log P(passes | there) under a calibration.
  static double LogRatio(const std::vector<const LandmarkPass*>& passes, const Calibration& c);

  struct PassRecord {
    LandmarkPass pass;
    std::string drive;  // vehicle/drive
    uint64_t revision = 0;  // of the landmark store when the batch arrived
  };
  struct Cluster {
    std::string id;  // the founding detection's batch key and index
    std::string tag;
    Eigen::Vector2d sum = Eigen::Vector2d::Zero(), sum_sq = Eigen::Vector2d::Zero();
    double weight = 0;
    int detections = 0;
    std::set<std::string> drives;
    Eigen::Vector2d mean() const { return sum / weight; }
  };
  Eigen::Vector2d Local(const geo::LatLon& p) const;
  geo::LatLon Global(const Eigen::Vector2d& p) const;

  AuditOptions options_;
  std::set<std::string> batches_;
  std::map<std::string, std::vector<PassRecord>> passes_;  // by landmark id
  std::vector<Cluster> clusters_;
  std::optional<geo::MapProjection> frame_;  // local meters, set by the first evidence
};

}  // namespace altpilot::map

#endif  // ALTPILOT_SERVICES_MAP_LANDMARK_AUDIT_H_
