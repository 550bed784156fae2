// Perception over real gRPC on loopback: a simulated frame of a generated town in, the ESDF and
// landmark matches out, and the statuses bad frames get.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "altpilot/v1/perception.grpc.pb.h"
#include "common/grid/grid_codec.h"
#include "common/lidar/scan_codec.h"
#include "common/rpc/client.h"
#include "services/map/road_map.h"
#include "services/map/testing/osm_fixtures.h"
#include "services/map/town_generator.h"
#include "services/perception/server/perception_server.h"
#include "services/sim/server/serialization.h"
#include "services/sim/simulator.h"

namespace altpilot {
namespace {

using std::chrono::milliseconds;

class PerceptionServiceTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::string town = map::testing::TempPath("perception_town.osm");
    map::TownOptions o;
    o.seed = 6;
    o.size_m = 400;
    ASSERT_TRUE(map::WriteTown(o, town).ok());
    auto m = map::RoadMap::Load(town);
    ASSERT_TRUE(m.ok());
    auto pose = (*m)->SamplePoses(1, 2, false)[0];
    auto rp = (*m)->index().Nearest(pose.translation());
    sim::Scenario s;
    s.map_path = town;
    s.start = geo::Pose2(rp->point, rp->heading);
    s.seed = 5;
    auto simulator = sim::Simulator::Create(s);
    ASSERT_TRUE(simulator.ok()) << simulator.status();
    frame_ = new v1::SensorFrame(sim::server::ToProto((*simulator)->Sense(), s));
    std::remove(town.c_str());
  }
  static void TearDownTestSuite() { delete frame_; }

  void SetUp() override {
    perception::server::PerceptionServerConfig c;
    c.server.address = "127.0.0.1:0";
    c.server.metrics_address = "";
    c.perception.max_points = 100000;
    auto s = perception::server::PerceptionServer::Start(c);
    ASSERT_TRUE(s.ok()) << s.status();
    server_ = std::move(*s);
    stub_ = v1::PerceptionService::NewStub(rpc::MakeChannel(server_->address()));
  }

  grpc::Status Process(const v1::ProcessRequest& req, v1::PerceptionResult* out) {
    auto ctx = rpc::MakeClientContext(milliseconds(20000));
    return stub_->Process(ctx.get(), req, out);
  }

  static v1::SensorFrame* frame_;
  std::unique_ptr<perception::server::PerceptionServer> server_;
  std::unique_ptr<v1::PerceptionService::Stub> stub_;
};

v1::SensorFrame* PerceptionServiceTest::frame_ = nullptr;

TEST_F(PerceptionServiceTest, ProcessGivesEsdfAndMatches) {
  v1::ProcessRequest req;
  *req.mutable_frame() = *frame_;
  req.add_landmarks()->set_tag("street lamp");
  auto* q = req.add_landmarks();
  q->set_id("absent");
  q->set_tag("fountain");
  v1::PerceptionResult res;
  ASSERT_TRUE(Process(req, &res).ok());
  // 30 m × 15 m at 0.1 m: columns along x, rows along y.
  EXPECT_EQ(res.esdf().cols(), 300u);
  EXPECT_EQ(res.esdf().rows(), 150u);
  // Sent quantized (1 cm steps, zstd): a small fraction of the 180 kB of float cells.
  EXPECT_EQ(res.esdf().data_size(), 0);
  EXPECT_DOUBLE_EQ(res.esdf().quantum_m(), 0.01);
  EXPECT_LT(res.esdf().cells_q16_zstd().size(), 300u * 150u);  // under a byte a cell
  const absl::StatusOr<std::vector<float>> cells = grid::Cells(res.esdf(), 1u << 24, "esdf");
  ASSERT_TRUE(cells.ok()) << cells.status();
  ASSERT_EQ(cells->size(), 300u * 150u);
  EXPECT_DOUBLE_EQ(res.esdf().origin().x(), -10.0);
  // The car stands on the road: the ESDF under the rear axle is positive.
  const int col = static_cast<int>((0.0 - res.esdf().origin().x()) / res.esdf().resolution_m());
  const int row = static_cast<int>((0.0 - res.esdf().origin().y()) / res.esdf().resolution_m());
  EXPECT_GT((*cells)[static_cast<size_t>(row) * res.esdf().cols() + col], 0.0f);
  EXPECT_GT(res.road_points(), 500u);
  EXPECT_GT(res.feature_points(), 500u);
  ASSERT_EQ(res.matches_size(), 2);
  EXPECT_EQ(res.matches(1).id(), "absent");
  for (const auto& m : res.matches()) {
    EXPECT_GE(m.similarity(), 0.0f);
    EXPECT_LE(m.similarity(), 1.0f);
  }
  EXPECT_FALSE(res.has_road_mask());
  // What a tick costs on the wire (reported in the README).
  std::printf("perception response: %zu bytes (ESDF %zu)\n", res.ByteSizeLong(), res.esdf().ByteSizeLong());
}

