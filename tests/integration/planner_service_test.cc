// The planner over real gRPC on loopback, its map from a running map service: routes on a
// generated town, clear statuses for bad requests, and a closed loop in which the simulator's
// kinematic bicycle drives on the commands of Plan until it stops at the goal.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "altpilot/v1/planner.grpc.pb.h"
#include "common/rpc/client.h"
#include "services/map/road_map.h"
#include "services/map/server/map_server.h"
#include "services/map/testing/osm_fixtures.h"
#include "services/map/town_generator.h"
#include "services/planner/server/planner_server.h"
#include "services/sim/vehicle_model.h"

namespace altpilot {
namespace {

using std::chrono::milliseconds;

constexpr double kDt = 0.1;

class PlannerServiceTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    town_ = new std::string(map::testing::TempPath("planner_service_town.osm"));
    map::TownOptions o;
    o.seed = 8;
    o.size_m = 400;
    ASSERT_TRUE(map::WriteTownOsm(o, *town_).ok());
    auto m = map::RoadMap::Load(*town_);
    ASSERT_TRUE(m.ok()) << m.status();
    map_ = new std::shared_ptr<const map::RoadMap>(*m);
  }
  static void TearDownTestSuite() {
    std::remove(town_->c_str());
    delete town_;
    delete map_;
  }

  void SetUp() override {
    map::server::MapServerConfig mc;
    mc.server.address = "127.0.0.1:0";
    mc.server.metrics_address = "";
    mc.osm_path = *town_;
    mc.store_path = ":memory:";
    auto m = map::server::MapServer::Start(mc);
    ASSERT_TRUE(m.ok()) << m.status();
    map_server_ = std::move(*m);
    StartPlanner(map_server_->address());
  }

  void StartPlanner(const std::string& map_address, planner::server::PlannerServiceLimits limits = {}) {
    server_.reset();
    planner::server::PlannerServerConfig pc;
    pc.server.address = "127.0.0.1:0";
    pc.server.metrics_address = "";
    pc.source.map_service = map_address;
    pc.source.deadline = milliseconds(2000);
    pc.limits = limits;
    auto p = planner::server::PlannerServer::Start(pc);
    ASSERT_TRUE(p.ok()) << p.status();
    server_ = std::move(*p);
    rpc_ = v1::PlannerService::NewStub(rpc::MakeChannel(server_->address()));
  }

  grpc::Status PlanRoute(const v1::PlanRouteRequest& req, v1::Route* out) {
    auto ctx = rpc::MakeClientContext(milliseconds(10000));
    return rpc_->PlanRoute(ctx.get(), req, out);
  }
  grpc::Status Plan(const v1::PlanRequest& req, v1::PlanResponse* out) {
    auto ctx = rpc::MakeClientContext(milliseconds(5000));
    return rpc_->Plan(ctx.get(), req, out);
  }
  grpc::Status DropRoute(const std::string& id) {
    auto ctx = rpc::MakeClientContext(milliseconds(5000));
    v1::DropRouteRequest req;
    req.set_route_id(id);
    v1::DropRouteResponse resp;
    return rpc_->DropRoute(ctx.get(), req, &resp);
  }

  // On the road in the south-west of the town, along its edge.
  static geo::Pose2 StartPose() {
    const auto rp = (*map_)->index().Nearest({-100, -100});
    return geo::Pose2(rp->point, rp->heading);
  }
  // 3 m beside a road in the north-east: a few hundred meters of driving from the start.
  static Eigen::Vector2d FarGoal() { return (*map_)->index().Nearest({110, 110})->point + Eigen::Vector2d(0, 3); }

  static v1::PlanRouteRequest RouteRequest(const geo::Pose2& start, const Eigen::Vector2d& goal) {
    v1::PlanRouteRequest req;
    req.mutable_start()->set_x(start.x());
    req.mutable_start()->set_y(start.y());
    req.mutable_start()->set_theta(start.theta());
    req.mutable_goal_xy()->set_x(goal.x());
    req.mutable_goal_xy()->set_y(goal.y());
    return req;
  }

  static v1::PlanRequest TickRequest(const std::string& route_id, const geo::Pose2& pose, double speed, double dt) {
    v1::PlanRequest req;
    req.set_route_id(route_id);
    req.mutable_pose()->mutable_pose()->set_x(pose.x());
    req.mutable_pose()->mutable_pose()->set_y(pose.y());
    req.mutable_pose()->mutable_pose()->set_theta(pose.theta());
    req.set_speed_m_s(speed);
    req.set_dt_s(dt);
    return req;
  }

