#ifndef ALTPILOT_SERVICES_LOCALIZATION_LOCALIZATION_TYPES_H_
#define ALTPILOT_SERVICES_LOCALIZATION_LOCALIZATION_TYPES_H_

#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "common/geo/se2.h"
#include "services/perception/perception_types.h"

// Value types of the localizer. Map frame = the frame of the map the car was given (meters, x east,
// y north); vehicle frame: x forward, y left, origin at the rear axle.
namespace altpilot::localization {

// LOCALIZED: the set is tight (position variance and heading spread below the options' limits)
// and, for models with an innovation test, agreeing evidence has been seen since the last global
// start or LOST. LOST: lost_after_updates unlikely updates in a row. LOCALIZING otherwise
// (ParticleFilter).
enum class Health { kLocalizing, kLocalized, kLost };
const char* HealthName(Health health);  // "LOCALIZING", "LOCALIZED", "LOST"

struct Particle {
  double x = 0.0, y = 0.0, theta = 0.0;  // map frame pose of the vehicle
  double weight = 0.0;                   // normalized over the set after each update
  // Map meters per odometry meter as this particle believes it: the map the car is given may be
  // scaled against the world (map noise: docs/simulator.md) and wheel odometry has a scale error of its
  // own; particles that carry the right scale keep explaining the landmarks, so resampling
  // estimates it (see MotionOptions::scale_sd).
  double scale = 1.0;
  geo::Pose2 pose() const { return geo::Pose2(x, y, theta); }
};

// One map landmark k_j with perception's best match for its text feature (Algorithm 1, step 2:
// the match does not depend on the particle, so it is computed once per frame).
struct LandmarkObservation {
  Eigen::Vector2d map_position = Eigen::Vector2d::Zero();  // k_j, map frame
  float similarity = 0.0f;                                 // c_j ∈ [0, 1]
  Eigen::Vector2f matched_point = Eigen::Vector2f::Zero(); // l̃_j, vehicle frame (x, y)
  bool matched = false;                                    // false: perception found no point
  int detection = -1;  // index into Observation::detections of the query it came from (-1: none)
  // The share of this match that is new evidence (FilterOptions::object_evidence): its landmark
  // term is multiplied by it. 1 when objects are not tracked.
  double evidence_weight = 1.0;
};

// One query's answer (landmarks sharing a feature share it): the frame's best-matching point.
struct Detection {
  float similarity = 0.0f;
  Eigen::Vector2f point = Eigen::Vector2f::Zero();  // vehicle frame
  bool found = false;
};

// Where the camera sees, for the visible set K̃ of a particle (vehicle frame).
struct CameraView {
  Eigen::Vector2d position = {1.5, 0.0};
  double yaw = 0.0;
  double horizontal_fov_rad = M_PI / 2;
  double max_range_m = 40.0;
};

// Everything one update may use. Models take what they need; absent parts are empty.
struct Observation {
  std::vector<LandmarkObservation> landmarks;
  std::vector<Detection> detections;
  CameraView camera;
  // The BEV ESDF of this frame (vehicle frame, meters, positive on road); null when absent.
  const perception::Grid* esdf = nullptr;
  // LiDAR returns at ground level labelled road / not road by perception (vehicle frame, x y),
  // subsampled by the caller: MapLite's input.
  std::vector<Eigen::Vector2f> road_points;
  std::vector<Eigen::Vector2f> offroad_points;
  // Odometry distance (m) since the previous observation update; NaN when unknown (the models
  // then count the frame as wholly new evidence).
  double displacement_m = std::nan("");
  // The landmark terms are weighted per object (LandmarkObservation::evidence_weight) instead of by
  // the frame's displacement factor, which then applies to the other terms only.
  bool weighted_by_object = false;
};

}  // namespace altpilot::localization

#endif  // ALTPILOT_SERVICES_LOCALIZATION_LOCALIZATION_TYPES_H_
