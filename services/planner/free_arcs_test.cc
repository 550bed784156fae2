#include "services/planner/free_arcs.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

namespace altpilot::planner {
namespace {

// A straight road along +x, |y| < half_width, with optional box obstacles: clearance = distance
// to the nearest edge or box (negative inside).
struct Box {
  double x0, x1, y0, y1;
};
ClearanceFn Road(double half_width, std::vector<Box> boxes = {}) {
  return [half_width, boxes](const Eigen::Vector2d& p) {
    double c = half_width - std::abs(p.y());
    for (const Box& b : boxes) {
      const double dx = std::max({b.x0 - p.x(), 0.0, p.x() - b.x1});
      const double dy = std::max({b.y0 - p.y(), 0.0, p.y() - b.y1});
      const double outside = std::hypot(dx, dy);
      const double inside = std::min({p.x() - b.x0, b.x1 - p.x(), p.y() - b.y0, b.y1 - p.y()});
      c = std::min(c, outside > 0 ? outside : -inside);
    }
    return c;
  };
}

// The least clearance of the body's rectangle swept along the arc (sampled on its outline).
double SweptClearance(const geo::Pose2& pose, const Arc& arc, const ClearanceFn& clearance, const ArcOptions& o) {
  double worst = 1e9;
  const double k = arc.curvature_1_m;
  for (double s = 0.0; s <= arc.free_m + 1e-9; s += o.step_m) {
    const geo::Pose2 at = std::abs(k) < 1e-9 ? pose * geo::Pose2(s, 0.0, 0.0)
                                             : pose * geo::Pose2(std::sin(k * s) / k, (1.0 - std::cos(k * s)) / k, k * s);
    for (double x = -o.rear_m; x <= o.front_m + 1e-9; x += 0.1) {
      for (double y : {-o.width_m / 2, o.width_m / 2}) worst = std::min(worst, clearance(at * Eigen::Vector2d(x, y)));
    }
  }
  return worst;
}

TEST(FreeArcs, OnAnOpenRoadTheArcGoesStraightToTheTarget) {
  const ArcOptions o;
  ASSERT_TRUE(ValidateArcOptions(o).ok());
  const auto arc = ChooseArc(geo::Pose2(), Road(3.5), {6.0, 0.0}, o);
  ASSERT_TRUE(arc);
  EXPECT_NEAR(arc->curvature_1_m, 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(arc->free_m, o.length_m);
  EXPECT_NEAR(arc->miss_m, 0.0, 1e-9);
  // A target to the left: a left turn; in a map frame, the same arc turned with the pose.
  const ClearanceFn open = [](const Eigen::Vector2d&) { return 3.0; };
  const auto left = ChooseArc(geo::Pose2(), open, {6.0, 1.5}, o);
  ASSERT_TRUE(left);
  EXPECT_GT(left->curvature_1_m, 0.0);
  const geo::Pose2 pose(100.0, 50.0, M_PI / 2);
  const auto turned = ChooseArc(pose, open, pose * Eigen::Vector2d(6.0, 1.5), o);
  ASSERT_TRUE(turned);
  EXPECT_NEAR(turned->curvature_1_m, left->curvature_1_m, 1e-9);
}

TEST(FreeArcs, AParkedCarOnTheTargetsLineIsPassedNotHit) {
  ArcOptions o;
  // A 7 m road; a parked car on the right edge from 6 m ahead, its inner side 0.5 m right of the
  // car's axis; the target (a route centerline a meter off) runs through it.
  const ClearanceFn road = Road(3.5, {{6.0, 10.5, -3.5, -0.5}});
  const auto arc = ChooseArc(geo::Pose2(), road, {6.0, -1.0}, o);
  ASSERT_TRUE(arc);
  EXPECT_GT(arc->curvature_1_m, 0.0) << "steers left, away from the parked car";
  EXPECT_GE(SweptClearance(geo::Pose2(), *arc, road, o), 0.0) << "the body never touches it";
  // The straight arc would: it is not driven.
  ArcOptions straight = o;
  straight.arcs = 1;
  const auto blocked = ChooseArc(geo::Pose2(), road, {6.0, -1.0}, straight);
  ASSERT_TRUE(blocked) << "clear for more than min_free_m before it";
  EXPECT_LT(blocked->free_m, 6.0 - o.front_m);
}

TEST(FreeArcs, NoArcThroughAGapNarrowerThanTheCarAndTheCreepBrakesShortOfABlock) {
  const ArcOptions o;
  // A wall across the road 3 m ahead of the front bumper: every arc ends there.
  EXPECT_FALSE(ChooseArc(geo::Pose2(), Road(3.5, {{o.front_m + 1.0, 20, -3.5, 3.5}}), {8.0, 0.0}, o));
  // A gap of 1.6 m between two cars: none.
  EXPECT_FALSE(ChooseArc(geo::Pose2(), Road(3.5, {{3, 10, -3.5, -0.8}, {3, 10, 0.8, 3.5}}), {8.0, 0.0}, o));
  // Blocked 4 m ahead of the bumper: driven, braked to a stop short of it.
  const ClearanceFn road = Road(3.5, {{o.front_m + 4.0, 20, -3.5, 3.5}});
  const auto arc = ChooseArc(geo::Pose2(), road, {8.0, 0.0}, o);
  ASSERT_TRUE(arc);
  EXPECT_LT(arc->free_m, 4.0);
  EXPECT_LT(ArcSpeed(*arc, 3.0, 1.0, 0.5, o), 3.0);
  EXPECT_NEAR(ArcSpeed(*arc, 3.0, 1.0, 0.5, o), std::sqrt(2.0 * 1.0 * (arc->free_m - 0.5)), 1e-9);
  // Where the arc is blocked no farther than stop_short_m: standing.
  Arc close = *arc;
  close.free_m = 0.4;
  EXPECT_EQ(ArcSpeed(close, 3.0, 1.0, 0.5, o), 0.0);
  // Clear all the way: not braked.
  Arc open = *arc;
  open.free_m = o.length_m;
  EXPECT_EQ(ArcSpeed(open, 3.0, 1.0, 0.5, o), 3.0);
}

TEST(FreeArcs, ACarAlreadyTooCloseMayDriveAwayButNotCloser) {
  const ArcOptions o;
  // The car's right side 0.1 m from a wall along the road: short of its margin.
  const ClearanceFn road = [](const Eigen::Vector2d& p) { return std::min(1.025 + p.y(), 6.0 - p.y()); };
  const auto arc = ChooseArc(geo::Pose2(), road, {6.0, -1.0}, o);
  ASSERT_TRUE(arc) << "not stuck forever";
  EXPECT_GE(SweptClearance(geo::Pose2(), *arc, road, o), 0.1 - o.start_tolerance_m - 0.05)
      << "on or away from the wall, not into it";
  // Unknown clearance (off the grid) blocks nothing, nor does a missing map.
  EXPECT_TRUE(ChooseArc(geo::Pose2(), [](const Eigen::Vector2d&) { return NAN; }, {6.0, 0.0}, o));
  EXPECT_TRUE(ChooseArc(geo::Pose2(), nullptr, {6.0, 0.0}, o));
}

TEST(FreeArcs, OptionsAreValidated) {
  ArcOptions o;
  o.width_m = 0;
  EXPECT_FALSE(ValidateArcOptions(o).ok());
  o = {};
  o.margin_m = NAN;
  EXPECT_FALSE(ValidateArcOptions(o).ok());
  o = {};
  o.outline_step_m = 0;
  EXPECT_FALSE(ValidateArcOptions(o).ok());
  o = {};
  o.step_m = 20;
  EXPECT_FALSE(ValidateArcOptions(o).ok());
}

}  // namespace
}  // namespace altpilot::planner
