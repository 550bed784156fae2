// The whole planner in closed loop: route → progress → Frenet trajectory → Stanley + PID, driving
// the simulator's kinematic bicycle on an OSM fixture until it stops at the goal.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "services/planner/controllers.h"
#include "services/planner/frenet_planner.h"
#include "services/planner/route_planner.h"
#include "services/planner/route_window.h"
#include "services/planner/testing/planner_fixtures.h"
#include "services/sim/vehicle_model.h"

namespace altpilot::planner {
namespace {

constexpr double kDt = 0.1;

// Straight lead-in, a 25 m radius left curve, then north past a T junction (a side road east).
struct Fixture {
  map::testing::OsmFixture osm;
  std::shared_ptr<const map::RoadMap> map;
};

Fixture CurvedTown() {
  Fixture f;
  const auto lead = f.osm.Road(0, 0, 60, 0, {{"highway", "residential"}});
  std::vector<int64_t> arc{lead.back()};
  for (int deg = 5; deg <= 90; deg += 5) {
    const double a = (deg - 90) * M_PI / 180;
    arc.push_back(f.osm.Node(60 + 25 * std::cos(a), 25 + 25 * std::sin(a)));
  }
  f.osm.Way(arc, {{"highway", "residential"}});
  std::vector<int64_t> north{arc.back()};
  for (int y = 45; y <= 125; y += 20) north.push_back(f.osm.Node(85, y));
  f.osm.Way(north, {{"highway", "residential"}});
  f.osm.Way({arc.back(), f.osm.Node(145, 25)}, {{"highway", "residential"}});
  f.map = testing::LoadFixture(f.osm, "planner_closed_loop.osm");
  return f;
}

// Road clearance from the centerlines: half the way's width minus the distance to the nearest
// one (brute force over the few fixture segments: cheaper than an index here).
ClearanceFn RoadClearance(const map::RoadGraph& graph) {
  return [&graph](const Eigen::Vector2d& p) {
    double best = -std::numeric_limits<double>::infinity();
    for (const map::RoadEdge& e : graph.edges) {
      for (size_t i = 0; i + 1 < e.polyline.size(); ++i) {
        const Eigen::Vector2d a = e.polyline[i], ab = e.polyline[i + 1] - a;
        const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
        best = std::max(best, 0.5 * e.width_m - (p - (a + t * ab)).norm());
      }
    }
    return best;
  };
}

struct DriveResult {
  sim::VehicleState final_state;
  double seconds = 0.0;
  int emergencies = 0;
  double max_cross_track_m = 0.0;
  double min_clearance_m = std::numeric_limits<double>::infinity();
  bool stopped = false;
};

DriveResult Drive(const Route& route, const geo::Pose2& start, const ClearanceFn& clearance, double max_seconds) {
  auto tracker = RouteTracker::Create(route);
  auto frenet = FrenetPlanner::Create({});
  EXPECT_TRUE(tracker.ok() && frenet.ok());
  const TrackingOptions tracking;
  const sim::VehicleOptions vehicle;
  Pid pid(tracking.speed_pid);
  sim::VehicleState state{start, 0.0, 0.0};
  Trajectory previous;
  bool have_previous = false;
  double last_speed = 0.0;
  int still = 0;
  DriveResult out;
  for (int k = 0; k < static_cast<int>(max_seconds / kDt); ++k) {
    auto progress = tracker->Update(state.pose);
    EXPECT_TRUE(progress.ok());
    if (!progress.ok()) break;
    if (k * kDt > 3.0) out.max_cross_track_m = std::max(out.max_cross_track_m, std::abs(progress->cross_track_m));
    const PlanningInput in{state.pose, state.speed_m_s, (state.speed_m_s - last_speed) / kDt, progress->station_m};
    auto plan = frenet->Plan(route, in, clearance, have_previous ? &previous : nullptr);
    EXPECT_TRUE(plan.ok()) << plan.status();
    if (!plan.ok()) break;
    out.emergencies += plan->emergency_stop;
    const TrackingResult control = TrackTrajectory(state.pose, state.speed_m_s, plan->trajectory, tracking, pid, kDt);
    pid = control.pid;
    previous = std::move(plan->trajectory);
    have_previous = true;
    last_speed = state.speed_m_s;
    const Command c = control.command;
    state = sim::StepVehicle(state, {c.steer, c.throttle, c.brake}, kDt, vehicle);
    const Eigen::Vector2d dir(std::cos(state.pose.theta()), std::sin(state.pose.theta()));
    for (double off : {0.0, 1.35, 2.7}) {
      out.min_clearance_m = std::min(out.min_clearance_m, clearance(state.pose.translation() + off * dir));
    }
    out.seconds = (k + 1) * kDt;
    still = state.speed_m_s < 0.01 && progress->remaining_m < 2.0 ? still + 1 : 0;
    if (still >= 20) {  // standing at the goal for 2 s
      out.stopped = true;
      break;
    }
  }
  out.final_state = state;
  return out;
}

TEST(PlannerClosedLoop, DrivesACurvedRoadAndStopsAtTheGoal) {
  const Fixture f = CurvedTown();
  ASSERT_TRUE(f.map);
  auto planner = RoutePlanner::Create(f.map);
  ASSERT_TRUE(planner.ok());
  const geo::Pose2 start(testing::FixtureToMap(*f.map, f.osm, 5, 0.5), 0.05);
  auto route = planner->PlanRoute(start, testing::FixtureToMap(*f.map, f.osm, 86.5, 105));
  ASSERT_TRUE(route.ok()) << route.status();
  ASSERT_GT(route->length_m, 160.0);
  const DriveResult r = Drive(*route, start, RoadClearance(f.map->graph()), 60.0);
  EXPECT_TRUE(r.stopped) << "still driving after " << r.seconds << " s";
  EXPECT_LT((r.final_state.pose.translation() - route->goal_on_road).norm(), 1.0);
  EXPECT_LT(r.final_state.speed_m_s, 0.01);
  EXPECT_EQ(r.emergencies, 0);
  EXPECT_LT(r.max_cross_track_m, 1.0);
  EXPECT_GT(r.min_clearance_m, 0.6);  // the body's discs stayed well on the road
}

TEST(PlannerClosedLoop, SwervesAroundAnObstacleAndStillArrives) {
  const Fixture f = CurvedTown();
  ASSERT_TRUE(f.map);
  auto planner = RoutePlanner::Create(f.map);
  ASSERT_TRUE(planner.ok());
  const geo::Pose2 start(testing::FixtureToMap(*f.map, f.osm, 85.5, 40), M_PI / 2);
  auto route = planner->PlanRoute(start, testing::FixtureToMap(*f.map, f.osm, 85, 115));
  ASSERT_TRUE(route.ok()) << route.status();
  // A pole of radius 0.2 m just right of the centerline, 30 m ahead.
  const Eigen::Vector2d pole = testing::FixtureToMap(*f.map, f.osm, 85.3, 70);
  const ClearanceFn road = RoadClearance(f.map->graph());
  const ClearanceFn clearance = [&](const Eigen::Vector2d& p) { return std::min(road(p), (p - pole).norm() - 0.2); };
  const DriveResult r = Drive(*route, start, clearance, 40.0);
  EXPECT_TRUE(r.stopped);
  EXPECT_LT((r.final_state.pose.translation() - route->goal_on_road).norm(), 1.0);
  EXPECT_EQ(r.emergencies, 0);
  EXPECT_GT(r.min_clearance_m, 0.6);    // the body's discs kept clear of the pole and the road edge
  EXPECT_GT(r.max_cross_track_m, 0.8);  // it did leave the centerline to get by
}

TEST(PlannerClosedLoop, TurnsAtAnIntersection) {
  const Fixture f = CurvedTown();
  ASSERT_TRUE(f.map);
  auto planner = RoutePlanner::Create(f.map);
  ASSERT_TRUE(planner.ok());
  // South down the north road, then a 90° left turn onto the side road east.
  const geo::Pose2 start(testing::FixtureToMap(*f.map, f.osm, 85, 85), -M_PI / 2);
  auto route = planner->PlanRoute(start, testing::FixtureToMap(*f.map, f.osm, 130, 25));
  ASSERT_TRUE(route.ok()) << route.status();
  ASSERT_EQ(route->edges.size(), 2u);
  const DriveResult r = Drive(*route, start, RoadClearance(f.map->graph()), 40.0);
  EXPECT_TRUE(r.stopped);
  EXPECT_LT((r.final_state.pose.translation() - route->goal_on_road).norm(), 1.0);
  EXPECT_EQ(r.emergencies, 0);
  EXPECT_GT(r.min_clearance_m, 0.6);
  // Heading along the side road at the end.
  const Eigen::Vector2d last = route->polyline.back() - route->polyline[route->polyline.size() - 2];
  EXPECT_NEAR(geo::WrapAngle(r.final_state.pose.theta() - std::atan2(last.y(), last.x())), 0.0, 0.1);
}

}  // namespace
}  // namespace altpilot::planner
