#include "clients/eval/scenarios.h"

#include <gtest/gtest.h>

#include "clients/eval/eval_types.h"
#include "services/map/testing/osm_fixtures.h"
#include "services/map/town_generator.h"

namespace altpilot::eval {
namespace {

std::shared_ptr<const map::RoadMap> Town() {
  static std::shared_ptr<const map::RoadMap> town = [] {
    map::TownOptions t;
    t.seed = 3;
    t.size_m = 600;
    const std::string p = map::testing::TempPath("eval_scenarios_town.osm");
    EXPECT_TRUE(map::WriteTownOsm(t, p).ok());
    auto m = map::RoadMap::Load(p);
    EXPECT_TRUE(m.ok()) << m.status();
    return m.ok() ? *m : nullptr;
  }();
  return town;
}

TEST(Scenarios, RoutesMeetTheBoundsAndGoalsAreClassified) {
  ScenarioOptions o;
  auto s = MakeScenarios(Town(), 4, 7, o);
  ASSERT_TRUE(s.ok()) << s.status();
  ASSERT_EQ(s->size(), 4u);
  int near = 0;
  for (const Scenario& sc : *s) {
    EXPECT_GE(sc.route_length_m, o.min_route_m);
    EXPECT_LE(sc.route_length_m, o.max_route_m);
    EXPECT_GE(sc.intersections, o.min_intersections);
    EXPECT_GT(sc.route.size(), 100u);
    EXPECT_LT((sc.route.back() - sc.goal).norm(), 1.0);
    EXPECT_EQ(sc.goal_category == kNearIntersection, sc.goal_to_intersection_m <= o.near_intersection_m);
    near += sc.goal_category == kNearIntersection;
  }
  EXPECT_EQ(near, 2) << "a town has both kinds of goal: they alternate";
}

TEST(Scenarios, TheSameSeedGivesTheSameScenarios) {
  auto a = MakeScenarios(Town(), 3, 11), b = MakeScenarios(Town(), 3, 11), c = MakeScenarios(Town(), 3, 12);
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  bool differs = false;
  for (size_t i = 0; i < a->size(); ++i) {
    EXPECT_EQ((*a)[i].start.translation(), (*b)[i].start.translation());
    EXPECT_EQ((*a)[i].goal, (*b)[i].goal);
    differs |= (*a)[i].goal != (*c)[i].goal;
  }
  EXPECT_TRUE(differs);
}

TEST(Scenarios, ImpossibleBoundsAreReported) {
  ScenarioOptions o;
  o.min_route_m = 50000;
  o.max_route_m = 60000;
  auto s = MakeScenarios(Town(), 2, 1, o);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.status().code(), absl::StatusCode::kNotFound);
  EXPECT_NE(s.status().message().find("longest route"), std::string::npos) << s.status();
  EXPECT_EQ(MakeScenarios(Town(), 0, 1).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(MakeScenarios(nullptr, 1, 1).status().code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace altpilot::eval