  // A vehicle-frame ESDF with one value everywhere: 60 m × 40 m at 0.5 m, from 10 m behind the
  // rear axle, as perception's BEV grid (rows along y, columns along x).
  static v1::Grid2 UniformEsdf(float value) {
    v1::Grid2 g;
    g.mutable_origin()->set_x(-10.0);
    g.mutable_origin()->set_y(-20.0);
    g.set_resolution_m(0.5);
    g.set_rows(80);
    g.set_cols(120);
    for (int i = 0; i < 80 * 120; ++i) g.add_data(value);
    return g;
  }

  // The road part of perception's ESDF, from the map: half the nearest road's width minus the
  // distance to its centerline (−5 m beyond 8 m of any road), over 45 m × 30 m at 0.5 m from 5 m
  // behind the rear axle of `pose`.
  static v1::Grid2 RoadEsdf(const geo::Pose2& pose) {
    v1::Grid2 g;
    g.mutable_origin()->set_x(-5.0);
    g.mutable_origin()->set_y(-15.0);
    g.set_resolution_m(0.5);
    g.set_rows(60);
    g.set_cols(90);
    for (int r = 0; r < 60; ++r) {
      for (int c = 0; c < 90; ++c) {
        const Eigen::Vector2d cell_center(-5.0 + (c + 0.5) * 0.5, -15.0 + (r + 0.5) * 0.5);
        g.add_data(static_cast<float>(RoadClearance(pose * cell_center)));
      }
    }
    return g;
  }
  static double RoadClearance(const Eigen::Vector2d& p) {
    const auto nearest = (*map_)->index().Nearest(p, 8.0);
    return nearest ? 0.5 * (*map_)->graph().edges[nearest->edge].width_m - nearest->distance_m : -5.0;
  }

  std::string PlanFarRoute(v1::Route* route = nullptr) {
    v1::Route r;
    const grpc::Status st = PlanRoute(RouteRequest(StartPose(), FarGoal()), &r);
    EXPECT_TRUE(st.ok()) << st.error_message();
    if (route != nullptr) *route = r;
    return r.route_id();
  }

  static std::string* town_;
  static std::shared_ptr<const map::RoadMap>* map_;
  std::unique_ptr<map::server::MapServer> map_server_;
  std::unique_ptr<planner::server::PlannerServer> server_;
  std::unique_ptr<v1::PlannerService::Stub> rpc_;
};

std::string* PlannerServiceTest::town_ = nullptr;
std::shared_ptr<const map::RoadMap>* PlannerServiceTest::map_ = nullptr;

Eigen::Vector2d Xy(const v1::Point2& p) { return {p.x(), p.y()}; }

TEST_F(PlannerServiceTest, PlanRouteReturnsAPolylineAlongTheRoadToTheGoal) {
  const Eigen::Vector2d goal = FarGoal();
  v1::Route route;
  const std::string id = PlanFarRoute(&route);
  EXPECT_FALSE(id.empty());
  ASSERT_GE(route.polyline_size(), 2);
  double sum = 0, max_gap = 0;
  for (int i = 1; i < route.polyline_size(); ++i) {
    const double d = (Xy(route.polyline(i)) - Xy(route.polyline(i - 1))).norm();
    sum += d;
    max_gap = std::max(max_gap, d);
  }
  EXPECT_NEAR(route.length_m(), sum, 1e-6 * sum + 1e-3);
  EXPECT_GE(route.length_m(), 100.0);
  EXPECT_LE(max_gap, 1.0 + 1e-6);
  EXPECT_NEAR((Xy(route.goal_on_road()) - goal).norm(), route.goal_snap_m(), 1e-6);
  EXPECT_LT(route.goal_snap_m(), 5.0);  // the goal is 3 m beside a centerline
  EXPECT_LT((Xy(route.polyline(route.polyline_size() - 1)) - Xy(route.goal_on_road())).norm(), 1e-6);
  EXPECT_LT(route.start_snap_m(), 1e-6);  // the start is on a centerline
  EXPECT_GT(route.edges_size(), 1);
  EXPECT_EQ(route.edges_size(), route.edges_forward_size());

  v1::Route again;
  ASSERT_TRUE(PlanRoute(RouteRequest(StartPose(), goal), &again).ok());
  EXPECT_NE(again.route_id(), id);
  EXPECT_EQ(again.length_m(), route.length_m());
}

TEST_F(PlannerServiceTest, GoalLatLonIsProjectedWithTheMapsFrame) {
  v1::Route by_xy;
  PlanFarRoute(&by_xy);
  const geo::LatLon ll = (*map_)->projection().ToLatLon(FarGoal());
  v1::PlanRouteRequest req = RouteRequest(StartPose(), FarGoal());
  req.mutable_goal_latlon()->set_lat(ll.lat);
  req.mutable_goal_latlon()->set_lon(ll.lon);
  v1::Route by_latlon;
  const grpc::Status st = PlanRoute(req, &by_latlon);
  ASSERT_TRUE(st.ok()) << st.error_message();
  EXPECT_NEAR(by_latlon.length_m(), by_xy.length_m(), 0.01);
  EXPECT_LT((Xy(by_latlon.goal_on_road()) - Xy(by_xy.goal_on_road())).norm(), 0.01);
}

