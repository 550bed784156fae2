// The pilot's configuration: the shipped file documents the defaults, and every mission key is
// read and validated.
#include <gtest/gtest.h>

#include "common/config.h"
#include "services/pilot/server/pilot_server.h"

namespace altpilot::pilot::server {
namespace {

TEST(PilotServerConfig, DeployFileGivesTheDefaults) {
  auto c = Config::Load(ALTPILOT_SOURCE_DIR "/deploy/config/pilot.yaml");
  ASSERT_TRUE(c.ok()) << c.status();
  auto from_file = PilotServerConfigFrom(*c);
  ASSERT_TRUE(from_file.ok()) << from_file.status();
  auto defaults = PilotServerConfigFrom(Config());
  ASSERT_TRUE(defaults.ok()) << defaults.status();
  const PilotConfig &a = from_file->pilot, &b = defaults->pilot;
  EXPECT_EQ(a.stage_deadline, b.stage_deadline);
  EXPECT_EQ(a.vehicle_deadline, b.vehicle_deadline);
  EXPECT_EQ(a.mission.arrival_radius_m, b.mission.arrival_radius_m);
  EXPECT_EQ(a.mission.arrival_offset_m, b.mission.arrival_offset_m);
  EXPECT_EQ(a.mission.max_drive_variance_m2, b.mission.max_drive_variance_m2);
  EXPECT_EQ(a.mission.uncertain_speed_m_s, b.mission.uncertain_speed_m_s);
  EXPECT_EQ(a.mission.replan_retry_m, b.mission.replan_retry_m);
  EXPECT_EQ(a.mission.max_localizing_m, b.mission.max_localizing_m);
}

TEST(PilotServerConfig, MissionKeysAreReadAndValidated) {
  auto c = Config::FromYaml("mission:\n  max_drive_variance_m2: 20\n  uncertain_speed_m_s: 2.5\n");
  ASSERT_TRUE(c.ok()) << c.status();
  auto p = PilotServerConfigFrom(*c);
  ASSERT_TRUE(p.ok()) << p.status();
  EXPECT_EQ(p->pilot.mission.max_drive_variance_m2, 20);
  EXPECT_EQ(p->pilot.mission.uncertain_speed_m_s, 2.5);
  for (const char* bad : {"mission:\n  uncertain_speed_m_s: 0\n", "mission:\n  arrival_offset_m: 0.1\n",
                          "mission:\n  max_drive_variance_m2: -1\n", "mission:\n  replan_retry_m: 5000\n"}) {
    auto b = Config::FromYaml(bad);
    ASSERT_TRUE(b.ok()) << bad;
    const auto s = PilotServerConfigFrom(*b).status();
    EXPECT_TRUE(absl::IsInvalidArgument(s)) << bad << ": " << s;
    EXPECT_NE(s.message().find("mission: "), std::string::npos) << s;
  }
}

}  // namespace
}  // namespace altpilot::pilot::server
