#include "services/pilot/obstacle_memory.h"

#include <cmath>

#include <gtest/gtest.h>

#include "services/perception/bev.h"

namespace altpilot::pilot {
namespace {

// The BEV grid's shape (x −10..20, y −7.5..7.5, 0.1 m) with all of it road.
perception::Grid OpenRoad() {
  perception::Grid g;
  g.x_min = -10;
  g.y_min = -7.5;
  g.resolution_m = 0.1;
  g.rows = 300;
  g.cols = 150;
  g.data.assign(static_cast<size_t>(g.rows) * g.cols, 1.0f);
  for (int c = 0; c < g.cols; ++c) {
    g.at(0, c) = 0.0f;  // one edge row so the ESDF is not one class
  }
  return perception::ComputeEsdf(g);
}

float At(const perception::Grid& g, double x, double y) { return g.at(g.Row(x), g.Col(y)); }

TEST(ObstacleMemory, WhatWasSeenAheadIsBesideTheCarAfterItDroveOn) {
  ObstacleMemory memory;
  const perception::Grid road = OpenRoad();
  // A parked car's side seen 8 m ahead, 1.5 m to the right.
  std::vector<Eigen::Vector2f> side;
  for (double x = 7.0; x <= 11.5; x += 0.2) side.emplace_back(x, -1.5);
  memory.Add(side, 0.0);
  EXPECT_GT(memory.size(), 15u);
  // Driven 8 m on, the frame sees nothing there any more (the LiDAR's blind circle).
  for (int i = 0; i < 8; ++i) {
    memory.Move(geo::Pose2(1.0, 0.0, 0.0));
    memory.Add({}, 0.1 * (i + 1));
  }
  const perception::Grid fused = memory.Apply(road).value();
  EXPECT_LE(At(fused, 1.0, -1.5), 0.15f) << "the car's side is where it was seen";
  EXPECT_NEAR(At(fused, 1.0, -0.5), 1.0, 0.1) << "a meter from it";
  EXPECT_GT(At(fused, 1.0, 2.0), 3.0f) << "the other side stays open";
  // Turned 90° left in place: the car is now to the right behind.
  memory.Move(geo::Pose2(0.0, 0.0, M_PI / 2));
  const perception::Grid turned = memory.Apply(road).value();
  EXPECT_LE(At(turned, -1.5, -1.0), 0.15f);
}

TEST(ObstacleMemory, OldFarAndBrokenMemoriesAreForgotten) {
  ObstacleMemoryOptions o;
  o.max_age_s = 5.0;
  ObstacleMemory memory(o);
  const perception::Grid road = OpenRoad();
  memory.Add({{5.0f, 1.0f}}, 0.0);
  EXPECT_LT(At(memory.Apply(road).value(), 5.0, 1.0), 0.05f);
  memory.Add({}, 6.0);
  EXPECT_EQ(memory.size(), 0u) << "not seen again for longer than max_age_s";
  // Beyond apply_range_m it stays remembered but is not put into the frame (the frame sees it).
  memory.Add({{15.0f, 0.0f}}, 7.0);
  EXPECT_EQ(memory.size(), 1u);
  EXPECT_FALSE(memory.Apply(road));
  // Driven 40 m away from it: forgotten.
  memory.Move(geo::Pose2(-40.0, 0.0, 0.0));
  memory.Add({}, 8.0);
  EXPECT_EQ(memory.size(), 0u);
  // A broken odometry chain forgets everything; non-finite points are not kept.
  memory.Add({{3.0f, 0.0f}, {NAN, 1.0f}}, 9.0);
  EXPECT_EQ(memory.size(), 1u);
  memory.Move(geo::Pose2(NAN, 0.0, 0.0));
  EXPECT_EQ(memory.size(), 0u);
  // One point per cell however often it is seen.
  for (int i = 0; i < 100; ++i) memory.Add({{3.01f, 0.01f}}, 10.0 + 0.1 * i);
  EXPECT_EQ(memory.size(), 1u);
}

TEST(ObstacleMemory, BoundedAndUnchangedGridsPassThrough) {
  ObstacleMemoryOptions o;
  o.max_cells = 100;
  ASSERT_TRUE(ValidateObstacleMemoryOptions(o).ok());
  ObstacleMemory memory(o);
  std::vector<Eigen::Vector2f> many;
  for (int i = 0; i < 1000; ++i) many.emplace_back(0.2f * (i % 50), 0.2f * (i / 50) - 2.0f);
  memory.Add(many, 0.0);
  EXPECT_LE(memory.size(), 100u);
  // Points off the road (ESDF <= 0 there) change nothing: the same grid back.
  perception::Grid road = OpenRoad();
  ObstacleMemory off;
  off.Add({{-9.95f, 0.0f}}, 0.0);  // in the edge row
  EXPECT_FALSE(off.Apply(road)) << "the frame's grid stands";
  o.cell_m = 0;
  EXPECT_FALSE(ValidateObstacleMemoryOptions(o).ok());
}

}  // namespace
}  // namespace altpilot::pilot
