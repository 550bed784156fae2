// Road network construction from small OSM fixtures written by the tests.
#include <cstdio>
#include <fstream>

#include <gtest/gtest.h>

#include "services/map/road_map.h"
#include "services/map/testing/osm_fixtures.h"

namespace altpilot::map {
namespace {

using testing::OsmFixture;
using testing::TempPath;

std::shared_ptr<const RoadMap> LoadFixture(const OsmFixture& f, const std::string& name, const MapOptions& o = {}) {
  const std::string path = TempPath(name);
  EXPECT_TRUE(f.Write(path).ok());
  auto m = RoadMap::Load(path, o);
  EXPECT_TRUE(m.ok()) << m.status();
  std::remove(path.c_str());
  return m.ok() ? *m : nullptr;
}

TEST(RoadGraph, WaysSharingANodeConnectAndFormAnIntersection) {
  OsmFixture f;
  const int64_t c = f.Node(0, 0);
  const int64_t w = f.Node(-100, 0), e = f.Node(100, 0), s = f.Node(0, -100), n = f.Node(0, 100);
  f.Way({w, c, e}, {{"highway", "residential"}});
  f.Way({s, c, n}, {{"highway", "residential"}});
  auto m = LoadFixture(f, "cross.osm");
  ASSERT_TRUE(m);
  EXPECT_EQ(m->stats().ways, 2);
  EXPECT_EQ(m->graph().edges.size(), 4u);  // both ways split at the shared node
  EXPECT_EQ(m->graph().nodes.size(), 5u);
  EXPECT_EQ(m->stats().intersections, 1);
  EXPECT_NEAR(m->stats().road_km, 0.4, 0.002);
}

TEST(RoadGraph, CrossingWithoutSharedNodeDoesNotConnect) {
  OsmFixture f;
  f.Road(-100, 0, 100, 0, {{"highway", "primary"}}, 50);
  f.Road(0, -100, 0, 100, {{"highway", "primary"}}, 30);  // no node at (0, 0): a bridge
  auto m = LoadFixture(f, "bridge.osm");
  ASSERT_TRUE(m);
  EXPECT_EQ(m->graph().edges.size(), 2u);
  EXPECT_EQ(m->stats().intersections, 0);
}

TEST(RoadGraph, OnewayAndRoundaboutsRespected) {
  OsmFixture f;
  const auto a = f.Road(0, 0, 100, 0, {{"highway", "residential"}, {"oneway", "yes"}});
  const auto b = f.Road(0, 50, 100, 50, {{"highway", "residential"}, {"oneway", "-1"}});
  const auto c = f.Road(0, 100, 100, 100, {{"highway", "residential"}, {"junction", "roundabout"}});
  const auto d = f.Road(0, 150, 100, 150, {{"highway", "motorway"}, {"oneway", "no"}});
  const auto e = f.Road(0, 200, 100, 200, {{"highway", "tertiary"}});
  auto m = LoadFixture(f, "oneway.osm");
  ASSERT_TRUE(m);
  ASSERT_EQ(m->graph().edges.size(), 5u);
  const auto& edges = m->graph().edges;
  auto by_way = [&](int64_t way) -> const RoadEdge& {
    for (const auto& ed : edges) if (ed.osm_way_id == way) return ed;
    return edges.front();
  };
  EXPECT_TRUE(by_way(1).forward);
  EXPECT_FALSE(by_way(1).backward);
  EXPECT_FALSE(by_way(2).forward);
  EXPECT_TRUE(by_way(2).backward);
  EXPECT_TRUE(by_way(3).forward && !by_way(3).backward && by_way(3).roundabout);
  EXPECT_TRUE(by_way(4).forward && by_way(4).backward);
  EXPECT_TRUE(by_way(5).forward && by_way(5).backward);
  // Out-edges follow the legal directions only.
  int legal = 0;
  for (const auto& outs : m->graph().out_edges) legal += static_cast<int>(outs.size());
  EXPECT_EQ(legal, 1 + 1 + 1 + 2 + 2);
  (void)a, (void)b, (void)c, (void)d, (void)e;
}

TEST(RoadGraph, WidthFromWidthThenLanesThenType) {
  RoadOptions o;
  OsmWay w;
  w.highway = "residential";
  EXPECT_DOUBLE_EQ(RoadWidthM(w, o), 6.0);
  w.lanes = "3";
  EXPECT_DOUBLE_EQ(RoadWidthM(w, o), 3 * o.lane_width_m);
  w.width = "7.5 m";
  EXPECT_DOUBLE_EQ(RoadWidthM(w, o), 7.5);
  w.width = "24'";
  EXPECT_NEAR(RoadWidthM(w, o), 24 * 0.3048, 1e-9);
  w.width = "700";
  EXPECT_DOUBLE_EQ(RoadWidthM(w, o), o.max_width_m);
  w.width = "wide";
  EXPECT_DOUBLE_EQ(RoadWidthM(w, o), 3 * o.lane_width_m);
  w = OsmWay();
  w.highway = "mystery_type";
  EXPECT_DOUBLE_EQ(RoadWidthM(w, o), o.fallback_width_m);
}

TEST(RoadGraph, FootwaysAreNotDrivableUnlessConfigured) {
  OsmFixture f;
  f.Road(0, 0, 100, 0, {{"highway", "residential"}});
  f.Road(0, 20, 100, 20, {{"highway", "footway"}});
  f.Road(0, 40, 100, 40, {{"highway", "cycleway"}});
  f.Road(0, 60, 100, 60, {{"highway", "pedestrian"}, {"area", "yes"}});
  auto m = LoadFixture(f, "foot.osm");
  ASSERT_TRUE(m);
  EXPECT_EQ(m->stats().ways, 1);
  MapOptions o;
  o.roads.extra_highways = {"footway"};
  auto m2 = LoadFixture(f, "foot2.osm", o);
  ASSERT_TRUE(m2);
  EXPECT_EQ(m2->stats().ways, 2);
}

TEST(RoadGraph, LandmarksAndBuildingsComeFromTaggedOsm) {
  OsmFixture f;
  f.Road(0, 0, 200, 0, {{"highway", "residential"}});
  f.Node(50, 6, {{"amenity", "bench"}});
  f.Node(80, -6, {{"highway", "stop"}});
  f.Node(90, -6, {{"amenity", "bench"}});
  f.Node(95, 6, {{"name", "just a name"}});
  const auto a = f.Node(20, 20), b = f.Node(40, 20), c = f.Node(40, 40), d = f.Node(20, 40);
  f.Way({a, b, c, d, a}, {{"building", "yes"}, {"building:levels", "4"}});
  auto m = LoadFixture(f, "lm.osm");
  ASSERT_TRUE(m);
  EXPECT_EQ(m->stats().osm_landmarks, 3);
  EXPECT_EQ(m->stats().landmark_tags.at("bench"), 2);
  EXPECT_EQ(m->stats().landmark_tags.at("stop sign"), 1);
  ASSERT_EQ(m->buildings().size(), 1u);
  EXPECT_DOUBLE_EQ(m->buildings()[0].height_m, 12.0);
  EXPECT_EQ(m->osm_landmarks()[0].osm_ref.rfind("node/", 0), 0u);
}

TEST(RoadGraph, CompressedAndPbfFilesLoadTheSame) {
  OsmFixture f;
  const int64_t c = f.Node(0, 0);
  f.Way({f.Node(-80, 0), c, f.Node(80, 0)}, {{"highway", "secondary"}});
  f.Way({f.Node(0, -80), c}, {{"highway", "secondary"}});
  for (const std::string ext : {".osm", ".osm.gz", ".osm.bz2", ".osm.pbf"}) {
    auto m = LoadFixture(f, "fmt" + ext);
    ASSERT_TRUE(m) << ext;
    EXPECT_EQ(m->stats().intersections, 1) << ext;
    EXPECT_EQ(m->graph().edges.size(), 3u) << ext;
  }
}

// Sampling cost is bounded by the file's size: two far-apart nodes (a 22,000 km road of 2.5 GB
// of samples) are refused at once, naming the limit.
TEST(RoadGraph, MapsThatSpanTooFarAreRefusedBeforeSampling) {
  const auto load = [](const std::vector<std::pair<double, double>>& lat_lon, const MapOptions& o = {}) {
    OsmFixture f;
    std::vector<int64_t> ids;
    for (const auto& [lat, lon] : lat_lon) ids.push_back(f.NodeLatLon(lat, lon));
    f.Way(ids, {{"highway", "residential"}});
    const std::string path = TempPath("far.osm");
    EXPECT_TRUE(f.Write(path).ok());
    return RoadMap::Load(path, o).status();
  };
  absl::Status s = load({{48.2, 16.37}, {-48.2, -163.6}});
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("more than max_extent_km (300)"), std::string::npos) << s;
  // Across the antimeridian: 15 km apart on the earth, half a world apart in one map frame.
  s = load({{-17.0, 179.93}, {-17.0, -179.93}});
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("across the antimeridian"), std::string::npos) << s;
  // Inside the extent, one segment too long.
  s = load({{48.2, 16.37}, {48.2, 16.4}, {48.2, 17.2}});
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("way 1 has two consecutive nodes"), std::string::npos) << s;
  MapOptions wide;
  wide.max_segment_km = 100;
  EXPECT_TRUE(load({{48.2, 16.37}, {48.2, 16.4}, {48.2, 17.2}}, wide).ok());
  wide.max_segment_km = 0;
  EXPECT_EQ(load({{48.2, 16.37}, {48.2, 16.4}}, wide).code(), absl::StatusCode::kInvalidArgument);
}

