// The collision sensor: the body's footprint against objects and buildings, and the simulator's
// count of contacts.
#include "services/sim/collision.h"

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "services/map/testing/osm_fixtures.h"
#include "services/sim/simulator.h"

namespace altpilot::sim {
namespace {

using map::testing::OsmFixture;
using map::testing::TempPath;

// An 8 m wide road along x (y = 0), a building north of it (x 10..30, y 10..20).
void WriteStreet(const std::string& path) {
  OsmFixture f(48.2, 15.0);
  f.Road(-100, 0, 100, 0, {{"highway", "residential"}, {"width", "8"}});
  const auto a = f.Node(10, 10), b = f.Node(30, 10), c = f.Node(30, 20), d = f.Node(10, 20);
  f.Way({a, b, c, d, a}, {{"building", "yes"}, {"building:levels", "4"}});
  ASSERT_TRUE(f.Write(path).ok());
}

LandmarkObject Bench(Eigen::Vector2d at) {
  LandmarkObject o;
  o.tag = "bench";
  o.position = at;
  Primitive seat;
  seat.shape = Primitive::Shape::kBox;
  seat.half_extent = {0.9, 0.25};
  seat.z_max = 0.8;
  o.parts = {seat};
  return o;
}

std::unique_ptr<World> Street(std::vector<LandmarkObject> objects) {
  const std::string path = TempPath("collision_street.osm");
  WriteStreet(path);
  auto m = map::RoadMap::Load(path);
  std::remove(path.c_str());
  EXPECT_TRUE(m.ok()) << m.status();
  if (!m.ok()) return nullptr;
  auto w = World::Build(*m, {}, std::move(objects));
  EXPECT_TRUE(w.ok()) << w.status();
  return w.ok() ? std::move(*w) : nullptr;
}

TEST(Collision, TheFootprintMeetsWhatStandsInIt) {
  // Objects stand where they are given; this bench is on the road, 3 m ahead of the rear axle at
  // the origin (its seat spans x 2.1..3.9), and a second one 3 m to the left of the centerline.
  auto world = Street({Bench({3, 0}), Bench({-30, 3})});
  ASSERT_TRUE(world);
  const double y0 = world->map().graph().edges[0].polyline[0].y();
  const VehicleOptions car;  // 4.6 x 1.85 m, rear end 0.95 m behind the axle: front at +3.65 m
  EXPECT_FALSE(FindCollision(*world, geo::Pose2(-20, y0, 0), car)) << "an empty road";
  EXPECT_FALSE(FindCollision(*world, geo::Pose2(-2, y0, 0), car)) << "front bumper at 1.65 m, the bench at 2.1 m";
  auto hit = FindCollision(*world, geo::Pose2(0, y0, 0), car);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->what, "bench");
  EXPECT_EQ(hit->object, 0);
  EXPECT_TRUE(FindCollision(*world, geo::Pose2(6, y0, M_PI), car)) << "backing the rear end into it";
  // Passing the second bench (seat y 2.75..3.25 from the centerline): the left edge at 0.925 m
  // clears it, shifted 2 m left it does not.
  EXPECT_FALSE(FindCollision(*world, geo::Pose2(-31, y0, 0), car));
  hit = FindCollision(*world, geo::Pose2(-31, y0 + 2.0, 0), car);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->object, 1);
  // Heading north toward the building's wall at y = 10 (curbs and sidewalks are not obstacles).
  EXPECT_FALSE(FindCollision(*world, geo::Pose2(20, y0 + 5.5, M_PI / 2), car)) << "front at 9.15 m";
  hit = FindCollision(*world, geo::Pose2(20, y0 + 7, M_PI / 2), car);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->what, "a building");
  EXPECT_TRUE(FindCollision(*world, geo::Pose2(20, y0 + 15, 0.3), car)) << "inside the building";
  EXPECT_FALSE(FindCollision(*world, geo::Pose2(NAN, 0, 0), car));
}

TEST(Collision, TheSimulatorSensesAndCountsContacts) {
  const std::string path = TempPath("collision_sim.osm");
  WriteStreet(path);
  Scenario s;
  s.map_path = path;
  s.start = geo::Pose2(20, 0, M_PI / 2);  // on the road, facing the building 10 m north
  s.camera_enabled = false;
  s.odometry = OdometryOptions::Perfect();
  auto sim = Simulator::Create(s);
  std::remove(path.c_str());
  ASSERT_TRUE(sim.ok()) << sim.status();
  ControlCommand go;
  go.throttle = 0.5;
  double front_at_contact = -1;
  uint32_t seen = 0;
  for (int i = 0; i < 100 && front_at_contact < 0; ++i) {
    auto frame = (*sim)->Step(go, 0.1);
    ASSERT_TRUE(frame.ok()) << frame.status();
    seen = frame->collisions;
    if (!frame->collision.empty()) {
      EXPECT_EQ(frame->collision, "a building");
      EXPECT_EQ(frame->collisions, 1u);
      front_at_contact = (*sim)->truth().pose.y() + 3.65;
    } else {
      EXPECT_EQ(frame->collisions, 0u);
    }
  }
  ASSERT_GT(front_at_contact, 0) << "drove 10 s at the wall without touching it";
  EXPECT_GT(front_at_contact, 10.0) << "the front bumper reached the wall (y = 10)";
  EXPECT_LT(front_at_contact, 12.0);
  // Through the wall (no contact physics): the same contact, not a new one, while it lasts.
  auto frame = (*sim)->Step(go, 0.1);
  ASSERT_TRUE(frame.ok());
  EXPECT_EQ(frame->collision, "a building");
  EXPECT_EQ(frame->collisions, seen);
  // Set down on the road elsewhere: clear, and the count stands.
  ASSERT_TRUE((*sim)->Teleport(geo::Pose2(-50, 0, 0)).ok());
  frame = (*sim)->Step(ControlCommand{}, 0.1);
  ASSERT_TRUE(frame.ok());
  EXPECT_TRUE(frame->collision.empty());
  EXPECT_EQ(frame->collisions, 1u);
  // A second run at the wall from the road, more than 5 m away: a second collision.
  ASSERT_TRUE((*sim)->Teleport(geo::Pose2(20, 0, M_PI / 2)).ok());
  for (int i = 0; i < 100 && frame->collision.empty(); ++i) {
    frame = (*sim)->Step(go, 0.1);
    ASSERT_TRUE(frame.ok());
  }
  EXPECT_EQ(frame->collision, "a building");
  EXPECT_EQ(frame->collisions, 2u);
}

TEST(Collision, TheFootprintIsValidated) {
  VehicleOptions o;
  o.width_m = 0;
  EXPECT_FALSE(ValidateVehicleOptions(o).ok());
  o = {};
  o.rear_overhang_m = 5;
  EXPECT_FALSE(ValidateVehicleOptions(o).ok());
  o = {};
  o.length_m = NAN;
  EXPECT_FALSE(ValidateVehicleOptions(o).ok());
  EXPECT_TRUE(ValidateVehicleOptions(VehicleOptions{}).ok());
}

}  // namespace
}  // namespace altpilot::sim
