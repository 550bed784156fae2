// Localization over real gRPC on loopback: sessions driven through the service give the same
// estimates as the library for the same frames and seed; landmarks come from a running map service
// and follow its change stream; bad requests get clear statuses.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <thread>

#include <gtest/gtest.h>

#include "altpilot/v1/localization.grpc.pb.h"
#include "altpilot/v1/map.grpc.pb.h"
#include "common/rpc/client.h"
#include "services/localization/localizer.h"
#include "services/localization/server/localization_server.h"
#include "services/localization/server/serialization.h"
#include "services/localization/testing/sim_drive.h"
#include "services/map/road_map.h"
#include "services/map/server/map_server.h"
#include "services/map/testing/osm_fixtures.h"
#include "services/map/town_generator.h"

namespace altpilot {
namespace {

using std::chrono::milliseconds;

class LocalizationServiceTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    town_ = new std::string(map::testing::TempPath("localization_service_town.osm"));
    map::TownOptions o;
    o.seed = 8;
    o.size_m = 400;
    ASSERT_TRUE(map::WriteTownOsm(o, *town_).ok());
  }
  static void TearDownTestSuite() {
    std::remove(town_->c_str());
    delete town_;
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
    StartLocalization(map_server_->address());
    map_rpc_ = v1::MapService::NewStub(rpc::MakeChannel(map_server_->address()));
  }

  void StartLocalization(const std::string& map_address) {
    localization::server::LocalizationServerConfig lc;
    lc.server.address = "127.0.0.1:0";
    lc.server.metrics_address = "";
    lc.source.map_service = map_address;
    lc.source.deadline = milliseconds(2000);
    auto l = localization::server::LocalizationServer::Start(lc);
    ASSERT_TRUE(l.ok()) << l.status();
    server_ = std::move(*l);
    rpc_ = v1::LocalizationService::NewStub(rpc::MakeChannel(server_->address()));
  }

  grpc::Status Initialize(const v1::InitializeRequest& req, v1::PoseEstimate* out) {
    auto ctx = rpc::MakeClientContext(milliseconds(30000));
    return rpc_->Initialize(ctx.get(), req, out);
  }
  grpc::Status Update(const v1::UpdateRequest& req, v1::PoseEstimate* out) {
    auto ctx = rpc::MakeClientContext(milliseconds(10000));
    return rpc_->Update(ctx.get(), req, out);
  }

  static v1::InitializeRequest AroundRequest(const geo::Pose2& pose, uint64_t seed) {
    v1::InitializeRequest req;
    auto* a = req.mutable_around();
    a->mutable_pose()->set_x(pose.x());
    a->mutable_pose()->set_y(pose.y());
    a->mutable_pose()->set_theta(pose.theta());
    for (double v : {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.01}) a->add_covariance(v);
    req.mutable_config()->mutable_filter()->set_seed(seed);
    req.mutable_config()->mutable_filter()->set_particles(1500);
    return req;
  }

  geo::Pose2 StartPose() const {
    auto m = map::RoadMap::Load(*town_);
    EXPECT_TRUE(m.ok());
    const auto rp = (*m)->index().Nearest({-60, -30});
    return geo::Pose2(rp->point, rp->heading);
  }

  static std::string* town_;
  std::unique_ptr<map::server::MapServer> map_server_;
  std::unique_ptr<localization::server::LocalizationServer> server_;
  std::unique_ptr<v1::LocalizationService::Stub> rpc_;
  std::unique_ptr<v1::MapService::Stub> map_rpc_;
};

std::string* LocalizationServiceTest::town_ = nullptr;

