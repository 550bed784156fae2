// The map service over real gRPC on loopback: a server on port 0 in this process, a fixture map
// written by the test, the generated stub as the client.
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>

#include <grpcpp/generic/generic_stub.h>
#include <gtest/gtest.h>

#include "altpilot/v1/map.grpc.pb.h"
#include "common/rpc/client.h"
#include "services/map/server/map_server.h"
#include "services/map/testing/osm_fixtures.h"
#include "tests/integration/grpc_probe.h"

namespace altpilot {
namespace {

using map::testing::OsmFixture;
using std::chrono::milliseconds;

std::string WriteFixture() {
  OsmFixture f;
  const int64_t c = f.Node(0, 0);
  f.Way({f.Node(-150, 0), f.Node(-75, 2), c, f.Node(75, -2), f.Node(150, 0)}, {{"highway", "secondary"}, {"name", "Main"}});
  f.Way({f.Node(0, -150), c, f.Node(0, 150)}, {{"highway", "residential"}, {"oneway", "yes"}, {"lanes", "1"}});
  f.Node(20, 8, {{"amenity", "bench"}});
  f.Node(-30, -8, {{"amenity", "atm"}});
  f.Node(5, 5, {{"highway", "traffic_signals"}});
  f.Node(60, 8, {{"amenity", "fountain"}});
  const std::string path = map::testing::TempPath("service_fixture.osm");
  EXPECT_TRUE(f.Write(path).ok());
  return path;
}

class MapServiceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    osm_ = WriteFixture();
    map::server::MapServerConfig config;
    config.server.address = "127.0.0.1:0";
    config.server.metrics_address = "127.0.0.1:0";
    config.server.max_message_bytes = 1 << 20;
    config.store_path = ":memory:";
    config.encoder.kind = "wordnet";
    auto server = map::server::MapServer::Start(config);
    ASSERT_TRUE(server.ok()) << server.status();
    server_ = std::move(*server);
    channel_ = rpc::MakeChannel(server_->address());
    stub_ = v1::MapService::NewStub(channel_);
  }
  void TearDown() override { std::remove(osm_.c_str()); }

  grpc::Status Load(const std::string& path, v1::MapInfo* info = nullptr) {
    v1::LoadMapRequest req;
    req.set_path(path);
    req.set_import_landmarks(true);
    v1::MapInfo resp;
    auto ctx = rpc::MakeClientContext(milliseconds(10000));
    auto st = stub_->LoadMap(ctx.get(), req, &resp);
    if (info) *info = resp;
    return st;
  }
  grpc::Status Create(const std::string& tag, double lat, double lon, v1::Landmark* out) {
    v1::CreateLandmarkRequest req;
    req.set_tag(tag);
    req.mutable_position()->set_lat(lat);
    req.mutable_position()->set_lon(lon);
    auto ctx = rpc::MakeClientContext(milliseconds(5000));
    return stub_->CreateLandmark(ctx.get(), req, out);
  }

  std::string osm_;
  std::unique_ptr<map::server::MapServer> server_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::MapService::Stub> stub_;
};

TEST_F(MapServiceTest, LoadAndQueryTheRoadNetwork) {
  v1::MapInfo info;
  ASSERT_TRUE(Load(osm_, &info).ok());
  EXPECT_EQ(info.ways(), 2u);
  EXPECT_EQ(info.intersections(), 1u);
  EXPECT_EQ(info.osm_landmarks(), 4u);
  EXPECT_NEAR(info.road_km(), 0.6, 0.01);
  EXPECT_EQ(info.frame().utm_zone(), 33);

  v1::NearestRoadPointRequest nreq;
  nreq.mutable_position()->set_x(40);
  nreq.mutable_position()->set_y(5);
  v1::RoadPoint rp;
  auto ctx = rpc::MakeClientContext(milliseconds(2000));
  ASSERT_TRUE(stub_->NearestRoadPoint(ctx.get(), nreq, &rp).ok());
  EXPECT_LT(rp.distance_m(), 8.0);
  EXPECT_GT(rp.width_m(), 0);

  v1::ClosestRoadPointsRequest creq;
  creq.mutable_pose()->set_x(0);
  creq.set_count(25);
  v1::ClosestRoadPointsResponse cresp;
  ctx = rpc::MakeClientContext(milliseconds(2000));
  ASSERT_TRUE(stub_->ClosestRoadPoints(ctx.get(), creq, &cresp).ok());
  EXPECT_EQ(cresp.points_size(), 25);

  v1::NearestIntersectionRequest ireq;
  ireq.mutable_position()->set_x(30);
  v1::Intersection inter;
  ctx = rpc::MakeClientContext(milliseconds(2000));
  ASSERT_TRUE(stub_->NearestIntersection(ctx.get(), ireq, &inter).ok());
  EXPECT_EQ(inter.degree(), 4u);
  EXPECT_GT(inter.distance_m(), 20);
  EXPECT_LT(inter.distance_m(), 45);

  v1::SampleRoadPosesRequest sreq;
  sreq.set_count(100);
  sreq.set_seed(3);
  v1::SampleRoadPosesResponse sresp;
  ctx = rpc::MakeClientContext(milliseconds(2000));
  ASSERT_TRUE(stub_->SampleRoadPoses(ctx.get(), sreq, &sresp).ok());
  EXPECT_EQ(sresp.poses_size(), 100);

  v1::GetRoadsRequest rreq;
  v1::RoadNetwork net;
  ctx = rpc::MakeClientContext(milliseconds(2000));
  ASSERT_TRUE(stub_->GetRoads(ctx.get(), rreq, &net).ok());
  EXPECT_EQ(net.edges_size(), 4);
}