TEST_F(PerceptionServiceTest, ObstacleSamplesOnRequestWithinTheirRange) {
  v1::ProcessRequest req;
  *req.mutable_frame() = *frame_;
  v1::PerceptionResult res;
  ASSERT_TRUE(Process(req, &res).ok());
  EXPECT_EQ(res.obstacle_samples_xy_size(), 0) << "none unless asked";
  req.set_obstacle_range_m(12.0f);
  ASSERT_TRUE(Process(req, &res).ok());
  ASSERT_GT(res.obstacle_samples_xy_size(), 0) << "the town has buildings and objects within 12 m";
  ASSERT_EQ(res.obstacle_samples_xy_size() % 2, 0);
  for (int i = 0; i < res.obstacle_samples_xy_size(); i += 2) {
    // From the LiDAR (1.2 m ahead of the rear axle).
    EXPECT_LE(std::hypot(res.obstacle_samples_xy(i) - 1.2, res.obstacle_samples_xy(i + 1)), 12.0 + 1e-3);
  }
  for (float bad : {-1.0f, 31.0f, std::nanf("")}) {
    req.set_obstacle_range_m(bad);
    const grpc::Status st = Process(req, &res);
    EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << bad;
    EXPECT_NE(st.error_message().find("obstacle_range_m"), std::string::npos) << st.error_message();
  }
}

TEST_F(PerceptionServiceTest, BadFramesGetClearStatuses) {
  v1::PerceptionResult res;
  v1::ProcessRequest empty;
  auto st = Process(empty, &res);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(st.error_message().find("empty"), std::string::npos) << st.error_message();

  // The float form of the simulator's packed scan, for edits point by point.
  v1::SensorFrame floats = *frame_;
  ASSERT_TRUE(lidar::UnpackScan(frame_->lidar(), 1 << 20, "lidar", floats.mutable_lidar()).ok());
  v1::ProcessRequest as_floats;
  *as_floats.mutable_frame() = floats;
  EXPECT_TRUE(Process(as_floats, &res).ok()) << "the float form is read as well";

  v1::ProcessRequest corrupt;
  *corrupt.mutable_frame() = *frame_;
  corrupt.mutable_frame()->mutable_lidar()->mutable_points_q_zstd()->resize(100);
  st = Process(corrupt, &res);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(st.error_message().find("frame.lidar"), std::string::npos) << st.error_message();

  v1::ProcessRequest nan;
  *nan.mutable_frame() = floats;
  nan.mutable_frame()->mutable_lidar()->set_x(3, std::nanf(""));
  EXPECT_EQ(Process(nan, &res).error_code(), grpc::StatusCode::INVALID_ARGUMENT);

  v1::ProcessRequest ragged;
  *ragged.mutable_frame() = floats;
  ragged.mutable_frame()->mutable_lidar()->mutable_y()->RemoveLast();
  EXPECT_EQ(Process(ragged, &res).error_code(), grpc::StatusCode::INVALID_ARGUMENT);

  v1::ProcessRequest huge;
  *huge.mutable_frame() = floats;
  auto* l = huge.mutable_frame()->mutable_lidar();
  while (l->x_size() <= 100000) {
    l->add_x(1);
    l->add_y(1);
    l->add_z(0);
    l->add_ring(0);
    l->add_azimuth(0);
    l->add_intensity(0);
  }
  st = Process(huge, &res);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(st.error_message().find("limit"), std::string::npos) << st.error_message();

  v1::ProcessRequest dim;
  *dim.mutable_frame() = *frame_;
  auto* q = dim.add_landmarks();
  q->set_id("short");
  for (int i = 0; i < 7; ++i) q->add_feature(0.1f);
  st = Process(dim, &res);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(st.error_message().find("dimension"), std::string::npos) << st.error_message();

  v1::ProcessRequest features;
  *features.mutable_frame() = *frame_;
  features.mutable_frame()->mutable_camera()->mutable_features()->mutable_data()->resize(10);
  EXPECT_EQ(Process(features, &res).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
}

}  // namespace
}  // namespace altpilot
