// The simulator over real gRPC on loopback: Reset on a generated town, lockstep Steps, truth, and
// the statuses bad requests get.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "altpilot/v1/sim.grpc.pb.h"
#include "common/lidar/scan_codec.h"
#include "common/rpc/client.h"
#include "services/map/road_map.h"
#include "services/map/testing/osm_fixtures.h"
#include "services/map/town_generator.h"
#include "services/sim/server/sim_server.h"

namespace altpilot {
namespace {

using std::chrono::milliseconds;

class SimServiceTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    town_ = new std::string(map::testing::TempPath("sim_town.osm"));
    map::TownOptions o;
    o.seed = 4;
    o.size_m = 400;
    ASSERT_TRUE(map::WriteTown(o, *town_).ok());
    auto m = map::RoadMap::Load(*town_);
    ASSERT_TRUE(m.ok());
    start_ = new geo::Pose2((*m)->SamplePoses(1, 9, false)[0]);
    // Put the start on the centerline, heading along the road.
    auto rp = (*m)->index().Nearest(start_->translation());
    *start_ = geo::Pose2(rp->point, (*m)->graph().edges[rp->edge].forward ? rp->heading : rp->heading + M_PI);
  }
  static void TearDownTestSuite() {
    std::remove(town_->c_str());
    delete town_;
    delete start_;
  }
  void SetUp() override {
    rpc::ServerOptions o;
    o.address = "127.0.0.1:0";
    o.metrics_address = "";
    auto s = sim::server::SimServer::Start(o);
    ASSERT_TRUE(s.ok()) << s.status();
    server_ = std::move(*s);
    stub_ = v1::SimService::NewStub(rpc::MakeChannel(server_->address()));
  }

  v1::ResetRequest Scenario() const {
    v1::ResetRequest r;
    r.set_map_path(*town_);
    r.mutable_start_pose()->set_x(start_->x());
    r.mutable_start_pose()->set_y(start_->y());
    r.mutable_start_pose()->set_theta(start_->theta());
    r.set_seed(3);
    return r;
  }
  grpc::Status Reset(const v1::ResetRequest& r, v1::ResetResponse* out) {
    auto ctx = rpc::MakeClientContext(milliseconds(30000));
    return stub_->Reset(ctx.get(), r, out);
  }
  grpc::Status Step(double throttle, double steer, double dt, v1::SensorFrame* out) {
    v1::StepRequest req;
    req.mutable_command()->set_throttle(throttle);
    req.mutable_command()->set_steer(steer);
    req.set_dt_s(dt);
    auto ctx = rpc::MakeClientContext(milliseconds(10000));
    return stub_->Step(ctx.get(), req, out);
  }

  static std::string* town_;
  static geo::Pose2* start_;
  std::unique_ptr<sim::server::SimServer> server_;
  std::unique_ptr<v1::SimService::Stub> stub_;
};

std::string* SimServiceTest::town_ = nullptr;
geo::Pose2* SimServiceTest::start_ = nullptr;

TEST_F(SimServiceTest, ResetStepAndTruth) {
  v1::ResetResponse reset;
  ASSERT_TRUE(Reset(Scenario(), &reset).ok());
  EXPECT_GT(reset.landmark_objects(), 10u);
  EXPECT_GT(reset.distractor_objects(), 10u);  // parked cars, poles, trees
  // The map has half of the world's landmark-kind objects (OSM is incomplete).
  ASSERT_EQ(reset.world_landmarks_size(), static_cast<int>(reset.landmark_objects()));
  int mapped = 0;
  for (const auto& l : reset.world_landmarks()) mapped += l.mapped();
  EXPECT_EQ(mapped, static_cast<int>(std::lround(0.5 * reset.landmark_objects())));
  EXPECT_EQ(reset.given_landmarks_size(), mapped);
  EXPECT_DOUBLE_EQ(reset.corruption_scale(), 1.0);

  v1::SensorFrame frame;
  for (int i = 0; i < 20; ++i) ASSERT_TRUE(Step(0.4, 0.0, 0.1, &frame).ok());
  EXPECT_EQ(frame.sequence(), 19u);
  EXPECT_NEAR(frame.time_s(), 2.0, 1e-9);
  // The scan arrives packed (common/lidar/scan_codec.h) and unpacks to parallel arrays.
  EXPECT_EQ(frame.lidar().x_size(), 0);
  EXPECT_GT(frame.lidar().points_q_zstd().size(), 0u);
  v1::LidarScan scan;
  ASSERT_TRUE(lidar::UnpackScan(frame.lidar(), 1 << 20, "lidar", &scan).ok());
  EXPECT_GT(scan.x_size(), 10000);
  EXPECT_EQ(scan.x_size(), scan.ring_size());
  EXPECT_EQ(scan.channels(), 16u);
  std::printf("scan: %d points, %zu bytes packed\n", scan.x_size(), frame.lidar().ByteSizeLong());
  const auto& cam = frame.camera();
  const auto& fi = cam.features();
  EXPECT_GT(fi.dimension(), 0u);
  EXPECT_EQ(fi.grid_width(), (cam.intrinsics().width() + fi.patch_px() - 1) / fi.patch_px());
  EXPECT_EQ(fi.data().size(), static_cast<size_t>(fi.grid_width()) * fi.grid_height() * fi.dimension());
  EXPECT_GT(frame.odometry_delta().x(), 0.0);  // moving forward
  EXPECT_GT(frame.speed_m_s(), 0.5);

  v1::Truth truth;
  auto ctx = rpc::MakeClientContext(milliseconds(5000));
  ASSERT_TRUE(stub_->GetTruth(ctx.get(), v1::GetTruthRequest(), &truth).ok());
  EXPECT_GT(truth.distance_m(), 1.0);
  EXPECT_EQ(truth.point_class_size(), scan.x_size());
  // Most of the returns near a car on a road are road.
  int road = 0;
  for (uint32_t c : truth.point_class()) road += c == 1;
  EXPECT_GT(road, truth.point_class_size() / 10);
}

