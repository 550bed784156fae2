#ifndef ALTPILOT_SERVICES_SIM_SIMULATOR_H_
#define ALTPILOT_SERVICES_SIM_SIMULATOR_H_

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "common/geo/geodesy.h"
#include "common/text/text_encoder.h"
#include "services/sim/collision.h"
#include "services/sim/given_map.h"
#include "services/sim/map_corruption.h"
#include "services/sim/odometry_model.h"
#include "services/sim/sensors.h"
#include "services/sim/sim_feature_encoder.h"
#include "services/sim/vehicle_model.h"
#include "services/sim/world.h"

namespace altpilot::sim {

// One run: which map, where the vehicle starts, every sensor/world/noise knob, the seed.
// `corruption.oracle_map` also turns the world's realism off (no distractors, the same curb on
// every road): with it, the world is the map at 0 % noise (the old simulator).
struct Scenario {
  std::string map_path;
  // Start in the true map frame, or (when set) at a WGS84 position with `start_heading`.
  geo::Pose2 start;
  std::optional<geo::LatLon> start_latlon;
  double start_heading = 0.0;
  uint64_t seed = 1;
  WorldOptions world = RealisticWorldOptions();
  LidarOptions lidar;
  CameraOptions camera;
  bool lidar_enabled = true;
  bool camera_enabled = true;
  VehicleOptions vehicle;
  OdometryOptions odometry;
  CorruptionOptions corruption;
  // The camera's vision-language model and the text space its features live in (must be the
  // car's map service's, so tags and pixels share one space).
  SimFeatureOptions features;
  text::TextEncoderOptions text_encoder;
  // A start farther than this from the road surface's edge is refused (meters).
  double max_start_off_road_m = 0.5;
};

// What the vehicle's sensors report in one step (no truth in here).
struct SensorFrame {
  uint64_t sequence = 0;
  double time_s = 0.0;
  std::vector<LidarPoint> lidar;  // LidarPoint's label/surface are truth: the adapter keeps them out
  LabelImage camera;  // truth (instance labels): the adapter keeps it out, like LidarPoint's labels
  QuantizedFeatureImage features;  // what the camera's vision-language model delivers
  geo::Pose2 odometry_delta;
  double speed_m_s = 0.0;
  // The collision sensor: what the body touches now (empty: nothing), and how many collisions
  // the run has had (a contact with another object than the last one, or with the same one after
  // more than 5 m clear of it).
  std::string collision;
  uint32_t collisions = 0;
};

// An object of a landmark kind in the world (distractors excluded), for evaluation.
struct WorldLandmark {
  int world_object = -1;  // index into World::objects()
  std::string tag;        // true tag
  Eigen::Vector2d position_given = Eigen::Vector2d::Zero();  // true position through the truth transform
  bool mapped = false;    // in the given map (before false negatives)
};

struct Truth {
  double time_s = 0.0;
  geo::Pose2 pose;        // true map frame
  geo::Pose2 pose_given;  // on the given (corrupted) map
  double speed_m_s = 0.0;  // true
  double distance_m = 0.0;
  std::vector<SurfaceClass> point_class;  // of the last frame's LiDAR returns
  std::vector<int> point_object;          // World::objects() index (distractors too) or -1
};

// The simulator: a true world built from the map, a vehicle in it, its sensors, and the
// corrupted map the car is given. Lockstep: the state changes only in Step. Not thread-safe
// (one caller drives one simulator; the gRPC adapter serializes).
class Simulator {
 public:
  // Loads the map, builds the world, places the vehicle. INVALID_ARGUMENT for bad options or an
  // off-road start, NOT_FOUND / INVALID_ARGUMENT for map files as RoadMap::Load.
  static absl::StatusOr<std::unique_ptr<Simulator>> Create(const Scenario& scenario);

  // Advances by dt (> 0, <= 1 s) under `command`, then senses. The body's contacts with objects
  // and buildings (FindCollision) are sensed and counted; the vehicle has no contact physics (it
  // drives through, as CARLA's leaderboard counts an infraction and the run goes on).
  absl::StatusOr<SensorFrame> Step(const ControlCommand& command, double dt);
  // Senses at the current state without moving (the first frame of a run).
  SensorFrame Sense();

  // Moves the vehicle to `pose` (true map frame; on the road surface, as Create's start) and stops
  // it, without the odometry noticing: the "kidnapped robot" of localization experiments.
  absl::Status Teleport(const geo::Pose2& pose);

  Truth truth() const;
  // What the body touches now, and the collisions so far.
  const std::optional<Collision>& collision() const { return collision_; }
  uint32_t collisions() const { return collisions_; }
  const World& world() const { return *world_; }
  // The transform that moves the truth onto the given map (scale, warp, frame shift).
  const CorruptionTransform& corruption() const { return transform_; }
  // given_landmarks().landmarks[i].world_object indexes World::objects(); `mapped` is per
  // world_landmarks() entry.
  const CorruptedLandmarks& given_landmarks() const { return given_; }
  const GivenRoads& given_roads() const { return given_roads_; }
  const std::vector<WorldLandmark>& world_landmarks() const { return world_landmarks_; }
  const Scenario& scenario() const { return scenario_; }
  // The camera's feature model (null when the camera is disabled).
  const SimFeatureEncoder* feature_encoder() const { return feature_encoder_.get(); }
  double build_ms() const { return build_ms_; }

 private:
  Simulator() = default;

  Scenario scenario_;
  std::unique_ptr<World> world_;
  VehicleState state_;
  std::unique_ptr<OdometryModel> odometry_;
  std::unique_ptr<SimFeatureEncoder> feature_encoder_;
  std::mt19937_64 sensor_rng_;
  CorruptionTransform transform_;
  CorruptedLandmarks given_;
  GivenRoads given_roads_;
  std::vector<WorldLandmark> world_landmarks_;
  geo::Pose2 last_sensed_pose_;
  double last_sensed_time_s_ = 0.0;
  uint64_t sequence_ = 0;
  double time_s_ = 0.0;
  double distance_m_ = 0.0;
  std::vector<SurfaceClass> last_point_class_;
  std::optional<Collision> collision_;
  uint32_t collisions_ = 0;
  static constexpr double kSameContactM = 5.0;
  int last_contact_object_ = -1;  // Collision::object of the last contact
  double last_contact_m_ = -1;    // distance_m_ at it (-1: none yet)
  std::vector<int> last_point_object_;
  double build_ms_ = 0.0;
};

}  // namespace altpilot::sim

#endif  // ALTPILOT_SERVICES_SIM_SIMULATOR_H_
