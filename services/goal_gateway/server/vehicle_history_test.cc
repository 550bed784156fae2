#include "services/goal_gateway/server/vehicle_history.h"

#include <gtest/gtest.h>

#include <string>

namespace altpilot::goal_gateway::server {
namespace {

v1::MissionStatus Status(const std::string& mission, uint64_t tick, double distance_m,
                         v1::MissionState state = v1::MISSION_STATE_DRIVING) {
  v1::MissionStatus s;
  s.set_mission_id(mission);
  s.set_tick(tick);
  s.set_time_s(0.1 * static_cast<double>(tick));
  s.set_distance_m(distance_m);
  s.set_state(state);
  s.mutable_estimate()->mutable_pose()->mutable_pose()->set_x(distance_m);
  s.mutable_estimate()->set_position_variance_m2(4.0);
  s.mutable_estimate()->set_health(v1::LOCALIZED);
  s.set_has_truth(true);
  s.mutable_truth_pose()->set_x(distance_m + 3.0);
  s.set_truth_distance_m(distance_m);
  s.mutable_latency()->set_tick_ms(12.5);
  return s;
}

TEST(VehicleHistoryTest, KeepsTheTrackByDistanceAndEverySampleOfTheMission) {
  VehicleHistoryStore store;
  store.Add("car-1", Status("m-1", 0, 0, v1::MISSION_STATE_LOCALIZING));
  for (uint64_t t = 1; t <= 100; ++t) store.Add("car-1", Status("m-1", t, 0.25 * static_cast<double>(t)));
  store.Add("car-1", Status("m-1", 100, 25.0));  // the same tick again (a second stream) counts once
  auto h = store.Get("car-1", "");
  ASSERT_TRUE(h.ok()) << h.status();
  EXPECT_EQ(h->mission_id(), "m-1");
  EXPECT_EQ(h->samples_size(), 100);
  EXPECT_NEAR(h->samples(0).spread_m(), 2.0, 1e-12);
  EXPECT_NEAR(h->samples(0).error_m(), 3.0, 1e-12);
  EXPECT_EQ(h->samples(99).latency().tick_ms(), 12.5);
  // A point per meter driven: 0.25 m per tick over 25 m.
  EXPECT_GE(h->track_size(), 24);
  EXPECT_LE(h->track_size(), 26);
  EXPECT_EQ(h->truth_track_size(), h->track_size());
  // Not LOCALIZED: a sample, but no track point.
  v1::MissionStatus lost = Status("m-1", 101, 40.0);
  lost.mutable_estimate()->set_health(v1::LOST);
  store.Add("car-1", lost);
  EXPECT_EQ(store.Get("car-1", "")->track_size(), h->track_size());
  EXPECT_EQ(store.Get("car-1", "")->samples_size(), 101);
  ASSERT_EQ(h->states_size(), 2);  // LOCALIZING, then DRIVING
  EXPECT_EQ(h->states(1).state(), v1::MISSION_STATE_DRIVING);
  ASSERT_EQ(h->missions_size(), 1);
  EXPECT_EQ(h->missions(0).samples(), 100u);
}

TEST(VehicleHistoryTest, AnEndedMissionIsHandedOverOnceWithItsLastSample) {
  VehicleHistoryStore store;
  const absl::Time t0 = absl::FromUnixMillis(1700000000000);
  EXPECT_FALSE(store.Add("car-1", Status("m-1", 0, 0, v1::MISSION_STATE_LOCALIZING), t0).has_value());
  for (uint64_t t = 1; t <= 20; ++t) EXPECT_FALSE(store.Add("car-1", Status("m-1", t, 1.0 * t)).has_value());
  auto ended = store.Add("car-1", Status("m-1", 21, 21.0, v1::MISSION_STATE_ARRIVED));
  ASSERT_TRUE(ended.has_value());
  EXPECT_EQ(ended->history.mission_id(), "m-1");
  EXPECT_EQ(ended->history.samples_size(), 21);
  EXPECT_EQ(ended->history.state(), v1::MISSION_STATE_ARRIVED);
  EXPECT_EQ(ended->summary.state(), v1::MISSION_STATE_ARRIVED);
  EXPECT_EQ(ended->summary.samples(), 21u);
  EXPECT_DOUBLE_EQ(ended->summary.distance_m(), 21.0);
  EXPECT_EQ(ended->summary.started().seconds(), 1700000000);
  EXPECT_TRUE(ended->summary.kept());
  // The pilot keeps streaming the ended mission's status: handed over once only.
  EXPECT_FALSE(store.Add("car-1", Status("m-1", 22, 21.0, v1::MISSION_STATE_ARRIVED)).has_value());
  EXPECT_FALSE(store.Add("car-1", Status("m-1", 22, 21.0, v1::MISSION_STATE_ARRIVED)).has_value());
  auto next = store.Add("car-1", Status("m-2", 1, 0.0, v1::MISSION_STATE_CANCELLED));
  ASSERT_TRUE(next.has_value());
  EXPECT_EQ(next->summary.mission_id(), "m-2");
  const auto summaries = store.Summaries("car-1");
  ASSERT_EQ(summaries.size(), 2u);
  EXPECT_EQ(summaries[0].mission_id(), "m-2");
  EXPECT_TRUE(store.Summaries("car-9").empty());
}

TEST(VehicleHistoryTest, ALongMissionIsThinnedButStillCoversItsWholeLength) {
  VehicleHistoryStore store;
  const uint64_t n = 3 * VehicleHistoryStore::kMaxSamples;
  for (uint64_t t = 1; t <= n; ++t) store.Add("car-1", Status("m-1", t, 2.0 * static_cast<double>(t)));
  auto h = store.Get("car-1", "");
  ASSERT_TRUE(h.ok());
  EXPECT_LE(static_cast<size_t>(h->samples_size()), VehicleHistoryStore::kMaxSamples);
  EXPECT_LE(static_cast<size_t>(h->track_size()), VehicleHistoryStore::kMaxTrack);
  EXPECT_GT(static_cast<size_t>(h->samples_size()), VehicleHistoryStore::kMaxSamples / 4);
  EXPECT_EQ(h->samples(0).tick(), 1u);
  EXPECT_EQ(h->samples(h->samples_size() - 1).tick(), n);  // the newest is always kept
  EXPECT_DOUBLE_EQ(h->track(0).x(), 2.0);
  for (int i = 1; i < h->samples_size(); ++i) EXPECT_LT(h->samples(i - 1).tick(), h->samples(i).tick());
}

TEST(VehicleHistoryTest, RecentMissionsAreKeptAndTheOldestDropped) {
  VehicleHistoryStore store;
  EXPECT_TRUE(store.Get("car-1", "").ok());  // nothing yet: an empty history
  EXPECT_EQ(store.Get("car-1", "m-1").status().code(), absl::StatusCode::kNotFound);
  for (size_t m = 1; m <= VehicleHistoryStore::kMaxMissions + 2; ++m) {
    const std::string id = "m-" + std::to_string(m);
    for (uint64_t t = 1; t <= 5; ++t) store.Add("car-1", Status(id, t, static_cast<double>(t)));
    store.Add("car-1", Status(id, 6, 6.0, v1::MISSION_STATE_ARRIVED));
  }
  auto newest = store.Get("car-1", "");
  ASSERT_TRUE(newest.ok());
  EXPECT_EQ(newest->mission_id(), "m-" + std::to_string(VehicleHistoryStore::kMaxMissions + 2));
  EXPECT_EQ(newest->state(), v1::MISSION_STATE_ARRIVED);
  ASSERT_EQ(static_cast<size_t>(newest->missions_size()), VehicleHistoryStore::kMaxMissions);
  EXPECT_EQ(newest->missions(0).mission_id(), newest->mission_id());                  // newest first
  EXPECT_EQ(store.Get("car-1", "m-1").status().code(), absl::StatusCode::kNotFound);  // dropped
  auto third = store.Get("car-1", "m-3");
  ASSERT_TRUE(third.ok());
  EXPECT_EQ(third->samples_size(), 6);
  // A stale status of an older mission does not reopen it as the current one.
  store.Add("car-1", Status("m-3", 7, 7.0));
  EXPECT_EQ(store.Get("car-1", "")->mission_id(), newest->mission_id());
  // Statuses without a mission (the pilot idle) are not kept.
  store.Add("car-2", Status("", 1, 1.0));
  EXPECT_EQ(store.Get("car-2", "")->missions_size(), 0);
}

}  // namespace
}  // namespace altpilot::goal_gateway::server
