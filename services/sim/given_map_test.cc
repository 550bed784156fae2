#include "services/sim/given_map.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "services/map/geojson.h"
#include "services/map/testing/osm_fixtures.h"
#include "services/map/town_generator.h"
#include "services/sim/simulator.h"

namespace altpilot::sim {
namespace {

TEST(GivenMap, ScaledNetworkKeepsTopologyFrameAndLandmarks) {
  const std::string town = map::testing::TempPath("given_town.osm");
  map::TownOptions o;
  o.seed = 8;
  o.size_m = 400;
  ASSERT_TRUE(map::WriteTown(o, town).ok());
  auto world_map = map::RoadMap::Load(town);
  ASSERT_TRUE(world_map.ok());
  Scenario s;
  s.map_path = town;
  s.start = (*world_map)->SamplePoses(1, 3, false)[0];
  s.start = geo::Pose2((*world_map)->index().Nearest(s.start.translation())->point, 0.0);
  s.corruption.scale_pct = 10;
  s.corruption.false_negative_pct = 50;
  s.corruption.oracle_map = true;  // the given map differs by the scale alone
  s.camera_enabled = s.lidar_enabled = false;
  auto sim = Simulator::Create(s);
  ASSERT_TRUE(sim.ok()) << sim.status();

  const std::string osm = map::testing::TempPath("given.osm"), geojson = map::testing::TempPath("given.geojson");
  ASSERT_TRUE(WriteGivenMap((*sim)->world().map(), (*sim)->given_roads(), (*sim)->corruption(),
                            (*sim)->given_landmarks(), osm, geojson)
                  .ok());
  auto given = map::RoadMap::Load(osm);
  ASSERT_TRUE(given.ok()) << given.status();
  const auto& wg = (*world_map)->graph();
  const auto& gg = (*given)->graph();
  EXPECT_EQ(gg.edges.size(), wg.edges.size());
  EXPECT_EQ((*given)->stats().intersections, (*world_map)->stats().intersections);
  EXPECT_NEAR((*given)->stats().road_km, 1.1 * (*world_map)->stats().road_km, 0.01 * (*world_map)->stats().road_km);
  // Same frame: a node of the world at p lies at 1.1 p on the given map.
  for (size_t n = 0; n < wg.nodes.size(); n += 7) {
    const Eigen::Vector2d expected = 1.1 * wg.nodes[n].position;
    auto rp = (*given)->index().Nearest(expected);
    ASSERT_TRUE(rp);
    EXPECT_LT(rp->distance_m, 0.05) << "node " << n;
  }
  // The truth put through the same transform lands on the given map's road.
  const geo::Pose2 on_given = (*sim)->truth().pose_given;
  EXPECT_LT((*given)->index().Nearest(on_given.translation())->distance_m, 0.05);

  std::stringstream text;
  text << std::ifstream(geojson).rdbuf();
  auto lms = map::LandmarksFromGeoJson(text.str(), map::LandmarkSource::kFleet);
  ASSERT_TRUE(lms.ok()) << lms.status();
  EXPECT_EQ(lms->size(), (*sim)->given_landmarks().landmarks.size());
  EXPECT_EQ(static_cast<int>(lms->size()),
            static_cast<int>((*sim)->world().objects().size()) - (*sim)->given_landmarks().false_negatives);
  for (const auto& p : {town, osm, geojson}) std::remove(p.c_str());
}

class GivenMapTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    town_ = new std::string(map::testing::TempPath("given_realism_town.osm"));
    map::TownOptions o;
    o.seed = 11;
    o.size_m = 600;
    ASSERT_TRUE(map::WriteTown(o, *town_).ok());
  }
  static void TearDownTestSuite() {
    std::remove(town_->c_str());
    delete town_;
  }
  static std::unique_ptr<Simulator> Make(const CorruptionOptions& c) {
    auto world_map = map::RoadMap::Load(*town_);
    EXPECT_TRUE(world_map.ok());
    Scenario s;
    s.map_path = *town_;
    s.start = geo::Pose2((*world_map)->graph().edges[3].polyline[0], 0.0);
    s.start = geo::Pose2((*world_map)->index().Nearest(s.start.translation())->point,
                         (*world_map)->index().Nearest(s.start.translation())->heading);
    s.corruption = c;
    s.camera_enabled = s.lidar_enabled = false;
    auto sim = Simulator::Create(s);
    EXPECT_TRUE(sim.ok()) << sim.status();
    return sim.ok() ? std::move(*sim) : nullptr;
  }
  static std::string* town_;
};
std::string* GivenMapTest::town_ = nullptr;

