#include "services/map/walk_network.h"

#include <cmath>

#include <gtest/gtest.h>

#include "services/map/road_map.h"
#include "services/map/testing/osm_fixtures.h"

namespace altpilot::map {
namespace {

// A street along y = 0 and, north of it, a park: a fence (no way) between the street and the
// memorial at (100, 80); the park's footway leaves the street at x = 300 and runs back west to
// the memorial. The walk is along the footway, not the straight 80 m across the fence.
class WalkNetworkTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    testing::OsmFixture f;
    auto street = f.Road(0, 0, 400, 0, {{"highway", "residential"}});
    const int64_t gate = street[15];  // (300, 0): the road's node where the footway starts
    const int64_t corner = f.Node(300, 80);
    const int64_t end = f.Node(90, 80);
    f.Way({gate, corner, end}, {{"highway", "footway"}});
    f.Road(-50, 500, 50, 500, {{"highway", "footway"}});  // a path far from any road
    const std::string path = testing::TempPath("walk_network.osm");
    ASSERT_TRUE(f.Write(path).ok());
    auto m = RoadMap::Load(path);
    std::remove(path.c_str());
    ASSERT_TRUE(m.ok()) << m.status();
    map_ = new std::shared_ptr<const RoadMap>(*m);
    base_ = new geo::LatLon{f.base_lat(), f.base_lon()};
  }
  static void TearDownTestSuite() {
    delete map_;
    delete base_;
  }
  // The fixture's meters east/north of its base (equirectangular, as the fixture) in the map frame.
  static Eigen::Vector2d At(double east, double north) {
    return (*map_)->projection().ToMap(
        {base_->lat + north / 111320.0, base_->lon + east / (111320.0 * std::cos(base_->lat * M_PI / 180))});
  }
  static std::shared_ptr<const RoadMap>* map_;
  static geo::LatLon* base_;
};
std::shared_ptr<const RoadMap>* WalkNetworkTest::map_ = nullptr;
geo::LatLon* WalkNetworkTest::base_ = nullptr;

TEST_F(WalkNetworkTest, APlaceInAParkIsReachedAlongItsFootway) {
  const WalkNetwork& w = (*map_)->walks();
  EXPECT_GT(w.points(), 40u);
  auto walk = w.WalkToRoad(At(100, 80), 40, 1000);
  ASSERT_TRUE(walk.has_value());
  // Onto the footway beside the memorial, 200 m east along it, 80 m south to the street (the
  // straight line to the street is 80 m); the fixture's and the map's projections differ by a few m.
  EXPECT_NEAR(walk->walk_m, 200 + 80, 6.0);
  EXPECT_NEAR((walk->road_point - At(300, 0)).norm(), 0.0, 6.0);
}

TEST_F(WalkNetworkTest, NoWayNearOrNoRoadWithinTheLimitIsNoWalk) {
  const WalkNetwork& w = (*map_)->walks();
  EXPECT_FALSE(w.WalkToRoad(At(100, 200), 40, 1000).has_value());  // nothing walkable within 40 m
  EXPECT_FALSE(w.WalkToRoad(At(0, 500), 40, 5000).has_value());    // a path that joins no road
  EXPECT_FALSE(w.WalkToRoad(At(100, 80), 40, 200).has_value());    // the walk is 300 m
  EXPECT_FALSE(w.WalkToRoad(Eigen::Vector2d(NAN, 0), 40, 1000).has_value());
  // On the street itself: no walk.
  auto beside = w.WalkToRoad(At(50, 0), 40, 1000);
  ASSERT_TRUE(beside.has_value());
  EXPECT_LT(beside->walk_m, 6.0);
}

}  // namespace
}  // namespace altpilot::map