TEST_F(MapServiceTest, LandmarkCrudSearchAndWatch) {
  ASSERT_TRUE(Load(osm_).ok());
  // A watcher from revision 0 sees the OSM import, then live changes.
  grpc::ClientContext watch_ctx;
  watch_ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(20));
  v1::WatchLandmarksRequest wreq;
  auto reader = stub_->WatchLandmarks(&watch_ctx, wreq);

  v1::Landmark lm;
  ASSERT_TRUE(Create("park bench", 48.2001, 16.3701, &lm).ok());
  EXPECT_FALSE(lm.id().empty());
  EXPECT_TRUE(lm.has_position_map());

  v1::GetLandmarkRequest greq;
  greq.set_id(lm.id());
  v1::Landmark got;
  auto ctx = rpc::MakeClientContext(milliseconds(2000));
  ASSERT_TRUE(stub_->GetLandmark(ctx.get(), greq, &got).ok());
  EXPECT_EQ(got.tag(), "park bench");

  v1::UpdateLandmarkRequest ureq;
  ureq.set_id(lm.id());
  ureq.set_tag("picnic table");
  ureq.add_update_mask("tag");
  v1::Landmark updated;
  ctx = rpc::MakeClientContext(milliseconds(2000));
  ASSERT_TRUE(stub_->UpdateLandmark(ctx.get(), ureq, &updated).ok());
  EXPECT_EQ(updated.tag(), "picnic table");
  EXPECT_DOUBLE_EQ(updated.position().lat(), 48.2001);

  v1::SearchLandmarksRequest sreq;
  sreq.set_query("place where I can sit");
  sreq.set_k(2);
  v1::SearchLandmarksResponse sresp;
  ctx = rpc::MakeClientContext(milliseconds(2000));
  ASSERT_TRUE(stub_->SearchLandmarks(ctx.get(), sreq, &sresp).ok());
  ASSERT_EQ(sresp.results_size(), 2);
  const std::string top = sresp.results(0).landmark().tag();
  EXPECT_TRUE(top == "bench" || top == "picnic table") << top;

  v1::DeleteLandmarkRequest dreq;
  dreq.set_id(lm.id());
  v1::DeleteLandmarkResponse dresp;
  ctx = rpc::MakeClientContext(milliseconds(2000));
  ASSERT_TRUE(stub_->DeleteLandmark(ctx.get(), dreq, &dresp).ok());
  ctx = rpc::MakeClientContext(milliseconds(2000));
  EXPECT_EQ(stub_->GetLandmark(ctx.get(), greq, &got).error_code(), grpc::StatusCode::NOT_FOUND);

  // 4 imported, then the new landmark's changes in revision order, until its deletion. The log
  // is compacted, so a watcher that was busy writing may get a landmark's latest change only.
  std::vector<v1::LandmarkChange> changes;
  v1::LandmarkChange change;
  while (reader->Read(&change)) {
    changes.push_back(change);
    if (change.kind() == v1::LandmarkChange::DELETED && change.landmark_id() == lm.id()) break;
  }
  ASSERT_GE(changes.size(), 5u);
  for (size_t i = 1; i < changes.size(); ++i) EXPECT_GT(changes[i].revision(), changes[i - 1].revision());
  for (size_t i = 0; i < 4; ++i) EXPECT_EQ(changes[i].kind(), v1::LandmarkChange::CREATED);
  for (size_t i = 4; i < changes.size(); ++i) EXPECT_EQ(changes[i].landmark_id(), lm.id());
  EXPECT_EQ(changes.back().kind(), v1::LandmarkChange::DELETED);
  EXPECT_EQ(changes.back().revision(), 7u);
  watch_ctx.TryCancel();
  reader->Finish().IgnoreError();
}