// At 0 % noise the given map still differs from the world the way OSM does: every way's width is
// off by up to ±25 % (and by much of it for many ways), every centerline sits up to 2 m beside the
// world's on a smooth offset field; none of this moves the truth.
TEST_F(GivenMapTest, WidthsAndTraceOffsetsAreBoundedAndSmoothAndLeaveTheTruth) {
  const auto sim = Make(CorruptionOptions());
  ASSERT_NE(sim, nullptr);
  const map::RoadGraph& g = sim->world().map().graph();
  const GivenRoads& roads = sim->given_roads();
  ASSERT_EQ(roads.edges.size(), g.edges.size());
  int narrower = 0, wider = 0;
  for (size_t k = 0; k < g.edges.size(); ++k) {
    const double ratio = roads.edges[k].width_m / g.edges[k].width_m;
    EXPECT_GE(ratio, 0.75 - 1e-9);
    EXPECT_LE(ratio, 1.25 + 1e-9);
    narrower += ratio < 0.9;
    wider += ratio > 1.1;
  }
  EXPECT_GT(narrower, static_cast<int>(g.edges.size()) / 10);
  EXPECT_GT(wider, static_cast<int>(g.edges.size()) / 10);
  double max_offset = 0;
  for (size_t n = 0; n < g.nodes.size(); ++n) {
    const Eigen::Vector2d p = g.nodes[n].position;
    const Eigen::Vector2d offset = roads.nodes[n] - p;  // no scale or warp: the trace alone
    EXPECT_LE(offset.norm(), 2.0 + 1e-9);
    EXPECT_NEAR((offset - roads.trace.At(p)).norm(), 0.0, 1e-9);
    max_offset = std::max(max_offset, offset.norm());
    // Smooth: 10 m away the offset differs by centimeters to decimeters, not meters.
    EXPECT_LT((roads.trace.At(p + Eigen::Vector2d(10, 0)) - roads.trace.At(p)).norm(), 0.5);
  }
  EXPECT_GT(max_offset, 1.0);
  // The truth on the given map is the truth (up to the frame shift between the two origins).
  const Truth t = sim->truth();
  EXPECT_NEAR((t.pose_given.translation() - t.pose.translation() - sim->corruption().shift).norm(), 0.0, 1e-9);
  EXPECT_NEAR(t.pose_given.theta(), t.pose.theta(), 1e-12);
  EXPECT_LT(sim->corruption().shift.norm(), 2.0);
}

// Scale and warp move the truth: the true pose put through them lies on the given map's road,
// along it, once the given map is loaded from its file (its own frame).
TEST_F(GivenMapTest, ScaleAndWarpMoveTheTruthOntoTheGivenRoads) {
  CorruptionOptions c;
  c.scale_pct = 10;
  c.warp_m = 6;
  c.trace_offset_m = 0;
  c.width_error_pct = 0;
  const auto sim = Make(c);
  ASSERT_NE(sim, nullptr);
  const std::string osm = map::testing::TempPath("given_warp.osm"), geojson = map::testing::TempPath("given_warp.json");
  ASSERT_TRUE(WriteGivenMap(sim->world().map(), sim->given_roads(), sim->corruption(), sim->given_landmarks(), osm,
                            geojson)
                  .ok());
  auto given = map::RoadMap::Load(osm);
  ASSERT_TRUE(given.ok()) << given.status();
  const CorruptionTransform& t = sim->corruption();
  const map::RoadGraph& g = sim->world().map().graph();
  double max_warp = 0;
  for (size_t n = 0; n < g.nodes.size(); ++n) {
    const Eigen::Vector2d p = g.nodes[n].position;
    const Eigen::Vector2d warp = (t.Apply(p) - t.shift) / 1.1 - p;
    EXPECT_LE(warp.norm(), 6.0 + 1e-6);
    max_warp = std::max(max_warp, warp.norm());
    auto rp = (*given)->index().Nearest(t.Apply(p));
    ASSERT_TRUE(rp);
    EXPECT_LT(rp->distance_m, 0.05) << "node " << n;
  }
  EXPECT_GT(max_warp, 3.0);
  const Truth truth = sim->truth();
  auto rp = (*given)->index().Nearest(truth.pose_given.translation());
  ASSERT_TRUE(rp);
  EXPECT_LT(rp->distance_m, 0.05);
  const double dtheta = std::remainder(rp->heading - truth.pose_given.theta(), M_PI);
  EXPECT_LT(std::abs(dtheta), 0.02);
  // The landmarks stay where they are (the paper's reading): the roads moved under them.
  for (const auto& l : sim->given_landmarks().landmarks) {
    const Eigen::Vector2d truth_xy = sim->world().objects()[l.world_object].position + t.shift;
    EXPECT_LT((l.position - truth_xy).norm(), 20.0);  // click noise σ = 3 m
  }
  for (const auto& p : {osm, geojson}) std::remove(p.c_str());
}

}  // namespace
}  // namespace altpilot::sim
