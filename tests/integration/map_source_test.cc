// The car's mirror of the edge's landmarks (services/map/client/map_source.h) against a real map
// service over gRPC: the cache file keeps what was mirrored for a car that starts without its
// edge, the stream resumes after the cached revision, and a store that is behind the mirror (a
// new or restored one) is mirrored again from revision 0.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "altpilot/v1/map.grpc.pb.h"
#include "common/rpc/client.h"
#include "services/map/client/map_source.h"
#include "services/map/server/map_server.h"
#include "services/map/testing/osm_fixtures.h"

namespace altpilot {
namespace {

using std::chrono::milliseconds;

std::unique_ptr<map::server::MapServer> StartMapService(const std::string& address, const std::string& store) {
  map::server::MapServerConfig mc;
  mc.server.address = address;
  mc.server.metrics_address = "";
  mc.store_path = store;
  auto s = map::server::MapServer::Start(mc);
  EXPECT_TRUE(s.ok()) << s.status();
  return s.ok() ? std::move(*s) : nullptr;
}

uint64_t AddLandmark(const std::string& address, const std::string& tag, double lat) {
  auto rpc = v1::MapService::NewStub(rpc::MakeChannel(address));
  v1::CreateLandmarkRequest req;
  req.mutable_position()->set_lat(lat);
  req.mutable_position()->set_lon(11.5);
  req.set_tag(tag);
  v1::Landmark created;
  auto ctx = rpc::MakeClientContext(milliseconds(5000));
  const grpc::Status st = rpc->CreateLandmark(ctx.get(), req, &created);
  EXPECT_TRUE(st.ok()) << st.error_message();
  return created.revision();
}

// Waits until the mirror has `count` landmarks at `revision` or more.
bool WaitForMirror(map::client::MapSource& source, size_t count, uint64_t revision) {
  for (int i = 0; i < 200; ++i) {
    const auto snap = source.Latest();
    if (snap.landmarks->size() == count && snap.revision >= revision) return true;
    std::this_thread::sleep_for(milliseconds(25));
  }
  return false;
}

map::client::MapSourceOptions Options(const std::string& address, const std::string& cache) {
  map::client::MapSourceOptions o;
  o.map_service = address;
  o.landmarks_cache = cache;
  o.cache_interval = milliseconds(50);
  o.deadline = milliseconds(1000);
  return o;
}

TEST(MapSourceTest, CacheCarriesTheLandmarksOverARestartWithoutTheEdge) {
  const std::string store = map::testing::TempPath("edge_landmarks.db");
  const std::string cache = map::testing::TempPath("car_landmark_cache.json");
  std::filesystem::remove(store);
  std::filesystem::remove(cache);
  auto edge = StartMapService("127.0.0.1:0", store);
  ASSERT_NE(edge, nullptr);
  const std::string address = edge->address();
  AddLandmark(address, "bench", 48.1);
  const uint64_t r2 = AddLandmark(address, "fountain", 48.2);
  {
    map::client::MapSource car(Options(address, cache));
    ASSERT_TRUE(WaitForMirror(car, 2, r2));
  }  // shutdown writes the cache
  ASSERT_TRUE(std::filesystem::exists(cache));
  const auto j = nlohmann::json::parse(std::ifstream(cache));
  EXPECT_EQ(j["revision"].get<uint64_t>(), r2);
  EXPECT_EQ(j["landmarks"].size(), 2u);

  // The edge is gone; the car starts again and has its landmarks at once.
  edge.reset();
  {
    map::client::MapSource car(Options(address, cache));
    const auto snap = car.Latest();
    EXPECT_EQ(snap.revision, r2);
    ASSERT_EQ(snap.landmarks->size(), 2u);
    std::set<std::string> tags;
    for (const auto& [id, l] : *snap.landmarks) tags.insert(l.tag);
    EXPECT_EQ(tags, (std::set<std::string>{"bench", "fountain"}));
    auto landmarks = car.Landmarks(0);  // what a new localization session gets without the edge
    ASSERT_TRUE(landmarks.ok()) << landmarks.status();
    EXPECT_EQ(landmarks->landmarks->size(), 2u);

    // The edge comes back on the same store (and port); a landmark added there reaches the car,
    // after the cached revision (no replay needed for it to be complete).
    edge = StartMapService(address, store);
    ASSERT_NE(edge, nullptr);
    // A server just restarted on a reused port can refuse for a moment (seen once under load).
    ASSERT_TRUE(rpc::WaitForChannel(rpc::MakeChannel(address), milliseconds(10000)).ok());
    const uint64_t r3 = AddLandmark(address, "kiosk", 48.3);
    EXPECT_GT(r3, r2);
    EXPECT_TRUE(WaitForMirror(car, 3, r3)) << car.Latest().landmarks->size() << " at " << car.Latest().revision;
  }
  const auto after = nlohmann::json::parse(std::ifstream(cache));
  EXPECT_EQ(after["landmarks"].size(), 3u);
}

TEST(MapSourceTest, AStoreBehindTheMirrorIsMirroredAgainFromZero) {
  const std::string cache = map::testing::TempPath("car_landmark_cache_reset.json");
  std::filesystem::remove(cache);
  auto edge = StartMapService("127.0.0.1:0", ":memory:");
  ASSERT_NE(edge, nullptr);
  const std::string address = edge->address();
  for (int i = 0; i < 3; ++i) AddLandmark(address, "bench", 48.0 + 0.01 * i);
  {
    map::client::MapSource car(Options(address, cache));
    ASSERT_TRUE(WaitForMirror(car, 3, 3));
  }
  // A new (empty) store behind the same address, with one landmark: revision 1 < 3.
  edge.reset();
  edge = StartMapService(address, ":memory:");
  ASSERT_NE(edge, nullptr);
  ASSERT_TRUE(rpc::WaitForChannel(rpc::MakeChannel(address), milliseconds(10000)).ok());
  const uint64_t r = AddLandmark(address, "post box", 48.5);
  ASSERT_LT(r, 3u);
  map::client::MapSource car(Options(address, cache));
  ASSERT_TRUE(WaitForMirror(car, 1, r)) << car.Latest().landmarks->size() << " at " << car.Latest().revision;
  EXPECT_EQ(car.Latest().landmarks->begin()->second.tag, "post box");
}

TEST(MapSourceTest, ADamagedCacheIsIgnored) {
  const std::string cache = map::testing::TempPath("car_landmark_cache_damaged.json");
  std::ofstream(cache) << "{\"format\": \"altpilot-landmark-cache/1\", \"revision\": 7, \"landmarks\": [{\"id\": ";
  auto edge = StartMapService("127.0.0.1:0", ":memory:");
  ASSERT_NE(edge, nullptr);
  const uint64_t r = AddLandmark(edge->address(), "bench", 48.1);
  map::client::MapSource car(Options(edge->address(), cache));
  EXPECT_TRUE(WaitForMirror(car, 1, r));
}

TEST(MapSourceTest, AnotherMapServicesCacheIsNotStartedFrom) {
  auto edge = StartMapService("127.0.0.1:0", ":memory:");
  ASSERT_NE(edge, nullptr);
  uint64_t r = 0;
  for (int i = 0; i < 6; ++i) r = AddLandmark(edge->address(), "bench", 48.0 + 0.01 * i);
  const std::string cache = map::testing::TempPath("car_landmark_cache_other.json");
  const nlohmann::json other = {
      {"format", "altpilot-landmark-cache/1"},
      {"map_service", "10.9.9.9:50051"},
      {"revision", 5},
      {"landmarks", {{{"id", "ghost"}, {"lat", 48.0}, {"lon", 11.5}, {"tag", "ghost"}, {"revision", 5}}}}};
  std::ofstream(cache) << other.dump();
  map::client::MapSource car(Options(edge->address(), cache));
  ASSERT_TRUE(WaitForMirror(car, 6, r)) << car.Latest().landmarks->size() << " at " << car.Latest().revision;
  EXPECT_EQ(car.Latest().landmarks->count("ghost"), 0u);
}

}  // namespace
}  // namespace altpilot