TEST_F(PlannerServiceTest, GoalFarFromTheRoadsIsInvalidArgument) {
  v1::Route route;
  const grpc::Status st = PlanRoute(RouteRequest(StartPose(), {700.0, 0.0}), &route);  // 500 m past the town's edge
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << st.error_message();
  v1::PlanRouteRequest no_goal = RouteRequest(StartPose(), FarGoal());
  no_goal.clear_goal_xy();
  EXPECT_EQ(PlanRoute(no_goal, &route).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
}

TEST_F(PlannerServiceTest, UnknownOrDroppedRouteIsNotFound) {
  v1::PlanResponse resp;
  grpc::Status st = Plan(TickRequest("no-such-route", StartPose(), 0.0, 0.0), &resp);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_NE(st.error_message().find("'no-such-route'"), std::string::npos) << st.error_message();
  EXPECT_NE(st.error_message().find("PlanRoute"), std::string::npos) << st.error_message();

  const std::string id = PlanFarRoute();
  ASSERT_TRUE(Plan(TickRequest(id, StartPose(), 0.0, 0.0), &resp).ok());
  EXPECT_TRUE(DropRoute(id).ok());
  EXPECT_EQ(Plan(TickRequest(id, StartPose(), 0.0, 0.1), &resp).error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(DropRoute(id).error_code(), grpc::StatusCode::NOT_FOUND);
}

TEST_F(PlannerServiceTest, NanPoseIsInvalidArgument) {
  const std::string id = PlanFarRoute();
  v1::PlanRequest req = TickRequest(id, StartPose(), 0.0, 0.0);
  req.mutable_pose()->mutable_pose()->set_x(std::numeric_limits<double>::quiet_NaN());
  v1::PlanResponse resp;
  const grpc::Status st = Plan(req, &resp);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(st.error_message().find("pose"), std::string::npos) << st.error_message();
}

TEST_F(PlannerServiceTest, InconsistentEsdfIsInvalidArgument) {
  const std::string id = PlanFarRoute();
  v1::PlanRequest req = TickRequest(id, StartPose(), 0.0, 0.0);
  *req.mutable_esdf() = UniformEsdf(3.0f);
  req.mutable_esdf()->set_rows(81);  // one row more than the data holds
  v1::PlanResponse resp;
  grpc::Status st = Plan(req, &resp);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(st.error_message().find("esdf"), std::string::npos) << st.error_message();
  *req.mutable_esdf() = UniformEsdf(3.0f);
  req.mutable_esdf()->set_resolution_m(0.0);
  st = Plan(req, &resp);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(st.error_message().find("esdf.resolution_m"), std::string::npos) << st.error_message();
}

TEST_F(PlannerServiceTest, EsdfWithoutRoadStopsTheCar) {
  const std::string id = PlanFarRoute();
  v1::PlanRequest req = TickRequest(id, StartPose(), 3.0, 0.0);
  *req.mutable_esdf() = UniformEsdf(-1.0f);  // everything around the car is off road
  v1::PlanResponse resp;
  const grpc::Status st = Plan(req, &resp);
  ASSERT_TRUE(st.ok()) << st.error_message();
  EXPECT_TRUE(resp.emergency_stop());
  EXPECT_GT(resp.candidates(), 0u);
  EXPECT_EQ(resp.rejected(), resp.candidates());
  ASSERT_EQ(resp.rejections().count("clearance"), 1u);
  EXPECT_GT(resp.rejections().at("clearance"), 0u);
  EXPECT_EQ(resp.command().brake(), 1.0);
  EXPECT_EQ(resp.command().throttle(), 0.0);
}

TEST_F(PlannerServiceTest, MapServiceDownIsUnavailable) {
  StartPlanner("127.0.0.1:1");  // nothing listens there
  v1::Route route;
  const grpc::Status st = PlanRoute(RouteRequest(StartPose(), FarGoal()), &route);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::UNAVAILABLE) << st.error_message();
  EXPECT_NE(st.error_message().find("127.0.0.1:1"), std::string::npos) << st.error_message();
}

TEST_F(PlannerServiceTest, FullRouteTableDropsTheOldestIdleRouteOrRefuses) {
  planner::server::PlannerServiceLimits limits;
  limits.max_routes = 2;
  StartPlanner(map_server_->address(), limits);
  const std::string first = PlanFarRoute(), second = PlanFarRoute();
  EXPECT_NE(first, second);
  v1::Route route;
  EXPECT_EQ(PlanRoute(RouteRequest(StartPose(), FarGoal()), &route).error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);

  limits.idle_timeout = std::chrono::seconds(0);  // every route counts as idle
  StartPlanner(map_server_->address(), limits);
  const std::string a = PlanFarRoute(), b = PlanFarRoute();
  v1::PlanResponse resp;
  ASSERT_TRUE(Plan(TickRequest(a, StartPose(), 0.0, 0.0), &resp).ok());  // b is now the least recently used
  const std::string c = PlanFarRoute();
  EXPECT_FALSE(c.empty());
  EXPECT_TRUE(Plan(TickRequest(a, StartPose(), 0.0, 0.1), &resp).ok());
  EXPECT_EQ(Plan(TickRequest(b, StartPose(), 0.0, 0.0), &resp).error_code(), grpc::StatusCode::NOT_FOUND);
}

// The closed loop over gRPC: Plan's command drives the kinematic bicycle (pose known exactly) with
// the road's ESDF, from the route's start to a stop at its end.
TEST_F(PlannerServiceTest, ClosedLoopOverGrpcStopsAtTheGoal) {
  v1::Route route;
  const std::string id = PlanFarRoute(&route);
  ASSERT_GE(route.length_m(), 150.0);
  const Eigen::Vector2d p0 = Xy(route.polyline(0)), p1 = Xy(route.polyline(1));
  sim::VehicleState state{geo::Pose2(p0, std::atan2(p1.y() - p0.y(), p1.x() - p0.x())), 0.0, 0.0};
  const sim::VehicleOptions vehicle;

  std::vector<double> plan_ms, round_trip_ms;
  int emergencies = 0, still = 0;
  double max_cross_track = 0, min_clearance = std::numeric_limits<double>::infinity(), remaining = route.length_m();
  for (int k = 0; k < 900 && still < 10; ++k) {
    v1::PlanRequest req = TickRequest(id, state.pose, state.speed_m_s, k == 0 ? 0.0 : kDt);
    *req.mutable_esdf() = RoadEsdf(state.pose);
    v1::PlanResponse resp;
    const auto sent = std::chrono::steady_clock::now();
    const grpc::Status st = Plan(req, &resp);
    round_trip_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - sent).count());
    ASSERT_TRUE(st.ok()) << "tick " << k << ": " << st.error_message();
    if (k == 0) {
      EXPECT_GT(resp.trajectory_size(), 1);
      EXPECT_EQ(resp.waypoints_size(), 16);  // 15 m every 1 m, both ends included
      EXPECT_LT((Xy(resp.waypoints(0)) - p0).norm(), 0.5);
      EXPECT_GT(resp.candidates(), 0u);
    }
    plan_ms.push_back(resp.plan_ms());
    emergencies += resp.emergency_stop();
    max_cross_track = std::max(max_cross_track, std::abs(resp.cross_track_m()));
    remaining = resp.remaining_m();
    const v1::ControlCommand& c = resp.command();
    state = sim::StepVehicle(state, {c.steer(), c.throttle(), c.brake()}, kDt, vehicle);
    const Eigen::Vector2d heading(std::cos(state.pose.theta()), std::sin(state.pose.theta()));
    for (double ahead : {0.0, 1.35, 2.7}) {  // the planner's body discs
      min_clearance = std::min(min_clearance, RoadClearance(state.pose.translation() + ahead * heading));
    }
    still = remaining < 1.0 && state.speed_m_s < 0.2 ? still + 1 : 0;
  }
  EXPECT_EQ(still, 10) << "still driving, " << remaining << " m from the end";
  EXPECT_LT(remaining, 1.0);
  EXPECT_LT(state.speed_m_s, 0.2);
  EXPECT_LT((state.pose.translation() - Xy(route.goal_on_road())).norm(), 1.5);
  EXPECT_LT(max_cross_track, 1.5);
  EXPECT_GT(min_clearance, 0.6);  // the body stayed on the road

  std::sort(plan_ms.begin(), plan_ms.end());
  std::sort(round_trip_ms.begin(), round_trip_ms.end());
  // Emergency stops are reported, not asserted: the Frenet planner can find no feasible candidate
  // when it enters a sharp town corner fast and off-centre, then brakes and recovers (a property of
  // the planning library, which this adapter passes on unchanged).
  std::printf(
      "closed loop: %zu ticks, %.1f m, %d emergency-stop ticks, max |cross-track| %.2f m, min clearance %.2f m, "
      "plan_ms median %.2f (max %.2f), Plan round trip median %.2f ms\n",
      plan_ms.size(), route.length_m(), emergencies, max_cross_track, min_clearance, plan_ms[plan_ms.size() / 2],
      plan_ms.back(), round_trip_ms[round_trip_ms.size() / 2]);
}

}  // namespace
}  // namespace altpilot
