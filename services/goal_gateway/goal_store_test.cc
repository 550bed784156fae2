#include "services/goal_gateway/goal_store.h"

#include <gtest/gtest.h>

#include "services/map/testing/osm_fixtures.h"

namespace altpilot::goal_gateway {
namespace {

TEST(GoalStore, AnAcknowledgedPutSurvivesReopening) {
  const std::string path = map::testing::TempPath("goals.db");
  std::remove(path.c_str());
  const StoredGoal g{GoalStore::NewId(), "car-1", "m-3", 2, 1700000000000, std::string("\x01\x00\x02", 3)};
  {
    auto s = GoalStore::Open(path);
    ASSERT_TRUE(s.ok()) << s.status();
    ASSERT_TRUE((*s)->Put(g).ok());
  }
  auto s = GoalStore::Open(path);
  ASSERT_TRUE(s.ok());
  auto back = (*s)->Get(g.id);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->vehicle_id, "car-1");
  EXPECT_EQ(back->mission_id, "m-3");
  EXPECT_EQ(back->state, 2);
  EXPECT_EQ(back->created_ms, 1700000000000);
  EXPECT_EQ(back->payload, g.payload);
  EXPECT_EQ(*(*s)->Count(), 1);
  EXPECT_EQ((*s)->Get("g_unknown").status().code(), absl::StatusCode::kNotFound);
}

TEST(GoalStore, IdsAreDistinctAndAnUnopenablePathIsAnError) {
  EXPECT_NE(GoalStore::NewId(), GoalStore::NewId());
  EXPECT_EQ(GoalStore::NewId().size(), 18u);
  EXPECT_FALSE(GoalStore::Open("/nonexistent-dir/goals.db").ok());
}

TEST(GoalStore, ListsAVehiclesMissionGoalsNewestFirst) {
  auto s = GoalStore::Open(":memory:");
  ASSERT_TRUE(s.ok()) << s.status();
  ASSERT_TRUE((*s)->Put({"g_1", "car-1", "m-1", 2, 1000, "a"}).ok());
  ASSERT_TRUE((*s)->Put({"g_2", "car-1", "", 1, 2000, "b"}).ok());  // needed a choice: no mission
  ASSERT_TRUE((*s)->Put({"g_3", "car-2", "m-9", 2, 3000, "c"}).ok());
  ASSERT_TRUE((*s)->Put({"g_4", "car-1", "m-2", 2, 4000, "d"}).ok());
  auto goals = (*s)->GoalsOf("car-1", 10);
  ASSERT_TRUE(goals.ok()) << goals.status();
  ASSERT_EQ(goals->size(), 2u);
  EXPECT_EQ((*goals)[0].mission_id, "m-2");
  EXPECT_EQ((*goals)[1].mission_id, "m-1");
  EXPECT_EQ((*goals)[1].payload, "a");
  EXPECT_EQ((*s)->GoalsOf("car-1", 1)->size(), 1u);
  EXPECT_TRUE((*s)->GoalsOf("car-7", 10)->empty());
}

TEST(GoalStore, EndedMissionsSurviveReopeningAndOnlyTheNewestAreKept) {
  const std::string path = map::testing::TempPath("missions.db");
  std::remove(path.c_str());
  const int n = GoalStore::kKeptMissions + 5;
  {
    auto s = GoalStore::Open(path);
    ASSERT_TRUE(s.ok()) << s.status();
    for (int i = 0; i < n; ++i) {
      const std::string id = "m-" + std::to_string(i);
      ASSERT_TRUE((*s)->PutMission({"car-1", id, 1000 + i, "summary " + id, std::string(1000, 'h')}).ok());
    }
    ASSERT_TRUE((*s)->PutMission({"car-2", "m-0", 5, "other car", "x"}).ok());
    // Written again (the same mission's end seen twice): replaced, not doubled.
    ASSERT_TRUE((*s)->PutMission({"car-1", "m-104", 1104, "summary again", "y"}).ok());
  }
  auto s = GoalStore::Open(path);
  ASSERT_TRUE(s.ok()) << s.status();
  auto listed = (*s)->MissionsOf("car-1", 1000);
  ASSERT_TRUE(listed.ok()) << listed.status();
  ASSERT_EQ(listed->size(), static_cast<size_t>(GoalStore::kKeptMissions));
  EXPECT_EQ(listed->front().mission_id, "m-104");
  EXPECT_EQ(listed->front().summary, "summary again");
  EXPECT_TRUE(listed->front().history.empty());  // listing does not read the histories
  EXPECT_EQ(listed->back().mission_id, "m-5");
  auto one = (*s)->GetMission("car-1", "m-50");
  ASSERT_TRUE(one.ok()) << one.status();
  EXPECT_EQ(one->history, std::string(1000, 'h'));
  EXPECT_EQ(one->ended_ms, 1050);
  EXPECT_EQ((*s)->GetMission("car-1", "m-0").status().code(), absl::StatusCode::kNotFound);  // trimmed
  EXPECT_EQ((*s)->GetMission("car-2", "m-0")->summary, "other car");  // per vehicle
}

}  // namespace
}  // namespace altpilot::goal_gateway