TEST_F(LocalizationServiceTest, SessionOverGrpcGivesTheLibrarysEstimates) {
  const geo::Pose2 start = StartPose();
  sim::Scenario sc;
  sc.map_path = *town_;
  sc.start = start;
  sc.seed = 4;
  auto drive = localization::testing::SimDrive::Create(sc);
  ASSERT_TRUE(drive.ok()) << drive.status();

  // The library, with the simulator's landmarks ...
  auto map = map::RoadMap::Load(*town_);
  ASSERT_TRUE(map.ok());
  localization::LocalizerOptions o;
  o.filter.particles = 1500;
  o.filter.seed = 9;
  auto lib = localization::Localizer::Create(o, *map);
  ASSERT_TRUE(lib.ok());
  ASSERT_TRUE((*lib)->SetLandmarks((*drive)->GivenLandmarks()).ok());
  ASSERT_TRUE((*lib)->InitializeAround(start, Eigen::Vector3d(1.0, 1.0, 0.01).asDiagonal()).ok());

  // ... and a session given the same landmarks.
  v1::InitializeRequest init = AroundRequest(start, 9);
  init.mutable_config()->set_use_given_landmarks(true);
  for (const auto& l : (*drive)->GivenLandmarks()) {
    auto* sl = init.mutable_config()->add_landmarks();
    sl->set_id(l.id);
    sl->mutable_position_map()->set_x(l.position.x());
    sl->mutable_position_map()->set_y(l.position.y());
    sl->set_tag(l.tag);
  }
  v1::PoseEstimate est;
  ASSERT_TRUE(Initialize(init, &est).ok());
  const std::string session = est.session_id();
  EXPECT_FALSE(session.empty());
  EXPECT_EQ(est.landmarks(), (*drive)->GivenLandmarks().size());

  double max_diff = 0;
  for (int t = 0; t < 25; ++t) {
    const auto queries = (*lib)->LandmarkQueries();
    ASSERT_EQ(static_cast<int>(queries.size()), est.landmark_queries_size()) << "tick " << t;
    for (size_t q = 0; q < queries.size(); ++q) EXPECT_EQ(queries[q].id, est.landmark_queries(q).id());
    auto tick = (*drive)->Step(queries, (*lib)->wanted_ground_samples());
    ASSERT_TRUE(tick.ok()) << tick.status();
    auto frame = localization::server::FromProto(tick->perception);
    ASSERT_TRUE(frame.ok());
    ASSERT_TRUE((*lib)->Update(tick->odometry, &*frame).ok());

    v1::UpdateRequest up;
    up.set_session_id(session);
    up.mutable_odometry_delta()->set_x(tick->odometry.x());
    up.mutable_odometry_delta()->set_y(tick->odometry.y());
    up.mutable_odometry_delta()->set_theta(tick->odometry.theta());
    *up.mutable_perception() = tick->perception;
    up.set_time_s(tick->truth.time_s);
    const grpc::Status st = Update(up, &est);
    ASSERT_TRUE(st.ok()) << st.error_message();
    const localization::Estimate e = (*lib)->estimate();
    max_diff =
        std::max({max_diff, std::abs(e.mean.x() - est.pose().pose().x()), std::abs(e.mean.y() - est.pose().pose().y()),
                  std::abs(e.mean.theta() - est.pose().pose().theta())});
    EXPECT_EQ(e.health == localization::Health::kLocalized, est.health() == v1::LOCALIZED);
    EXPECT_EQ(est.updates(), e.updates);
    EXPECT_EQ(est.standing(), (*lib)->standing());
    EXPECT_DOUBLE_EQ(est.time_s(), tick->truth.time_s);
  }
  std::printf("gRPC vs library: max |Δ| over 25 ticks = %g\n", max_diff);
  EXPECT_EQ(max_diff, 0.0) << "the service must run exactly the library's filter";
  EXPECT_LT(std::hypot(est.pose().pose().x() - (*drive)->simulator().truth().pose.x(),
                       est.pose().pose().y() - (*drive)->simulator().truth().pose.y()),
            3.0);
}

