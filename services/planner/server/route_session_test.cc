#include "services/planner/server/route_session.h"

#include <cmath>
#include <memory>
#include <utility>

#include <gtest/gtest.h>

#include "services/planner/controllers.h"
#include "services/planner/frenet_planner.h"
#include "services/planner/route_planner.h"
#include "services/planner/server/serialization.h"

namespace altpilot::planner::server {
namespace {

// A route from the map origin straight along +y (north), 60 m, a point every meter.
Route NorthRoute() {
  Route r;
  for (int i = 0; i <= 60; ++i) {
    r.polyline.emplace_back(0.0, i);
    r.stations.push_back(i);
  }
  r.length_m = 60;
  r.goal_on_road = r.polyline.back();
  return r;
}

// The vehicle-frame ESDF perception would give: `road(x, y)` meters to the road's edge (positive
// on the road), 50 m × 40 m at 0.2 m around the car.
template <typename F>
std::shared_ptr<const EsdfGrid> Esdf(F road) {
  auto g = std::make_shared<EsdfGrid>();
  g->x_min = -10, g->y_min = -20, g->resolution_m = 0.2;
  g->cols = 250, g->rows = 200;
  g->data.resize(static_cast<size_t>(g->rows) * g->cols);
  for (int r = 0; r < g->rows; ++r) {
    for (int c = 0; c < g->cols; ++c) {
      g->data[static_cast<size_t>(r) * g->cols + c] =
          static_cast<float>(road(g->x_min + (c + 0.5) * g->resolution_m, g->y_min + (r + 0.5) * g->resolution_m));
    }
  }
  return g;
}

// One tick of a car standing at the route's start facing east, 90° off the route, as after a stop
// with the estimate's heading wrong: no Frenet candidate can turn that sharply from a standstill.
v1::PlanResponse PlanOnce(std::shared_ptr<const EsdfGrid> esdf) {
  auto frenet = FrenetPlanner::Create(FrenetOptions{});
  EXPECT_TRUE(frenet.ok()) << frenet.status();
  const TrackingOptions tracking;
  auto session = RouteSession::Create("r", nullptr, NorthRoute(), RouteTrackerOptions{}, tracking.speed_pid);
  EXPECT_TRUE(session.ok()) << session.status();
  PlanTick tick;
  tick.pose = geo::Pose2(0.0, 0.0, 0.0);
  tick.dt_s = 0.1;
  tick.esdf = std::move(esdf);
  auto out = (*session)->Plan(tick, *frenet, tracking);
  EXPECT_TRUE(out.ok()) << out.status();
  return out.ok() ? *out : v1::PlanResponse{};
}

TEST(RouteSession, TheCenterlineCreepNeverDrivesOffTheRoadPerceptionSees) {
  // The perceived road runs straight ahead (east, 7 m wide): the route's centerline, drawn in the
  // frame of the wrong estimate, crosses its edge 3.5 m to the left. Braking, not creeping there.
  const v1::PlanResponse band = PlanOnce(Esdf([](double, double y) { return 3.5 - std::abs(y); }));
  EXPECT_TRUE(band.emergency_stop());
  EXPECT_FALSE(band.fallback());
  EXPECT_GT(band.command().brake(), 0.0);
  EXPECT_EQ(band.command().throttle(), 0.0);

  // An open square (road everywhere the grid sees): the same centerline is on the road, and the
  // car moves on (by a Frenet trajectory or the creep), it does not stand.
  const v1::PlanResponse square = PlanOnce(Esdf([](double, double) { return 20.0; }));
  EXPECT_FALSE(square.emergency_stop());
}

}  // namespace
}  // namespace altpilot::planner::server
