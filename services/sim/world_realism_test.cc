// The world is not the map: distractors, curbs that vary, a map that has half the landmarks;
// and the oracle map that turns it all off.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <set>
#include <string>

#include "services/map/testing/osm_fixtures.h"
#include "services/map/town_generator.h"
#include "services/sim/simulator.h"

namespace altpilot::sim {
namespace {

class WorldRealismTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    town_ = new std::string(map::testing::TempPath("realism_town.osm"));
    map::TownOptions o;
    o.seed = 4;
    o.size_m = 500;
    ASSERT_TRUE(map::WriteTown(o, *town_).ok());
  }
  static void TearDownTestSuite() {
    std::remove(town_->c_str());
    delete town_;
  }
  static std::unique_ptr<Simulator> Make(bool oracle) {
    auto m = map::RoadMap::Load(*town_);
    EXPECT_TRUE(m.ok());
    Scenario s;
    s.map_path = *town_;
    const auto rp = (*m)->index().Nearest((*m)->graph().edges[0].polyline[0]);
    s.start = geo::Pose2(rp->point, rp->heading);
    s.seed = 21;
    s.corruption.seed = 21;
    s.corruption.oracle_map = oracle;
    s.camera_enabled = s.lidar_enabled = false;
    auto sim = Simulator::Create(s);
    EXPECT_TRUE(sim.ok()) << sim.status();
    return sim.ok() ? std::move(*sim) : nullptr;
  }
  // Height of the sidewalk 1 m beyond the road edge at `station` of edge `e` (left side), or
  // NaN when another road is nearer there.
  static double SidewalkHeight(const World& w, int e, double station) {
    const map::RoadEdge& edge = w.map().graph().edges[e];
    double heading = 0;
    const Eigen::Vector2d c = map::PointAtStation(edge, station, &heading);
    const Eigen::Vector2d p = c + (edge.width_m / 2 + 1.0) * Eigen::Vector2d(-std::sin(heading), std::cos(heading));
    const auto rp = w.map().index().Nearest(p);
    if (!rp || rp->edge != e) return NAN;
    if (w.ClassAt(p) != SurfaceClass::kSidewalk) return NAN;
    return w.HeightAt(p);
  }
  static std::string* town_;
};
std::string* WorldRealismTest::town_ = nullptr;

TEST_F(WorldRealismTest, DistractorsStandInTheWorldAndInNoMap) {
  const auto sim = Make(false);
  ASSERT_NE(sim, nullptr);
  const World& w = sim->world();
  std::map<std::string, int> kinds;
  int landmark_kind = 0;
  for (const LandmarkObject& o : w.objects()) {
    if (o.distractor) {
      ++kinds[o.tag];
    } else {
      ++landmark_kind;
    }
  }
  EXPECT_GT(kinds["car"], 10);
  EXPECT_GT(kinds["pole"], 0);
  EXPECT_GT(kinds["tree"], 0);
  EXPECT_EQ(kinds.size(), 3u);
  EXPECT_EQ(static_cast<int>(sim->world_landmarks().size()), landmark_kind);
  // No given landmark is a distractor, and none carries a distractor's tag.
  std::set<std::string> given_tags;
  for (const auto& l : sim->given_landmarks().landmarks) {
    ASSERT_GE(l.world_object, 0);
    EXPECT_FALSE(w.objects()[l.world_object].distractor);
    given_tags.insert(l.tag);
  }
  for (const auto& [kind, n] : kinds) EXPECT_FALSE(given_tags.count(kind)) << kind;
  // Parked cars stand on the road, along its edge.
  for (const LandmarkObject& o : w.objects()) {
    if (o.tag != "car") continue;
    EXPECT_EQ(w.ClassAt(o.position), SurfaceClass::kRoad);
    const auto rp = w.map().index().Nearest(o.position);
    ASSERT_TRUE(rp);
    const double half = w.map().graph().edges[rp->edge].width_m / 2;
    EXPECT_LT(rp->distance_m, half - 0.9 + 0.3);
    EXPECT_GT(rp->distance_m, half - 0.9 - 1.0) << "car at " << o.position.transpose();
  }
  // Every street stays passable: cars face each other across a street only where 3 m stay free
  // between them, and some street narrower than that has cars on one side.
  int one_sided = 0;
  for (const LandmarkObject& a : w.objects()) {
    if (a.tag != "car") continue;
    const auto ra = w.map().index().Nearest(a.position);
    const double width = w.map().graph().edges[ra->edge].width_m;
    for (const LandmarkObject& b : w.objects()) {
      if (b.tag != "car" || &a == &b) continue;
      const auto rb = w.map().index().Nearest(b.position);
      if (rb->edge != ra->edge || std::abs(rb->station_m - ra->station_m) > 4.5) continue;
      if ((ra->lateral_offset_m > 0) == (rb->lateral_offset_m > 0)) continue;
      EXPECT_GE(std::abs(ra->lateral_offset_m - rb->lateral_offset_m) - 1.8, 3.0)
          << "cars at " << a.position.transpose() << " and " << b.position.transpose() << " on a " << width
          << " m street";
    }
    if (width < 6.9) ++one_sided;
  }
  EXPECT_GT(one_sided, 0);
  // Half of the landmark-kind objects are mapped.
  int mapped = 0;
  for (const auto& l : sim->world_landmarks()) mapped += l.mapped;
  EXPECT_EQ(mapped, static_cast<int>(std::llround(0.5 * landmark_kind)));
}

