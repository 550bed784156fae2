#ifndef ALTPILOT_SERVICES_LOCALIZATION_LOCALIZER_H_
#define ALTPILOT_SERVICES_LOCALIZATION_LOCALIZER_H_

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "common/geo/se2.h"
#include "services/localization/landmark_auditor.h"
#include "services/localization/particle_filter.h"
#include "services/map/road_map.h"
#include "services/perception/perception_types.h"

// One vehicle's localization session: the particle filter with its observation model, the map
// landmarks it scores against, and the translation of a perception result (matches by landmark id,
// the ESDF, ground samples) into the filter's Observation. It also chooses which landmarks
// perception should look for in the next frame. The gRPC adapter and in-process callers
// (evaluation, tests) both drive this class, so they produce the same estimates.
namespace altpilot::localization {

// A map landmark as localization needs it: map-frame position, tag, optional text feature.
struct LandmarkEntry {
  std::string id;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  std::string tag;
  std::vector<float> feature;  // empty: perception encodes the tag itself
};

struct LocalizerOptions {
  std::string method = "altpilot";  // an observation model name (MakeObservationModel)
  // A session's filter: a global initialization with 20 particles per meter of road (at most
  // 200,000), shrinking only as the set concentrates; a set tight over 50 m of driving confirms
  // itself without a landmark explained (see FilterOptions).
  FilterOptions filter = [] {
    FilterOptions f;
    f.global_particles = 200000;
    f.global_particles_per_m = 20;
    f.adaptive_global_count = true;
    f.confirm_tight_m = 50;
    return f;
  }();
  ObservationOptions observation;
  CameraView camera;
  int max_landmark_queries = 64;  // landmarks asked of perception per frame; [0, 1000]
  int query_particles = 1000;     // particles examined (evenly strided) when choosing them; ≥ 1
  int feature_dimension = 512;    // a landmark feature, when given, must have this dimension
  // MapLite input: ground samples scored per class (perception is asked for this many).
  int ground_samples = 200;
  // The filter runs only once the car has moved this far or turned this much since its last run
  // (odometry accumulated meanwhile), as AMCL's update_min_d/update_min_a: a car standing at a
  // light would otherwise re-apply the same frame's likelihood every tick and collapse the set
  // onto one particle, and the motion noise floors would random-walk it. 0 = every tick.
  double min_update_distance_m = 0.2;
  double min_update_rotation_rad = 0.05;
  // The odometry checked against the wheels (beyond the paper): when the wheels report at least
  // odometry_check_min_m for a tick and the odometry's translation is below odometry_check_ratio
  // × theirs, the odometry is taken as failed (a LiDAR odometry's scan matching degenerates in
  // featureless stretches and reports a fraction of the motion for a second or two) and its
  // translation is replaced by the wheels' distance, in its own direction (straight ahead when it
  // has none); its rotation is kept. One such failure at 8 m/s loses ~10 m in a jump the motion
  // noise does not cover; with the check the median APE of the development drives fell from 3.9
  // to 1.9 m (docs/localization.md). 0 disables; ratio in [0, 1], min in [0, 100] m.
  double odometry_check_ratio = 0.5;
  double odometry_check_min_m = 0.2;
  // The landmark audit (landmark_auditor.h): off unless asked for (SessionConfig.audit_landmarks).
  bool audit = false;
  AuditorOptions auditor;
};

absl::Status ValidateLocalizerOptions(const LocalizerOptions& options);

// Perception's answer for one landmark query (vehicle frame).
struct FrameMatch {
  std::string id;
  float similarity = 0;  // c ∈ [0, 1]
  Eigen::Vector2f position = Eigen::Vector2f::Zero();
  bool found = false;
};

// One frame's perception result as the filter uses it.
struct FrameObservation {
  std::vector<FrameMatch> matches;
  std::optional<perception::Grid> esdf;  // vehicle frame, meters, positive on road
  std::vector<Eigen::Vector2f> road_samples, offroad_samples;
};

// What perception should look for. Algorithm 1's best-matching point depends only on the
// landmark's feature, so landmarks that share a feature share one query: one per distinct tag
// ("tag:<tag>"), or per landmark given with its own feature ("id:<id>"). Every landmark of the
// group is then scored against that query's match.
struct LandmarkQueryItem {
  std::string id, tag;
  std::vector<float> feature;
};

class Localizer {
 public:
  // INVALID_ARGUMENT for invalid options or an unknown method; the map must not be null.
  static absl::StatusOr<std::unique_ptr<Localizer>> Create(const LocalizerOptions& options,
                                                           std::shared_ptr<const map::RoadMap> map);

