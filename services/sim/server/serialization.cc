#include "services/sim/server/serialization.h"

#include <cmath>
#include <unordered_map>

#include <google/protobuf/util/time_util.h>

#include "absl/strings/str_cat.h"
#include "common/lidar/scan_codec.h"

namespace altpilot::sim::server {
namespace {

v1::Pose2 PoseToProto(const geo::Pose2& p) {
  v1::Pose2 out;
  out.set_x(p.x());
  out.set_y(p.y());
  out.set_theta(p.theta());
  return out;
}

bool Finite(double v) { return std::isfinite(v); }

}  // namespace

v1::Extrinsics ToProto(const Mount& mount) {
  v1::Extrinsics e;
  e.mutable_translation()->set_x(mount.translation.x());
  e.mutable_translation()->set_y(mount.translation.y());
  e.mutable_translation()->set_z(mount.translation.z());
  e.set_roll(mount.roll);
  e.set_pitch(mount.pitch);
  e.set_yaw(mount.yaw);
  return e;
}

v1::SensorFrame ToProto(const SensorFrame& f, const Scenario& scenario) {
  v1::SensorFrame out;
  out.set_sequence(f.sequence);
  *out.mutable_stamp() = google::protobuf::util::TimeUtil::NanosecondsToTimestamp(
      static_cast<int64_t>(std::llround(f.time_s * 1e9)));
  out.set_time_s(f.time_s);
  out.set_speed_m_s(f.speed_m_s);
  out.set_collision(f.collision);
  out.set_collisions(f.collisions);
  *out.mutable_odometry_delta() = PoseToProto(f.odometry_delta);
  if (scenario.lidar_enabled) {
    auto* l = out.mutable_lidar();
    const int n = static_cast<int>(f.lidar.size());
    l->mutable_x()->Reserve(n);
    l->mutable_y()->Reserve(n);
    l->mutable_z()->Reserve(n);
    l->mutable_intensity()->Reserve(n);
    l->mutable_ring()->Reserve(n);
    l->mutable_azimuth()->Reserve(n);
    for (const auto& p : f.lidar) {
      l->add_x(p.xyz.x());
      l->add_y(p.xyz.y());
      l->add_z(p.xyz.z());
      l->add_intensity(p.intensity);
      l->add_ring(p.ring);
      l->add_azimuth(p.azimuth_rad);
    }
    *l->mutable_extrinsics() = ToProto(scenario.lidar.mount);
    l->set_channels(scenario.lidar.channels);
    lidar::PackScan(lidar::kScanQuantumM, l);  // a scan that does not fit the packed form stays floats
  }
  if (scenario.camera_enabled) {
    auto* c = out.mutable_camera();
    const CameraOptions& o = scenario.camera;
    c->mutable_intrinsics()->set_width(o.width);
    c->mutable_intrinsics()->set_height(o.height);
    c->mutable_intrinsics()->set_fx(o.fx());
    c->mutable_intrinsics()->set_fy(o.fy());
    c->mutable_intrinsics()->set_cx(o.cx());
    c->mutable_intrinsics()->set_cy(o.cy());
    *c->mutable_extrinsics() = ToProto(o.mount);
    // The features only: the label image is truth.
    const QuantizedFeatureImage& q = f.features;
    auto* fi = c->mutable_features();
    fi->set_grid_width(static_cast<uint32_t>(q.grid_width));
    fi->set_grid_height(static_cast<uint32_t>(q.grid_height));
    fi->set_patch_px(static_cast<uint32_t>(q.patch_px));
    fi->set_dimension(static_cast<uint32_t>(q.dimension));
    fi->set_scale(q.scale);
    fi->set_data(reinterpret_cast<const char*>(q.values.data()), q.values.size());
    fi->set_encoder("sim-vlm");
  }
  return out;
}

v1::Truth ToProto(const Truth& t) {
  v1::Truth out;
  out.set_time_s(t.time_s);
  *out.mutable_pose() = PoseToProto(t.pose);
  *out.mutable_pose_given() = PoseToProto(t.pose_given);
  out.set_speed_m_s(t.speed_m_s);
  out.set_distance_m(t.distance_m);
  for (auto c : t.point_class) out.add_point_class(static_cast<uint32_t>(c));
  for (int o : t.point_object) out.add_point_object(o);
  return out;
}

v1::ResetResponse ToResetResponse(const Simulator& sim) {
  v1::ResetResponse out;
  const Truth truth = sim.truth();
  *out.mutable_start_pose() = PoseToProto(truth.pose);
  *out.mutable_start_pose_given() = PoseToProto(truth.pose_given);
  out.set_landmark_objects(static_cast<uint32_t>(sim.world_landmarks().size()));
  out.set_distractor_objects(
      static_cast<uint32_t>(sim.world().objects().size() - sim.world_landmarks().size()));
  for (const WorldLandmark& w : sim.world_landmarks()) {
    auto* lm = out.add_world_landmarks();
    lm->set_tag(w.tag);
    lm->mutable_position()->set_x(w.position_given.x());
    lm->mutable_position()->set_y(w.position_given.y());
    lm->set_mapped(w.mapped);
  }
  out.mutable_corruption_center()->set_x(sim.corruption().center.x());
  out.mutable_corruption_center()->set_y(sim.corruption().center.y());
  out.set_corruption_scale(sim.corruption().scale);
  std::unordered_map<int, int> world_index;  // world object → index in world_landmarks
  for (int k = 0; k < static_cast<int>(sim.world_landmarks().size()); ++k) {
    world_index[sim.world_landmarks()[k].world_object] = k;
  }
  for (const auto& g : sim.given_landmarks().landmarks) {
    auto* lm = out.add_given_landmarks();
    lm->set_tag(g.tag);
    lm->mutable_position()->set_x(g.position.x());
    lm->mutable_position()->set_y(g.position.y());
    const auto it = world_index.find(g.world_object);
    lm->set_world_landmark(it == world_index.end() ? -1 : it->second);
    lm->set_relabeled(g.false_positive);
  }
  out.set_build_ms(sim.build_ms());
  return out;
}

absl::StatusOr<Scenario> FromProto(const v1::ResetRequest& r) {
  Scenario s;
  if (r.map_path().empty()) return absl::InvalidArgumentError("map_path is empty");
  s.map_path = r.map_path();
  if (r.has_start_latlon()) {
    s.start_latlon = geo::LatLon{r.start_latlon().lat(), r.start_latlon().lon()};
    s.start_heading = r.start_heading();
  } else {
    if (!Finite(r.start_pose().x()) || !Finite(r.start_pose().y()) || !Finite(r.start_pose().theta())) {
      return absl::InvalidArgumentError("start_pose must be finite numbers");
    }
    s.start = geo::Pose2(r.start_pose().x(), r.start_pose().y(), r.start_pose().theta());
  }
  for (const auto& p : r.points()) {
    if (!Finite(p.x()) || !Finite(p.y())) return absl::InvalidArgumentError("points must be finite numbers");
  }
  // The sensors' seed: another drive through the same world and map when drive_seed is set.
  s.seed = r.has_drive_seed() ? r.drive_seed() : r.seed();
  const auto& w = r.world();
  if (w.sidewalk_width_m() != 0) s.world.sidewalk_width_m = w.sidewalk_width_m();
  if (w.curb_height_m() != 0) s.world.curb_height_m = w.curb_height_m();
  if (w.landmark_density_per_km() != 0) s.world.placement.density_per_km = w.landmark_density_per_km();
  if (w.landmark_tags_size() > 0) s.world.placement.tags.assign(w.landmark_tags().begin(), w.landmark_tags().end());
  s.world.buildings = !w.no_buildings();
  s.world.curb_variation = !w.uniform_curbs();
  if (w.has_curb_height_min_m()) s.world.curb_height_min_m = w.curb_height_min_m();
  if (w.has_curb_height_max_m()) s.world.curb_height_max_m = w.curb_height_max_m();
  if (w.has_no_curb_share()) s.world.no_curb_share = w.no_curb_share();
  if (w.has_driveway_spacing_m()) s.world.driveway_spacing_m = w.driveway_spacing_m();
  if (w.has_parked_car_share()) s.world.parked_car_share = w.parked_car_share();
  if (w.has_pole_density_per_km()) s.world.pole_density_per_km = w.pole_density_per_km();
  if (w.has_tree_density_per_km()) s.world.tree_density_per_km = w.tree_density_per_km();
  s.world.placement.seed = r.seed();
  s.world.seed = r.seed();
  const auto& c = r.corruption();
  s.corruption.scale_pct = c.scale_pct();
  s.corruption.landmark_noise_sigma_m = c.landmark_noise_sigma_m();
  s.corruption.false_negative_pct = c.false_negative_pct();
  s.corruption.false_positive_pct = c.false_positive_pct();
  s.corruption.warp_m = c.warp_m();
  s.corruption.scale_landmarks = c.scale_landmarks();
  s.corruption.oracle_map = c.oracle_map();
  if (c.has_map_coverage()) s.corruption.map_coverage = c.map_coverage();
  if (c.has_click_noise_sigma_m()) s.corruption.click_noise_sigma_m = c.click_noise_sigma_m();
  if (c.has_trace_offset_m()) s.corruption.trace_offset_m = c.trace_offset_m();
  if (c.trace_correlation_m() != 0) s.corruption.trace_correlation_m = c.trace_correlation_m();
  if (c.has_width_error_pct()) s.corruption.width_error_pct = c.width_error_pct();
  if (c.warp_correlation_m() != 0) s.corruption.warp_correlation_m = c.warp_correlation_m();
  s.corruption.seed = r.seed();
  s.lidar_enabled = !r.disable_lidar();
  s.camera_enabled = !r.disable_camera();
  if (r.oracle_features()) {
    // Near-oracle features at a fine output stride, so small and far objects show as they did
    // for a per-pixel label camera.
    s.features.oracle = true;
    s.features.patch_px = 4;
  }
  const auto& od = r.odometry();
  if (od.has_yaw_scale_sigma()) s.odometry.yaw_scale_sigma = od.yaw_scale_sigma();
  if (od.has_yaw_noise_rad_per_sqrt_rad()) s.odometry.yaw_noise_rad_per_sqrt_rad = od.yaw_noise_rad_per_sqrt_rad();
  if (od.has_slip_per_m_s()) s.odometry.slip_per_m_s = od.slip_per_m_s();
  if (od.has_lateral_slip_s()) s.odometry.lateral_slip_s = od.lateral_slip_s();
  if (od.has_speed_bias_sigma()) s.odometry.speed_bias_sigma = od.speed_bias_sigma();
  if (od.has_speed_noise_m_s()) s.odometry.speed_noise_m_s = od.speed_noise_m_s();
  if (od.has_failure_rate_per_km()) s.odometry.failure_rate_per_km = od.failure_rate_per_km();
  if (r.perfect_odometry()) {
    s.odometry = OdometryOptions::Perfect();
  } else if (r.odometry_drift_scale() != 0) {
    const double k = r.odometry_drift_scale();
    if (!Finite(k) || k < 0) return absl::InvalidArgumentError("odometry_drift_scale must be a finite number >= 0");
    s.odometry = s.odometry.Scaled(k);
  }
  return s;
}

absl::StatusOr<ControlCommand> FromProto(const v1::ControlCommand& c) {
  ControlCommand out{c.steer(), c.throttle(), c.brake()};
  if (auto s = ValidateControlCommand(out); !s.ok()) return s;
  return out;
}

}  // namespace altpilot::sim::server