// A store with many more writes than landmarks: a new watcher gets one change per landmark, in
// pages of the log (more than one page here), ending at the store's revision, then live changes.
TEST_F(MapServiceTest, ANewWatcherReplaysTheCompactedLogInPages) {
  ASSERT_TRUE(Load(osm_).ok());  // 4 OSM landmarks
  std::string geojson = R"({"type":"FeatureCollection","features":[)";
  for (int i = 0; i < 1200; ++i) {
    if (i) geojson += ",";
    geojson += R"({"type":"Feature","geometry":{"type":"Point","coordinates":[)" + std::to_string(16.37 + i * 1e-5) +
               R"(,48.2]},"properties":{"tag":"street lamp"}})";
  }
  geojson += "]}";
  v1::ImportGeoJsonRequest import;
  import.set_geojson(geojson);
  v1::ImportGeoJsonResponse imported;
  auto ctx = rpc::MakeClientContext(milliseconds(30000));
  ASSERT_TRUE(stub_->ImportGeoJson(ctx.get(), import, &imported).ok());
  v1::Landmark moving;
  ASSERT_TRUE(Create("bench", 48.2001, 16.3701, &moving).ok());
  for (int i = 0; i < 200; ++i) {
    v1::UpdateLandmarkRequest up;
    up.set_id(moving.id());
    up.set_tag(i % 2 ? "bench" : "park bench");
    up.add_update_mask("tag");
    v1::Landmark out;
    ctx = rpc::MakeClientContext(milliseconds(5000));
    ASSERT_TRUE(stub_->UpdateLandmark(ctx.get(), up, &out).ok()) << i;
  }
  const uint64_t revision = 4 + 1200 + 1 + 200;

  grpc::ClientContext watch_ctx;
  watch_ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(30));
  auto reader = stub_->WatchLandmarks(&watch_ctx, v1::WatchLandmarksRequest());
  std::vector<v1::LandmarkChange> replay;
  v1::LandmarkChange change;
  while (replay.size() < 1205 && reader->Read(&change)) replay.push_back(change);
  ASSERT_EQ(replay.size(), 1205u);
  for (size_t i = 1; i < replay.size(); ++i) ASSERT_GT(replay[i].revision(), replay[i - 1].revision());
  EXPECT_EQ(replay.back().landmark_id(), moving.id());
  EXPECT_EQ(replay.back().revision(), revision);
  EXPECT_EQ(replay.back().landmark().tag(), "bench");
  // Live after the replay.
  v1::Landmark fresh;
  ASSERT_TRUE(Create("fountain", 48.2002, 16.3702, &fresh).ok());
  ASSERT_TRUE(reader->Read(&change));
  EXPECT_EQ(change.landmark_id(), fresh.id());
  EXPECT_EQ(change.revision(), revision + 1);
  watch_ctx.TryCancel();
  reader->Finish().IgnoreError();
}

