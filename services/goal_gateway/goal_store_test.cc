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

}  // namespace
}  // namespace altpilot::goal_gateway