  // Landmarks: replace all, or apply one change. INVALID_ARGUMENT for an empty id, a non-finite
  // position, or a feature of the wrong dimension / with NaN (nothing is changed then).
  absl::Status SetLandmarks(std::vector<LandmarkEntry> landmarks);
  absl::Status UpsertLandmark(LandmarkEntry landmark);
  void RemoveLandmark(const std::string& id);
  size_t landmark_count() const { return landmarks_.size(); }

  absl::Status InitializeGlobal();
  absl::Status InitializeAround(const geo::Pose2& pose, const Eigen::Matrix3d& covariance);

  // One tick: motion update with `odometry_delta`, then the observation update with `frame` (null:
  // motion only, and the estimate says so). Below the min_update_* motion the tick only
  // accumulates the odometry (standing()). The frame is validated before anything changes:
  // INVALID_ARGUMENT for NaN/Inf or an inconsistent grid; FAILED_PRECONDITION before Initialize.
  // Matches naming unknown queries are ignored and counted (landmarks deleted meanwhile).
  // `wheel_distance_m`: the distance the wheel speed reports for the same tick (odometry_check_*),
  // when the caller has it.
  absl::Status Update(const geo::Pose2& odometry_delta, const FrameObservation* frame,
                      std::optional<double> wheel_distance_m = std::nullopt);
  // Audit evidence completed since the last call (empty unless options.audit); `flush` ends every
  // open pass first (the drive is over).
  map::EvidenceBatch TakeAuditEvidence(bool flush);
  // Ticks whose odometry translation was replaced by the wheels' (odometry_check_ratio).
  int odometry_replacements() const { return odometry_replacements_; }

  Estimate estimate() const { return filter_->estimate(); }
  // ParticleFilter::SetProbe with `pose` at the set's current odometry scale (nullopt: stop).
  void SetProbe(const std::optional<geo::Pose2>& pose);
  const std::optional<ProbeScore>& last_probe() const { return filter_->last_probe(); }
  const ParticleFilter& filter() const { return *filter_; }
  int unknown_matches() const { return unknown_matches_; }
  // The last tick did not run the filter: the car had not moved enough since its last run.
  bool standing() const { return standing_; }
  const LocalizerOptions& options() const { return options_; }
  const map::RoadMap& map() const { return *map_; }
  // The queries for the next frame, at most max_landmark_queries: those whose landmarks are
  // visible (camera FOV and range) from the current particles first, ranked by the particle weight
  // that sees them, then the rest; empty for methods that use no landmarks.
  std::vector<LandmarkQueryItem> LandmarkQueries() const;
  // The perception ground samples this session's method wants per class (0 = none).
  int wanted_ground_samples() const;

 private:
  Localizer(LocalizerOptions options, std::unique_ptr<ParticleFilter> filter, std::shared_ptr<const map::RoadMap> map);
  void Audit(const FrameObservation& frame);
  absl::Status ValidateEntry(const LandmarkEntry& entry) const;
  void RebuildGroups();

  const LocalizerOptions options_;
  std::unique_ptr<ParticleFilter> filter_;
  std::shared_ptr<const map::RoadMap> map_;
  std::unique_ptr<LandmarkAuditor> auditor_;  // options_.audit
  std::map<std::string, LandmarkEntry> landmarks_;
  // Query key → the landmarks that share it (pointers into landmarks_, rebuilt on every change).
  std::map<std::string, std::vector<const LandmarkEntry*>> groups_;
  int unknown_matches_ = 0;
  int odometry_replacements_ = 0;
  geo::Pose2 pending_odometry_;  // accumulated since the filter last ran
  bool standing_ = false;
};

}  // namespace altpilot::localization

#endif  // ALTPILOT_SERVICES_LOCALIZATION_LOCALIZER_H_
