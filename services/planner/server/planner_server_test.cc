// The planner server's config: defaults, overrides and range checks naming the key.
#include "services/planner/server/planner_server.h"

#include <utility>

#include <gtest/gtest.h>

namespace altpilot::planner::server {
namespace {

TEST(PlannerServerConfig, DefaultsAreTheLibrarysAndTheDocumentedPorts) {
  auto p = PlannerServerConfigFrom(Config());
  ASSERT_TRUE(p.ok()) << p.status();
  EXPECT_EQ(p->server.address, "127.0.0.1:50054");
  EXPECT_EQ(p->server.metrics_address, "127.0.0.1:9154");
  EXPECT_EQ(p->source.map_service, "127.0.0.1:50051");
  EXPECT_EQ(p->limits.max_routes, 256);
  EXPECT_EQ(p->planner.tracker.lookahead_m, 15.0);
  EXPECT_EQ(p->planner.frenet.cruise_speed_m_s, FrenetOptions().cruise_speed_m_s);
  EXPECT_EQ(p->planner.tracking.speed_pid.output_min, -VehicleLimits().max_brake_m_s2);
  EXPECT_EQ(p->planner.tracking.speed_pid.output_max, VehicleLimits().max_accel_m_s2);
}

TEST(PlannerServerConfig, OverridesReachBothThePlannerAndTheController) {
  auto c = Config::FromYaml(
      "server: {workers: 4}\nmax_routes: 8\ncruise_speed_m_s: 5\nlookahead_m: 20\n"
      "vehicle: {max_speed_m_s: 10, max_brake_m_s2: 5}\nmap_path: town.osm\n");
  ASSERT_TRUE(c.ok()) << c.status();
  auto p = PlannerServerConfigFrom(*c);
  ASSERT_TRUE(p.ok()) << p.status();
  EXPECT_EQ(p->limits.workers, 4);
  EXPECT_EQ(p->limits.max_routes, 8);
  EXPECT_EQ(p->planner.frenet.cruise_speed_m_s, 5.0);
  EXPECT_EQ(p->planner.tracker.lookahead_m, 20.0);
  EXPECT_EQ(p->planner.frenet.limits.max_speed_m_s, 10.0);
  EXPECT_EQ(p->planner.tracking.limits.max_brake_m_s2, 5.0);
  EXPECT_EQ(p->planner.tracking.speed_pid.output_min, -5.0);
  EXPECT_EQ(p->source.map_path, "town.osm");
}

TEST(PlannerServerConfig, OutOfRangeValuesNameTheirKey) {
  const std::pair<const char *, const char *> cases[] = {
      {"max_routes: 0", "max_routes"},
      {"max_routes: many", "max_routes"},
      {"server: {workers: 0}", "server.workers"},
      {"idle_timeout_s: -1", "idle_timeout_s"},
      {"lookahead_m: -1", "lookahead_m"},
      {"cruise_speed_m_s: 20", "cruise_speed_m_s"},  // above vehicle.max_speed_m_s
      {"vehicle: {width_m: 0}", "vehicle.width_m"},
      {"frenet: {clearance_margin_m: -0.1}", "frenet.clearance_margin_m"},
  };
  for (const auto &[yaml, key] : cases) {
    auto c = Config::FromYaml(yaml);
    ASSERT_TRUE(c.ok()) << yaml;
    auto p = PlannerServerConfigFrom(*c);
    ASSERT_FALSE(p.ok()) << yaml;
    EXPECT_EQ(p.status().code(), absl::StatusCode::kInvalidArgument) << yaml;
    EXPECT_NE(p.status().message().find(key), std::string::npos) << p.status();
  }
}

// The shipped file documents the defaults: loading it changes nothing.
TEST(PlannerServerConfig, DeployFileGivesTheDefaults) {
  auto c = Config::Load(ALTPILOT_SOURCE_DIR "/deploy/config/planner.yaml");
  ASSERT_TRUE(c.ok()) << c.status();
  auto from_file = PlannerServerConfigFrom(*c);
  ASSERT_TRUE(from_file.ok()) << from_file.status();
  auto defaults = PlannerServerConfigFrom(Config());
  ASSERT_TRUE(defaults.ok());
  const PlannerServerConfig &a = *from_file, &b = *defaults;
  EXPECT_EQ(a.server.address, b.server.address);
  EXPECT_EQ(a.server.metrics_address, b.server.metrics_address);
  EXPECT_EQ(a.server.max_message_bytes, b.server.max_message_bytes);
  EXPECT_EQ(a.limits.workers, b.limits.workers);
  EXPECT_EQ(a.limits.max_routes, b.limits.max_routes);
  EXPECT_EQ(a.limits.idle_timeout, b.limits.idle_timeout);
  EXPECT_EQ(a.source.map_service, b.source.map_service);
  EXPECT_EQ(a.source.map_path, b.source.map_path);
  const PlannerOptions &pa = a.planner, &pb = b.planner;
  EXPECT_EQ(pa.frenet.cruise_speed_m_s, pb.frenet.cruise_speed_m_s);
  EXPECT_EQ(pa.tracker.lookahead_m, pb.tracker.lookahead_m);
  const VehicleLimits &la = pa.frenet.limits, &lb = pb.frenet.limits;
  EXPECT_EQ(la.wheelbase_m, lb.wheelbase_m);
  EXPECT_EQ(la.max_steer_rad, lb.max_steer_rad);
  EXPECT_EQ(la.max_accel_m_s2, lb.max_accel_m_s2);
  EXPECT_EQ(la.max_brake_m_s2, lb.max_brake_m_s2);
  EXPECT_EQ(la.max_speed_m_s, lb.max_speed_m_s);
  EXPECT_EQ(la.width_m, lb.width_m);
  EXPECT_EQ(pa.route.max_goal_snap_m, pb.route.max_goal_snap_m);
  EXPECT_EQ(pa.route.max_start_snap_m, pb.route.max_start_snap_m);
  EXPECT_EQ(pa.frenet.clearance_margin_m, pb.frenet.clearance_margin_m);
  EXPECT_EQ(pa.frenet.comfort_accel_m_s2, pb.frenet.comfort_accel_m_s2);
  EXPECT_EQ(pa.frenet.comfort_decel_m_s2, pb.frenet.comfort_decel_m_s2);
  EXPECT_EQ(pa.frenet.comfort_lateral_accel_m_s2, pb.frenet.comfort_lateral_accel_m_s2);
  EXPECT_EQ(pa.frenet.max_lateral_accel_m_s2, pb.frenet.max_lateral_accel_m_s2);
  EXPECT_EQ(pa.tracking.stanley.gain, pb.tracking.stanley.gain);
  EXPECT_EQ(pa.tracking.speed_pid.kp, pb.tracking.speed_pid.kp);
  EXPECT_EQ(pa.tracking.speed_pid.ki, pb.tracking.speed_pid.ki);
  EXPECT_EQ(pa.tracking.speed_pid.kd, pb.tracking.speed_pid.kd);
}

}  // namespace
}  // namespace altpilot::planner::server
