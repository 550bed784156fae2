#include "services/sim/simulator.h"

#include <chrono>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "common/random.h"

namespace altpilot::sim {
namespace {

constexpr double kMaxDtS = 1.0;

// A vehicle may only be placed on (or within `tolerance_m` of) the road surface.
absl::Status CheckOnRoad(const map::RoadMap& map, const geo::Pose2& pose, double tolerance_m) {
  auto rp = map.index().Nearest(pose.translation());
  const double off_road = rp ? rp->distance_m - map.graph().edges[rp->edge].width_m / 2 : 1e9;
  if (off_road > tolerance_m) {
    return absl::InvalidArgumentError(absl::StrCat("pose (", pose.x(), ", ", pose.y(), ") is ", off_road,
                                                   " m off the road surface; place the vehicle on a road"));
  }
  return absl::OkStatus();
}

absl::Status ValidateScenario(const Scenario& s) {
  if (auto st = ValidateWorldOptions(s.world); !st.ok()) return st;
  if (s.lidar_enabled) {
    if (auto st = ValidateLidarOptions(s.lidar); !st.ok()) return st;
  }
  if (s.camera_enabled) {
    if (auto st = ValidateCameraOptions(s.camera); !st.ok()) return st;
    if (auto st = ValidateSimFeatureOptions(s.features); !st.ok()) return st;
  }
  if (auto st = ValidateVehicleOptions(s.vehicle); !st.ok()) return st;
  if (auto st = ValidateOdometryOptions(s.odometry); !st.ok()) return st;
  if (auto st = ValidateCorruptionOptions(s.corruption); !st.ok()) return st;
  if (!s.start.IsFinite() || !std::isfinite(s.start_heading)) {
    return absl::InvalidArgumentError("start pose must be finite numbers");
  }
  if (s.start_latlon) {
    if (auto st = geo::ValidateLatLon(*s.start_latlon, "start"); !st.ok()) return st;
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<std::unique_ptr<Simulator>> Simulator::Create(const Scenario& scenario) {
  if (auto s = ValidateScenario(scenario); !s.ok()) return s;
  const auto t0 = std::chrono::steady_clock::now();
  auto map = map::RoadMap::Load(scenario.map_path);
  if (!map.ok()) return map.status();
  WorldOptions world_options = scenario.world;
  if (scenario.corruption.oracle_map) {
    world_options.curb_variation = false;
    world_options.parked_car_share = 0;
    world_options.pole_density_per_km = world_options.tree_density_per_km = 0;
  }
  auto world = World::Build(*map, world_options);
  if (!world.ok()) return world.status();

  std::unique_ptr<Simulator> sim(new Simulator());
  sim->scenario_ = scenario;
  sim->world_ = std::move(*world);
  geo::Pose2 start = scenario.start;
  if (scenario.start_latlon) {
    auto xy = (*map)->projection().ToMapChecked(*scenario.start_latlon);
    if (!xy.ok()) return xy.status();
    start = geo::Pose2(*xy, scenario.start_heading);
  }
  if (auto st = CheckOnRoad(**map, start, scenario.max_start_off_road_m); !st.ok()) return st;
  sim->state_.pose = start;
  sim->last_sensed_pose_ = start;
  sim->odometry_ = std::make_unique<OdometryModel>(scenario.odometry, scenario.seed * 7919 + 1);
  sim->sensor_rng_.seed(scenario.seed * 104729 + 3);
  if (scenario.camera_enabled) {
    auto text = text::MakeTextEncoder(scenario.text_encoder);
    if (!text.ok()) return text.status();
    auto features = SimFeatureEncoder::Create(std::move(*text), sim->world_->objects(), scenario.seed, scenario.features);
    if (!features.ok()) return features.status();
    sim->feature_encoder_ = std::move(*features);
  }

  // The map the car is given: its roads (scaled and warped about the map frame's origin, so the
  // given map loads with nearly the same frame; the rest is the transform's shift), then its
  // landmarks (of the landmark-kind objects; distractors are in no map).
  sim->transform_ = MakeTruthTransform(**map, scenario.corruption);
  sim->given_roads_ = BuildGivenRoads(**map, scenario.corruption, &sim->transform_);
  std::vector<Eigen::Vector2d> positions;
  std::vector<std::string> tags;
  std::vector<int> object_of;
  const auto& objects = sim->world_->objects();
  for (int i = 0; i < static_cast<int>(objects.size()); ++i) {
    if (objects[i].distractor) continue;
    positions.push_back(objects[i].position);
    tags.push_back(objects[i].tag);
    object_of.push_back(i);
  }
  auto given = CorruptLandmarks(positions, tags, sim->transform_, scenario.corruption);
  if (!given.ok()) return given.status();
  sim->given_ = std::move(*given);
  for (GivenLandmark& g : sim->given_.landmarks) g.world_object = object_of[g.world_object];
  for (size_t k = 0; k < positions.size(); ++k) {
    sim->world_landmarks_.push_back(
        {object_of[k], tags[k], sim->transform_.Apply(positions[k]), sim->given_.mapped[k] != 0});
  }
  sim->build_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return sim;
}

absl::StatusOr<SensorFrame> Simulator::Step(const ControlCommand& command, double dt) {
  if (!std::isfinite(dt) || dt <= 0 || dt > kMaxDtS) {
    return absl::InvalidArgumentError(absl::StrCat("time step must be in (0, ", kMaxDtS, "] s, got ", dt));
  }
  if (auto s = ValidateControlCommand(command); !s.ok()) return s;
  const geo::Pose2 before = state_.pose;
  state_ = StepVehicle(state_, command, dt, scenario_.vehicle);
  distance_m_ += (state_.pose.translation() - before.translation()).norm();
  time_s_ += dt;
  collision_ = FindCollision(*world_, state_.pose, scenario_.vehicle);
  if (collision_) {
    // A contact with the object last touched, resumed within kSameContactM of driving, is the same
    // collision (the probes leave gaps a pole can fall into for a frame).
    const bool same = last_contact_m_ >= 0 && collision_->object == last_contact_object_ &&
                      distance_m_ - last_contact_m_ <= kSameContactM;
    if (!same) ++collisions_;
    last_contact_object_ = collision_->object;
    last_contact_m_ = distance_m_;
  }
  return Sense();
}

absl::Status Simulator::Teleport(const geo::Pose2& pose) {
  if (!std::isfinite(pose.x()) || !std::isfinite(pose.y()) || !std::isfinite(pose.theta())) {
    return absl::InvalidArgumentError("teleport pose has NaN/Inf");
  }
  if (auto st = CheckOnRoad(world_->map(), pose, scenario_.max_start_off_road_m); !st.ok()) return st;
  state_.pose = pose;
  state_.speed_m_s = 0.0;
  collision_ = FindCollision(*world_, state_.pose, scenario_.vehicle);  // a contact there is not a new one
  if (collision_) {
    last_contact_object_ = collision_->object;
    last_contact_m_ = distance_m_;
  }
  last_sensed_pose_ = pose;
  last_sensed_time_s_ = time_s_;
  return absl::OkStatus();
}

SensorFrame Simulator::Sense() {
  SensorFrame f;
  f.sequence = sequence_++;
  f.time_s = time_s_;
  f.speed_m_s = odometry_->CorruptSpeed(state_.speed_m_s);
  if (collision_) f.collision = collision_->what;
  f.collisions = collisions_;
  const double dt = time_s_ - last_sensed_time_s_;
  f.odometry_delta = odometry_->Corrupt(geo::Between(last_sensed_pose_, state_.pose), dt > 0 ? dt : 0.1);
  last_sensed_pose_ = state_.pose;
  last_sensed_time_s_ = time_s_;
  last_point_class_.clear();
  last_point_object_.clear();
  if (scenario_.lidar_enabled) {
    f.lidar = SimulateLidar(*world_, state_.pose, scenario_.lidar, sensor_rng_);
    for (const auto& p : f.lidar) {
      last_point_class_.push_back(p.surface);
      last_point_object_.push_back(IsLandmarkLabel(p.label) ? p.label - kFirstLandmarkLabel : -1);
    }
  }
  if (scenario_.camera_enabled) {
    f.camera = RenderCamera(*world_, state_.pose, scenario_.camera);
    // The rendered labels are the world's own (every label is an object or a class), so encoding
    // cannot fail; a failure would leave the frame without features.
    auto features = feature_encoder_->Encode(f.camera, random::SplitMix64(scenario_.seed * 0x51ed27ULL + f.sequence));
    if (features.ok()) f.features = Quantize(*features);
  }
  return f;
}

Truth Simulator::truth() const {
  Truth t;
  t.time_s = time_s_;
  t.pose = state_.pose;
  t.pose_given = transform_.Apply(state_.pose);
  t.speed_m_s = state_.speed_m_s;
  t.distance_m = distance_m_;
  t.point_class = last_point_class_;
  t.point_object = last_point_object_;
  return t;
}

}  // namespace altpilot::sim