TEST(RoadGraph, BadFilesGiveClearErrors) {
  EXPECT_EQ(RoadMap::Load("/nonexistent/map.osm").status().code(), absl::StatusCode::kNotFound);
  const std::string empty = TempPath("empty.osm");
  std::ofstream(empty).close();
  EXPECT_EQ(RoadMap::Load(empty).status().code(), absl::StatusCode::kInvalidArgument);

  const std::string bad = TempPath("bad.osm");
  std::ofstream(bad) << "<osm version=\"0.6\"><node id=\"1\" lat=\"1\" lon=\"1\"><way";
  auto s = RoadMap::Load(bad).status();
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("not valid OSM"), std::string::npos) << s;

  OsmFixture f;
  f.Road(0, 0, 100, 0, {{"highway", "footway"}});
  const std::string nodrive = TempPath("nodrive.osm");
  ASSERT_TRUE(f.Write(nodrive).ok());
  s = RoadMap::Load(nodrive).status();
  EXPECT_EQ(s.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_NE(s.message().find("no drivable road"), std::string::npos) << s;

  // A gzip file cut in half.
  OsmFixture big;
  for (int i = 0; i < 50; ++i) big.Road(0, i * 30.0, 500, i * 30.0, {{"highway", "residential"}}, 5);
  const std::string gz = TempPath("trunc.osm.gz");
  ASSERT_TRUE(big.Write(gz).ok());
  std::string bytes;
  {
    std::ifstream in(gz, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  std::ofstream(gz, std::ios::binary | std::ios::trunc).write(bytes.data(), bytes.size() / 2);
  EXPECT_EQ(RoadMap::Load(gz).status().code(), absl::StatusCode::kInvalidArgument);

  // Coordinates the parser cannot read make the file invalid.
  OsmFixture junk;
  junk.Way({junk.Node(0, 0), junk.NodeLatLon(48.2, 500.0)}, {{"highway", "residential"}});
  const std::string junkp = TempPath("junk.osm");
  ASSERT_TRUE(junk.Write(junkp).ok());
  s = RoadMap::Load(junkp).status();
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("coordinate"), std::string::npos) << s;

  // Out-of-range but readable coordinates: the node is dropped, the rest of the way survives.
  OsmFixture oor;
  const int64_t a = oor.Node(0, 0), b = oor.Node(100, 0), x = oor.NodeLatLon(95.0, 16.0);
  oor.Way({a, x, b}, {{"highway", "residential"}});
  const std::string oorp = TempPath("oor.osm");
  ASSERT_TRUE(oor.Write(oorp).ok());
  auto m = RoadMap::Load(oorp);
  ASSERT_TRUE(m.ok()) << m.status();
  EXPECT_EQ((*m)->stats().missing_locations, 1);
  EXPECT_NEAR((*m)->stats().road_km, 0.1, 0.001);
  for (const auto& p : {empty, bad, nodrive, gz, junkp, oorp}) std::remove(p.c_str());
}

}  // namespace
}  // namespace altpilot::map