TEST_F(LocalizationServiceTest, LandmarksComeFromTheMapServiceAndFollowItsChanges) {
  v1::PoseEstimate est;
  ASSERT_TRUE(Initialize(AroundRequest(StartPose(), 1), &est).ok());
  v1::ListLandmarksResponse listed;
  auto ctx = rpc::MakeClientContext(milliseconds(5000));
  ASSERT_TRUE(map_rpc_->ListLandmarks(ctx.get(), v1::ListLandmarksRequest(), &listed).ok());
  ASSERT_GT(listed.landmarks_size(), 0) << "the town's landmarks were imported";
  EXPECT_EQ(est.landmarks(), static_cast<uint32_t>(listed.landmarks_size()));
  EXPECT_GT(est.landmark_revision(), 0u);
  EXPECT_GT(est.landmark_queries_size(), 0);

  v1::CreateLandmarkRequest create;
  create.mutable_position_map()->set_x(StartPose().x() + 12);
  create.mutable_position_map()->set_y(StartPose().y() + 4);
  create.set_tag("fountain");
  v1::Landmark created;
  ctx = rpc::MakeClientContext(milliseconds(5000));
  ASSERT_TRUE(map_rpc_->CreateLandmark(ctx.get(), create, &created).ok());

  v1::UpdateRequest up;
  up.set_session_id(est.session_id());
  up.mutable_odometry_delta()->set_x(0.5);
  bool seen = false;
  for (int i = 0; i < 50 && !seen; ++i) {
    ASSERT_TRUE(Update(up, &est).ok());
    seen = est.landmarks() == static_cast<uint32_t>(listed.landmarks_size()) + 1;
    if (!seen) std::this_thread::sleep_for(milliseconds(50));
  }
  EXPECT_TRUE(seen) << "a landmark created on the map service must reach the session";
  EXPECT_GE(est.landmark_revision(), created.revision());
  EXPECT_TRUE(est.motion_only()) << "an update without perception is motion only";
}

TEST_F(LocalizationServiceTest, WatchStreamsEstimatesUntilTheSessionCloses) {
  v1::PoseEstimate est;
  ASSERT_TRUE(Initialize(AroundRequest(StartPose(), 2), &est).ok());
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(20));
  v1::WatchRequest w;
  w.set_session_id(est.session_id());
  auto reader = rpc_->Watch(&ctx, w);
  v1::PoseEstimate got;
  ASSERT_TRUE(reader->Read(&got));  // the current estimate first
  EXPECT_EQ(got.updates(), 0u);
  v1::UpdateRequest up;
  up.set_session_id(est.session_id());
  up.mutable_odometry_delta()->set_x(1.0);
  ASSERT_TRUE(Update(up, &est).ok());
  ASSERT_TRUE(reader->Read(&got));
  EXPECT_EQ(got.updates(), 1u);
  v1::CloseSessionRequest close;
  close.set_session_id(est.session_id());
  v1::CloseSessionResponse closed;
  auto cctx = rpc::MakeClientContext(milliseconds(5000));
  ASSERT_TRUE(rpc_->CloseSession(cctx.get(), close, &closed).ok());
  while (reader->Read(&got)) {
  }
  EXPECT_TRUE(reader->Finish().ok());
  EXPECT_EQ(Update(up, &est).error_code(), grpc::StatusCode::NOT_FOUND);
}