TEST_F(SimServiceTest, CorruptionScalesTheGivenMap) {
  v1::ResetRequest r = Scenario();
  r.mutable_corruption()->set_scale_pct(10);
  r.mutable_corruption()->set_false_negative_pct(50);
  r.mutable_corruption()->set_oracle_map(true);  // the old map: every object, scaled alone
  *r.add_points() = v1::Point2();
  r.mutable_points(0)->set_x(start_->x());
  r.mutable_points(0)->set_y(start_->y());
  v1::ResetResponse reset;
  ASSERT_TRUE(Reset(r, &reset).ok());
  ASSERT_EQ(reset.points_given_size(), 1);
  EXPECT_NEAR(reset.points_given(0).x(), reset.start_pose_given().x(), 1e-9);
  EXPECT_NEAR(reset.points_given(0).y(), reset.start_pose_given().y(), 1e-9);
  EXPECT_DOUBLE_EQ(reset.corruption_scale(), 1.1);
  EXPECT_EQ(reset.given_landmarks_size(),
            static_cast<int>(reset.landmark_objects()) - static_cast<int>(std::lround(0.5 * reset.landmark_objects())));
  v1::Truth truth;
  auto ctx = rpc::MakeClientContext(milliseconds(5000));
  ASSERT_TRUE(stub_->GetTruth(ctx.get(), v1::GetTruthRequest(), &truth).ok());
  // Up to the millimeters by which the given map's own origin (its lat/lon box center) differs.
  const double cx = reset.corruption_center().x(), cy = reset.corruption_center().y();
  EXPECT_NEAR(truth.pose_given().x(), cx + 1.1 * (truth.pose().x() - cx), 5e-3);
  EXPECT_NEAR(truth.pose_given().y(), cy + 1.1 * (truth.pose().y() - cy), 5e-3);
  EXPECT_NEAR(reset.start_pose_given().x(), truth.pose_given().x(), 1e-9);
  EXPECT_NEAR(reset.start_pose_given().theta(), reset.start_pose().theta(), 1e-12);
}

TEST_F(SimServiceTest, BadRequestsGetClearStatuses) {
  v1::SensorFrame frame;
  EXPECT_EQ(Step(0.1, 0, 0.1, &frame).error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  v1::ResetResponse reset;
  v1::ResetRequest r = Scenario();
  r.set_map_path("/nonexistent/town.osm");
  EXPECT_EQ(Reset(r, &reset).error_code(), grpc::StatusCode::NOT_FOUND);
  r = Scenario();
  r.mutable_start_pose()->set_x(start_->x() + 5000);
  auto st = Reset(r, &reset);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(st.error_message().find("off the road"), std::string::npos) << st.error_message();
  r = Scenario();
  r.mutable_corruption()->set_false_positive_pct(150);
  EXPECT_EQ(Reset(r, &reset).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  r = Scenario();
  r.mutable_corruption()->set_map_coverage(1.5);
  st = Reset(r, &reset);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(st.error_message().find("map_coverage"), std::string::npos) << st.error_message();
  r = Scenario();
  r.mutable_world()->set_parked_car_share(-0.1);
  EXPECT_EQ(Reset(r, &reset).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  r = Scenario();
  r.mutable_odometry()->set_failure_rate_per_km(-1);
  EXPECT_EQ(Reset(r, &reset).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  r = Scenario();
  r.mutable_start_pose()->set_theta(std::nan(""));
  EXPECT_EQ(Reset(r, &reset).error_code(), grpc::StatusCode::INVALID_ARGUMENT);

  ASSERT_TRUE(Reset(Scenario(), &reset).ok());
  EXPECT_EQ(Step(std::nan(""), 0, 0.1, &frame).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(Step(0.1, 0, -0.1, &frame).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(Step(2.0, 0, 0.1, &frame).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_TRUE(Step(0.1, 0, 0.1, &frame).ok());
}

}  // namespace
}  // namespace altpilot
