// Progress along a route: projection, continuity where the route overlaps itself, waypoints.
#include "services/planner/route_window.h"

#include <cmath>

#include <gtest/gtest.h>

#include "services/planner/internal/polyline.h"
#include "services/planner/testing/planner_fixtures.h"

namespace altpilot::planner {
namespace {

Route StraightRoute(double length) {
  Route r;
  r.polyline = internal::Densify({{0, 0}, {length, 0}}, 1.0);
  r.stations = internal::ArcLengths(r.polyline);
  r.length_m = length;
  return r;
}

TEST(PlannerRouteWindow, ProjectsStationCrossTrackAndRemaining) {
  auto tracker = RouteTracker::Create(StraightRoute(100));
  ASSERT_TRUE(tracker.ok());
  auto p = tracker->Update(geo::Pose2(12.5, 0.8, 0.1));
  ASSERT_TRUE(p.ok());
  EXPECT_NEAR(p->station_m, 12.5, 1e-9);
  EXPECT_NEAR(p->cross_track_m, 0.8, 1e-9);  // left of the route
  EXPECT_NEAR(p->remaining_m, 87.5, 1e-9);
  EXPECT_NEAR(p->heading_error_rad, 0.1, 1e-9);
  p = tracker->Update(geo::Pose2(20, -1.5, -0.2));
  ASSERT_TRUE(p.ok());
  EXPECT_NEAR(p->cross_track_m, -1.5, 1e-9);
  EXPECT_NEAR(tracker->station(), 20.0, 1e-9);
}

TEST(PlannerRouteWindow, OverlappingRouteKeepsContinuity) {
  // Out to a dead end at x = 100 and back to x = 10: every point is passed twice.
  auto planner = RoutePlanner::FromGraph(testing::MakeGraph({{0, 0}, {100, 0}}, {{0, 1}}));
  ASSERT_TRUE(planner.ok());
  auto route = planner->PlanRoute(geo::Pose2(20, 0, 0), {10, 0});
  ASSERT_TRUE(route.ok()) << route.status();
  ASSERT_NEAR(route->length_m, 170.0, 1e-9);
  auto tracker = RouteTracker::Create(*route);
  ASSERT_TRUE(tracker.ok());
  double last = 0.0;
  // Drive out (slightly left of the road), then back (slightly right of the way back).
  for (double x = 20; x <= 100; x += 2) {
    auto p = tracker->Update(geo::Pose2(x, 0.3, 0.0));
    ASSERT_TRUE(p.ok());
    EXPECT_NEAR(p->station_m, x - 20, 1e-6) << "outbound at x = " << x;
    EXPECT_GE(p->station_m, last - 1e-9);
    last = p->station_m;
  }
  for (double x = 98; x >= 10; x -= 2) {
    auto p = tracker->Update(geo::Pose2(x, 0.3, M_PI));
    ASSERT_TRUE(p.ok());
    EXPECT_NEAR(p->station_m, 80 + (100 - x), 1e-6) << "inbound at x = " << x;
    EXPECT_NEAR(p->cross_track_m, -0.3, 1e-6);  // y = +0.3 is right of a westbound route
    EXPECT_NEAR(p->remaining_m, x - 10, 1e-6);
  }
  // A fresh tracker at the same place starts on the outbound leg: the window is what decides.
  auto fresh = RouteTracker::Create(*route);
  ASSERT_TRUE(fresh.ok());
  EXPECT_NEAR(fresh->Update(geo::Pose2(30, 0.3, M_PI))->station_m, 10.0, 1e-6);
}

TEST(PlannerRouteWindow, WaypointsCoverTheWindowAndStopAtTheEnd) {
  auto tracker = RouteTracker::Create(StraightRoute(40), {.lookahead_m = 15, .waypoint_spacing_m = 1});
  ASSERT_TRUE(tracker.ok());
  auto w = tracker->Waypoints(10.25);
  ASSERT_EQ(w.size(), 16u);
  EXPECT_TRUE(w.front().isApprox(Eigen::Vector2d(10.25, 0)));
  EXPECT_TRUE(w.back().isApprox(Eigen::Vector2d(25.25, 0)));
  for (size_t i = 1; i < w.size(); ++i) EXPECT_NEAR((w[i] - w[i - 1]).norm(), 1.0, 1e-9);
  auto end = tracker->Waypoints(33.0, 15.0, 2.0);  // clamped at 40
  ASSERT_EQ(end.size(), 5u);                       // 33, 35, 37, 39, 40
  EXPECT_TRUE(end.back().isApprox(Eigen::Vector2d(40, 0)));
  EXPECT_EQ(tracker->Waypoints(500.0).size(), 1u);  // past the end: the end point only
  EXPECT_EQ(tracker->Waypoints(5.0, 10.0, 0.0).size(), 1u);
}

TEST(PlannerRouteWindow, BadInputIsRejectedAndStateKept) {
  EXPECT_TRUE(absl::IsInvalidArgument(RouteTracker::Create(Route{}).status()));
  EXPECT_TRUE(absl::IsInvalidArgument(RouteTracker::Create(StraightRoute(10), {.search_ahead_m = 0}).status()));
  EXPECT_TRUE(absl::IsInvalidArgument(RouteTracker::Create(StraightRoute(10), {.waypoint_spacing_m = NAN}).status()));
  auto tracker = RouteTracker::Create(StraightRoute(50));
  ASSERT_TRUE(tracker.ok());
  ASSERT_TRUE(tracker->Update(geo::Pose2(7, 0, 0)).ok());
  EXPECT_TRUE(absl::IsInvalidArgument(tracker->Update(geo::Pose2(NAN, 0, 0)).status()));
  EXPECT_NEAR(tracker->station(), 7.0, 1e-9);
}

}  // namespace
}  // namespace altpilot::planner