TEST_F(WorldRealismTest, CurbsVaryPerRoadWithDrivewayGaps) {
  const auto sim = Make(false);
  ASSERT_NE(sim, nullptr);
  const World& w = sim->world();
  std::set<int> heights_cm;
  int roads_with_gaps = 0, roads_without_curb = 0, roads_sampled = 0;
  for (int e = 0; e < static_cast<int>(w.map().graph().edges.size()); ++e) {
    const double length = w.map().graph().edges[e].length_m;
    if (length < 60) continue;
    std::set<int> along;
    for (double s = 15; s < length - 15; s += 0.5) {
      const double h = SidewalkHeight(w, e, s);
      if (std::isnan(h)) continue;
      EXPECT_GE(h, -1e-9);
      EXPECT_LE(h, 0.20 + 1e-9);
      along.insert(static_cast<int>(std::lround(h * 100)));
    }
    if (along.empty()) continue;
    ++roads_sampled;
    const int top = *along.rbegin();
    heights_cm.insert(top);
    roads_without_curb += top == 0;
    roads_with_gaps += top > 0 && along.count(0);
  }
  ASSERT_GT(roads_sampled, 10);
  EXPECT_GE(heights_cm.size(), 5u) << "curb heights differ between roads";
  EXPECT_GT(roads_with_gaps, roads_sampled / 3) << "driveways lower the curb";
  EXPECT_GE(roads_without_curb, 1);
}

// The oracle map is the old simulator: no distractors, a 15 cm curb everywhere, every object in
// the map at its true position.
TEST_F(WorldRealismTest, OracleMapRestoresTheOldWorldAndMap) {
  const auto sim = Make(true);
  ASSERT_NE(sim, nullptr);
  const World& w = sim->world();
  for (const LandmarkObject& o : w.objects()) EXPECT_FALSE(o.distractor) << o.tag;
  int sampled = 0;
  for (int e = 0; e < static_cast<int>(w.map().graph().edges.size()); ++e) {
    const double length = w.map().graph().edges[e].length_m;
    for (double s = 15; s < length - 15; s += 5) {
      const double h = SidewalkHeight(w, e, s);
      if (std::isnan(h)) continue;
      EXPECT_NEAR(h, 0.15, 1e-9);
      ++sampled;
    }
  }
  EXPECT_GT(sampled, 50);
  ASSERT_EQ(sim->given_landmarks().landmarks.size(), w.objects().size());
  for (const auto& l : sim->given_landmarks().landmarks) {
    EXPECT_NEAR((l.position - w.objects()[l.world_object].position - sim->corruption().shift).norm(), 0.0, 1e-9);
  }
  for (const auto& l : sim->world_landmarks()) EXPECT_TRUE(l.mapped);
  for (size_t k = 0; k < sim->given_roads().edges.size(); ++k) {
    EXPECT_DOUBLE_EQ(sim->given_roads().edges[k].width_m, w.map().graph().edges[k].width_m);
  }
}

}  // namespace
}  // namespace altpilot::sim