// A client that retries a create after a lost answer (same request_id) gets the first landmark,
// not a second one; another request id is another landmark.
TEST_F(MapServiceTest, CreateWithARequestIdIsIdempotent) {
  ASSERT_TRUE(Load(osm_).ok());
  const auto create = [&](const std::string& request_id, const std::string& tag, v1::Landmark* out) {
    v1::CreateLandmarkRequest req;
    req.set_tag(tag);
    req.mutable_position()->set_lat(48.2001);
    req.mutable_position()->set_lon(16.3701);
    req.set_request_id(request_id);
    auto ctx = rpc::MakeClientContext(milliseconds(5000));
    return stub_->CreateLandmark(ctx.get(), req, out);
  };
  const auto fountains = [&] {
    v1::ListLandmarksResponse listed;
    auto ctx = rpc::MakeClientContext(milliseconds(5000));
    EXPECT_TRUE(stub_->ListLandmarks(ctx.get(), v1::ListLandmarksRequest(), &listed).ok());
    return std::count_if(listed.landmarks().begin(), listed.landmarks().end(),
                         [](const v1::Landmark& l) { return l.tag() == "fountain"; });
  };
  const auto before = fountains();
  v1::Landmark first, retry, other;
  ASSERT_TRUE(create("3f1c9a52-retry-me", "fountain", &first).ok());
  ASSERT_TRUE(create("3f1c9a52-retry-me", "fountain", &retry).ok());
  EXPECT_EQ(retry.id(), first.id());
  EXPECT_EQ(retry.revision(), first.revision());
  ASSERT_TRUE(create("another-request", "fountain", &other).ok());
  EXPECT_NE(other.id(), first.id());
  EXPECT_EQ(fountains(), before + 2);  // the first create's and the other request's
  v1::Landmark bad;
  EXPECT_EQ(create(std::string(65, 'r'), "fountain", &bad).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(create(std::string("a\nb"), "fountain", &bad).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  // Deleted in the meantime: a late retry does not bring it back.
  v1::DeleteLandmarkRequest del;
  del.set_id(first.id());
  v1::DeleteLandmarkResponse deleted;
  auto dctx = rpc::MakeClientContext(milliseconds(5000));
  ASSERT_TRUE(stub_->DeleteLandmark(dctx.get(), del, &deleted).ok());
  const grpc::Status late = create("3f1c9a52-retry-me", "fountain", &bad);
  EXPECT_EQ(late.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_NE(late.error_message().find("deleted since"), std::string::npos) << late.error_message();
  EXPECT_EQ(fountains(), before + 1);
}

// LoadMap opens files on the server: with map.load_dirs only under those directories, and never
// anything but a regular file (a FIFO once blocked a worker for good).
TEST_F(MapServiceTest, LoadMapReadsOnlyRegularFilesUnderItsDirectories) {
  const std::string fifo = map::testing::TempPath("map.fifo");
  std::remove(fifo.c_str());
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const grpc::Status blocked = Load(fifo);
  EXPECT_EQ(blocked.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(blocked.error_message().find("not a regular file"), std::string::npos) << blocked.error_message();
  std::remove(fifo.c_str());

  const std::string dir = std::filesystem::path(osm_).parent_path() / ("maps-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::string inside = dir + "/town.osm";
  std::filesystem::copy_file(osm_, inside, std::filesystem::copy_options::overwrite_existing);
  std::filesystem::remove(dir + "/escape.osm");
  std::filesystem::create_symlink(osm_, dir + "/escape.osm");
  server_.reset();
  map::server::MapServerConfig config;
  config.server.address = "127.0.0.1:0";
  config.server.metrics_address = "";
  config.store_path = ":memory:";
  config.limits.load_dirs = {dir};
  auto server = map::server::MapServer::Start(config);
  ASSERT_TRUE(server.ok()) << server.status();
  server_ = std::move(*server);
  channel_ = rpc::MakeChannel(server_->address());
  stub_ = v1::MapService::NewStub(channel_);

  EXPECT_TRUE(Load(inside).ok());
  EXPECT_TRUE(Load(dir + "/./town.osm").ok());
  // Outside, through "..", through a symlink, or not there at all: one answer, which says nothing
  // about what exists.
  for (const std::string& path : {osm_, dir + "/../" + std::filesystem::path(osm_).filename().string(),
                                  dir + "/escape.osm", std::string("/etc/shadow"), std::string("/no/such/file.osm")}) {
    const grpc::Status refused = Load(path);
    EXPECT_EQ(refused.error_code(), grpc::StatusCode::PERMISSION_DENIED) << path;
    EXPECT_NE(refused.error_message().find("map.load_dirs"), std::string::npos) << refused.error_message();
  }
  EXPECT_EQ(Load(dir + "/missing.osm").error_code(), grpc::StatusCode::NOT_FOUND);
  std::filesystem::remove_all(dir);
}

TEST_F(MapServiceTest, BadInputGetsTheRightStatus) {
  v1::MapInfo info;
  auto ctx = rpc::MakeClientContext(milliseconds(2000));
  EXPECT_EQ(stub_->GetMapInfo(ctx.get(), v1::GetMapInfoRequest(), &info).error_code(),
            grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_EQ(Load("/nonexistent/town.osm").error_code(), grpc::StatusCode::NOT_FOUND);
  const std::string junk = map::testing::TempPath("junk.osm");
  { std::ofstream(junk) << "<osm><node id='1' lat='x'"; }
  auto st = Load(junk);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(st.error_message().find("not valid OSM"), std::string::npos) << st.error_message();
  std::remove(junk.c_str());
  ASSERT_TRUE(Load(osm_).ok());

  v1::Landmark lm;
  EXPECT_EQ(Create("", 48.2, 16.37, &lm).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(Create(std::string(100, 'x'), 48.2, 16.37, &lm).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(Create("bench", std::nan(""), 16.37, &lm).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(Create("bench", 48.2, 1e300, &lm).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  // UTF-8 a byte-pattern check let through (overlong NUL, a surrogate): once stored, listing the
  // store failed for every client.
  for (const std::string& bad : {std::string("be\xc0\x80nch"), std::string("\xed\xa0\x80"), std::string("\xf4\x90\x80\x80")}) {
    EXPECT_FALSE(Create(bad, 48.2, 16.37, &lm).ok()) << ::testing::PrintToString(bad);
  }

  v1::GetLandmarkRequest greq;
  greq.set_id("lm_does_not_exist");
  ctx = rpc::MakeClientContext(milliseconds(2000));
  st = stub_->GetLandmark(ctx.get(), greq, &lm);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_NE(st.error_message().find("lm_does_not_exist"), std::string::npos);

  v1::NearestRoadPointRequest nreq;
  nreq.mutable_position()->set_x(std::numeric_limits<double>::infinity());
  v1::RoadPoint rp;
  ctx = rpc::MakeClientContext(milliseconds(2000));
  EXPECT_EQ(stub_->NearestRoadPoint(ctx.get(), nreq, &rp).error_code(), grpc::StatusCode::INVALID_ARGUMENT);

  v1::SampleRoadPosesRequest sreq;
  sreq.set_count(10'000'000);
  v1::SampleRoadPosesResponse sresp;
  ctx = rpc::MakeClientContext(milliseconds(2000));
  EXPECT_EQ(stub_->SampleRoadPoses(ctx.get(), sreq, &sresp).error_code(), grpc::StatusCode::INVALID_ARGUMENT);

  // A request over the server's 1 MiB limit.
  v1::ImportGeoJsonRequest big;
  big.set_geojson(std::string(2 << 20, ' '));
  v1::ImportGeoJsonResponse bresp;
  ctx = rpc::MakeClientContext(milliseconds(5000));
  EXPECT_EQ(stub_->ImportGeoJson(ctx.get(), big, &bresp).error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);

  v1::ImportGeoJsonRequest bad_json;
  bad_json.set_geojson("{\"type\": \"FeatureCollection\", \"features\": [{}]}");
  ctx = rpc::MakeClientContext(milliseconds(5000));
  st = stub_->ImportGeoJson(ctx.get(), bad_json, &bresp);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(st.error_message().find("feature 0"), std::string::npos) << st.error_message();

  // Hostile documents: a number where a string belongs (97 bytes once aborted the service), and
  // 100,000 levels of nesting (a recursive copy overflowed its stack). Both refused; it still answers.
  for (const std::string& hostile :
       {std::string(R"({"type":"Feature","geometry":{"type":1,"coordinates":[0,0]},"properties":{"tag":"a"}})"),
        R"({"type":"FeatureCollection","features":)" + std::string(100000, '[') + std::string(100000, ']') + "}"}) {
    v1::ImportGeoJsonRequest attack;
    attack.set_geojson(hostile);
    ctx = rpc::MakeClientContext(milliseconds(5000));
    EXPECT_EQ(stub_->ImportGeoJson(ctx.get(), attack, &bresp).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  }
  v1::MapInfo still;
  ctx = rpc::MakeClientContext(milliseconds(5000));
  EXPECT_TRUE(stub_->GetMapInfo(ctx.get(), v1::GetMapInfoRequest(), &still).ok()) << "the map service died on a hostile document";

  v1::UpdateLandmarkRequest ureq;
  ureq.set_id("lm_does_not_exist");
  ureq.set_tag("bench");
  ctx = rpc::MakeClientContext(milliseconds(2000));
  EXPECT_EQ(stub_->UpdateLandmark(ctx.get(), ureq, &lm).error_code(), grpc::StatusCode::NOT_FOUND);
}

TEST_F(MapServiceTest, HealthReflectionAndMetrics) {
  EXPECT_EQ(testing::HealthCheck(channel_, ""), 1);
  EXPECT_EQ(testing::HealthCheck(channel_, "altpilot.v1.MapService"), 1);  // SERVING, by its own name too
  const std::string services = testing::ReflectionListServices(channel_);
  EXPECT_NE(services.find("altpilot.v1.MapService"), std::string::npos);
  // v1 (what current tools ask first) answers the same, relayed to v1alpha; a few streams at once.
  std::vector<std::thread> askers;
  std::atomic<int> answered{0};
  for (int i = 0; i < 4; ++i) {
    askers.emplace_back([&] {
      const std::string v1 = testing::ReflectionListServices(channel_, "v1");
      if (v1.find("altpilot.v1.MapService") != std::string::npos) ++answered;
    });
  }
  for (auto& t : askers) t.join();
  EXPECT_EQ(answered.load(), 4);
  ASSERT_TRUE(Load(osm_).ok());
  v1::GetLandmarkRequest greq;
  greq.set_id("nope");
  v1::Landmark lm;
  auto ctx = rpc::MakeClientContext(milliseconds(2000));
  (void)stub_->GetLandmark(ctx.get(), greq, &lm);
  // Idle sockets on the metrics port (once two stalled every scrape for 30 s): the scrape below
  // must still be answered within HttpGet's 5 s.
  std::vector<std::unique_ptr<testing::RawSocket>> idle;
  for (int i = 0; i < 4; ++i) {
    idle.push_back(std::make_unique<testing::RawSocket>(server_->metrics_port()));
    ASSERT_TRUE(idle.back()->connected());
  }
  const std::string metrics = testing::HttpGet(server_->metrics_port(), "/metrics");
  idle.clear();
  EXPECT_NE(metrics.find("altpilot_rpc_requests_total{code=\"NOT_FOUND\",method=\"/altpilot.v1.MapService/GetLandmark\"} 1"),
            std::string::npos)
      << metrics.substr(0, 2000);
  EXPECT_NE(metrics.find("altpilot_rpc_latency_seconds_bucket"), std::string::npos);

  // Paths no service declares are counted under one label, not one series each.
  grpc::GenericStub generic(channel_);
  grpc::CompletionQueue cq;
  for (int i = 0; i < 40; ++i) {
    grpc::ClientContext c;
    c.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
    grpc::ByteBuffer request, response;
    auto call = generic.PrepareUnaryCall(&c, "/probe.Random" + std::to_string(i) + "/Method", request, &cq);
    call->StartCall();
    grpc::Status status;
    call->Finish(&response, &status, reinterpret_cast<void*>(1));
    void* tag = nullptr;
    bool ok = false;
    ASSERT_TRUE(cq.Next(&tag, &ok));
    EXPECT_EQ(status.error_code(), grpc::StatusCode::UNIMPLEMENTED);
  }
  const std::string after = testing::HttpGet(server_->metrics_port(), "/metrics");
  EXPECT_EQ(after.find("probe.Random"), std::string::npos) << "a random method became a label value";
  EXPECT_NE(after.find("altpilot_rpc_requests_total{code=\"UNIMPLEMENTED\",method=\"unknown\"} 40"), std::string::npos)
      << after.substr(0, 3000);
}

TEST_F(MapServiceTest, ConcurrentWritersAllLand) {
  ASSERT_TRUE(Load(osm_).ok());
  constexpr int kThreads = 4, kEach = 25;
  std::vector<std::thread> threads;
  std::atomic<int> failures{0};
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      auto stub = v1::MapService::NewStub(channel_);
      for (int i = 0; i < kEach; ++i) {
        v1::CreateLandmarkRequest req;
        req.set_tag("lamp " + std::to_string(t));
        req.mutable_position()->set_lat(48.2 + i * 1e-5);
        req.mutable_position()->set_lon(16.37);
        v1::Landmark out;
        auto ctx = rpc::MakeClientContext(milliseconds(10000));
        auto st = stub->CreateLandmark(ctx.get(), req, &out);
        // RESOURCE_EXHAUSTED is the documented answer to overload; retry it.
        if (st.error_code() == grpc::StatusCode::RESOURCE_EXHAUSTED) {
          --i;
          std::this_thread::sleep_for(milliseconds(5));
          continue;
        }
        if (!st.ok()) ++failures;
      }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(failures.load(), 0);
  v1::ListLandmarksRequest lreq;
  v1::ListLandmarksResponse lresp;
  auto ctx = rpc::MakeClientContext(milliseconds(5000));
  ASSERT_TRUE(stub_->ListLandmarks(ctx.get(), lreq, &lresp).ok());
  EXPECT_EQ(lresp.landmarks_size(), 4 + kThreads * kEach);
}

}  // namespace
}  // namespace altpilot