TEST_F(LocalizationServiceTest, BadRequestsGetClearStatuses) {
  v1::PoseEstimate est;
  v1::UpdateRequest up;
  up.set_session_id("no-such-session");
  grpc::Status st = Update(up, &est);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_NE(st.error_message().find("Initialize"), std::string::npos) << st.error_message();

  v1::InitializeRequest none;
  EXPECT_EQ(Initialize(none, &est).error_code(), grpc::StatusCode::INVALID_ARGUMENT);

  v1::InitializeRequest zero = AroundRequest(StartPose(), 1);
  zero.mutable_config()->mutable_filter()->set_particles(0);
  st = Initialize(zero, &est);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(st.error_message().find("particles"), std::string::npos) << st.error_message();
  zero.mutable_config()->mutable_filter()->set_particles(50000000);
  EXPECT_EQ(Initialize(zero, &est).error_code(), grpc::StatusCode::INVALID_ARGUMENT);

  // The model settings beyond the paper: accepted in range, refused naming the field out of it.
  v1::InitializeRequest model = AroundRequest(StartPose(), 1);
  model.mutable_config()->mutable_observation()->set_mixture_landmarks(false);
  model.mutable_config()->mutable_observation()->set_evidence_length_m(1.0);
  model.mutable_config()->mutable_filter()->set_recovery_global_after_m(0);
  model.mutable_config()->mutable_filter()->set_sequential_innovation(false);
  model.mutable_config()->mutable_observation()->set_esdf_likelihood(true);
  model.mutable_config()->mutable_observation()->set_esdf_effective_points(8);
  EXPECT_TRUE(Initialize(model, &est).ok());
  v1::InitializeRequest outlier = model;
  outlier.mutable_config()->mutable_observation()->set_esdf_outlier(1.5);
  st = Initialize(outlier, &est);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(st.error_message().find("esdf_outlier"), std::string::npos) << st.error_message();
  model.mutable_config()->mutable_filter()->set_sequential_innovation(true);
  model.mutable_config()->mutable_filter()->set_innovation_chance(0.5);  // above the precision (0.05)
  st = Initialize(model, &est);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(st.error_message().find("innovation_chance"), std::string::npos) << st.error_message();
  v1::InitializeRequest sigma = AroundRequest(StartPose(), 1);
  sigma.mutable_config()->mutable_observation()->set_landmark_sigma_m(std::nan(""));
  st = Initialize(sigma, &est);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(st.error_message().find("landmark_sigma_m"), std::string::npos) << st.error_message();

  // The global start's settings: a per-meter density out of range, a mode mass of 0.
  for (int bad = 0; bad < 2; ++bad) {
    v1::InitializeRequest global = AroundRequest(StartPose(), 1);
    if (bad == 0) global.mutable_config()->mutable_filter()->set_global_particles_per_m(5000);
    if (bad == 1) global.mutable_config()->mutable_filter()->set_confirm_mode_mass(0);
    st = Initialize(global, &est);
    EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << bad;
    EXPECT_NE(st.error_message().find(bad == 0 ? "global_particles_per_m" : "confirm_mode_mass"), std::string::npos)
        << st.error_message();
  }

  v1::InitializeRequest method = AroundRequest(StartPose(), 1);
  method.mutable_config()->set_method("teleport");
  EXPECT_EQ(Initialize(method, &est).error_code(), grpc::StatusCode::INVALID_ARGUMENT);

  v1::InitializeRequest dim = AroundRequest(StartPose(), 1);
  dim.mutable_config()->set_use_given_landmarks(true);
  auto* l = dim.mutable_config()->add_landmarks();
  l->set_id("x");
  l->set_tag("bench");
  for (int i = 0; i < 7; ++i) l->add_feature(0.1f);
  st = Initialize(dim, &est);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(st.error_message().find("dimension"), std::string::npos) << st.error_message();

  v1::InitializeRequest cov = AroundRequest(StartPose(), 1);
  cov.mutable_around()->mutable_covariance()->RemoveLast();
  EXPECT_EQ(Initialize(cov, &est).error_code(), grpc::StatusCode::INVALID_ARGUMENT);

  ASSERT_TRUE(Initialize(AroundRequest(StartPose(), 1), &est).ok());
  up.set_session_id(est.session_id());
  up.mutable_odometry_delta()->set_x(std::nan(""));
  st = Update(up, &est);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  up.mutable_odometry_delta()->set_x(1.0);
  up.mutable_perception()->add_road_samples_xy(1.0f);  // an x without its y
  EXPECT_EQ(Update(up, &est).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  up.mutable_perception()->clear_road_samples_xy();
  auto* esdf = up.mutable_perception()->mutable_esdf();
  esdf->set_rows(10);
  esdf->set_cols(10);
  esdf->set_resolution_m(0.1);  // 100 cells, no data
  EXPECT_EQ(Update(up, &est).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  up.clear_perception();
  up.set_wheel_speed_m_s(std::nan(""));
  st = Update(up, &est);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(st.error_message().find("wheel_speed_m_s"), std::string::npos) << st.error_message();
  up.set_wheel_speed_m_s(8.0);
  up.set_time_s(std::numeric_limits<double>::infinity());
  EXPECT_EQ(Update(up, &est).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  up.set_time_s(0.1);
  v1::PoseEstimate after;
  ASSERT_TRUE(Update(up, &after).ok()) << "refused updates leave the session usable";
  EXPECT_EQ(after.updates(), 1u);
}

TEST_F(LocalizationServiceTest, MapServiceDownIsUnavailable) {
  StartLocalization("127.0.0.1:1");  // nothing listens there
  v1::PoseEstimate est;
  const grpc::Status st = Initialize(AroundRequest(StartPose(), 1), &est);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::UNAVAILABLE) << st.error_message();
  EXPECT_NE(st.error_message().find("127.0.0.1:1"), std::string::npos) << st.error_message();
}

}  // namespace
}  // namespace altpilot
