// A drive recorded as MCAP (`drive --record`), read back three ways: by an independent MCAP reader
// (Foxglove's @mcap/core in clients/dashboard/test/mcap_check.mjs: channels, schemas, counts,
// CRCs, Foxglove's schemas), by `altpilot replay` with the drive's method (the estimates must be
// the drive's, bit for bit) and with another method (its own metrics).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "clients/cli/mission_runner.h"
#include "clients/cli/stack.h"
#include "common/mcap/mcap.h"
#include "nlohmann/json.hpp"
#include "services/map/road_map.h"
#include "services/map/testing/osm_fixtures.h"
#include "services/map/town_generator.h"

namespace altpilot {
namespace {

using nlohmann::json;

// Runs `command`, returns its stdout's last line (stderr to `log`).
std::string LastLine(const std::string& command, int* rc) {
  const std::string out = map::testing::TempPath("recording_cmd.out");
  *rc = std::system((command + " > " + out + " 2>> " + map::testing::TempPath("recording_cmd.err")).c_str());
  std::ifstream in(out);
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  std::remove(out.c_str());
  return last;
}

TEST(RecordingTest, ADriveRecordedAsMcapReadsInFoxglovesReaderAndReplaysToTheSameEstimates) {
  const std::string town = map::testing::TempPath("recording_town.osm");
  map::TownOptions o;
  o.seed = 4;
  o.size_m = 300;
  o.oneway_street_fraction = 0.0;
  ASSERT_TRUE(map::WriteTownOsm(o, town).ok());
  const std::string file = map::testing::TempPath("recording.mcap");

  cli::MissionResult drive;
  {
    cli::StackOptions so;
    auto config = cli::LoadDeploymentConfig("", cli::OracleWorldOverrides());  // as `drive --oracle-world`
    ASSERT_TRUE(config.ok()) << config.status();
    so.config = *config;
    so.store_path = ":memory:";
    so.services.erase("goal_gateway");
    auto stack = cli::Stack::Start(so);
    ASSERT_TRUE(stack.ok()) << stack.status();
    cli::MissionSpec spec;
    spec.map_path = town;
    auto m = map::RoadMap::Load(town);
    ASSERT_TRUE(m.ok());
    spec.goal_xy = (*m)->index().Nearest({40, 30})->point;
    spec.min_route_m = 60;
    spec.seed = 3;
    spec.max_sim_s = 15;  // 150 ticks (~0.65 MB each: the LiDAR scan and the camera's features) is plenty
    spec.work_dir = map::testing::TempPath("recording_work");
    // The oracle world's localization overrides must travel with the file for replay to match.
    spec.oracle_world = true;
    spec.localization_overrides = cli::LocalizationOverrides(cli::OracleWorldOverrides());
    spec.record_path = file;
    std::ostringstream log;
    auto r = cli::RunMission(spec, **stack, log);
    ASSERT_TRUE(r.ok()) << r.status() << "\n" << log.str();
    std::printf("drive: %s, %llu ticks, %.1f s wall\n", r->state.c_str(), static_cast<unsigned long long>(r->ticks),
                r->wall_s);
    drive = *r;
    (*stack)->Shutdown();
  }
  ASSERT_GE(drive.ticks, 100u);
  EXPECT_GT(drive.recorded_messages, drive.ticks * 10);

  // Our own reader: the file is complete and every tick's frame is there.
  int frames = 0;
  auto info = mcap::ReadFile(file, [&](const mcap::Message& msg) {
    frames += msg.channel_id == 9;  // /vehicle/frame, the ninth channel the recorder opens
    return absl::OkStatus();
  });
  ASSERT_TRUE(info.ok()) << info.status();
  EXPECT_TRUE(info->have_summary);
  ASSERT_EQ(info->channels.at(9).topic, "/vehicle/frame");
  EXPECT_EQ(frames, static_cast<int>(drive.ticks));
  ASSERT_EQ(info->attachments.size(), 1u);
  EXPECT_EQ(info->attachments[0].name, "given_map.osm");

  // Foxglove's reader.
  const std::string dashboard = std::string(ALTPILOT_SOURCE_DIR) + "/clients/dashboard";
  ASSERT_EQ(std::system(("test -d " + dashboard + "/node_modules/@mcap/core").c_str()), 0)
      << "npm ci has not run in " << dashboard << " (the dashboard's build runs it)";
  int rc = 0;
  const std::string checked = LastLine("cd " + dashboard + " && node test/mcap_check.mjs " + file +
                                           " --expect-topics /tf,/lidar,/esdf,/particles,/estimate/pose,/truth/pose,"
                                           "/route,/trajectory,/vehicle/frame,/localization/estimate,/mission/status",
                                       &rc);
  ASSERT_EQ(rc, 0) << checked;
  const json c = json::parse(checked, nullptr, false);
  ASSERT_TRUE(c.is_object()) << checked;
  EXPECT_EQ(c["messages"].get<uint64_t>(), info->message_count);
  EXPECT_EQ(c["topics"]["/lidar"].get<int>(), frames);
  EXPECT_EQ(c["foxglove_schemas"].size(), 5u);

  // Replay with the drive's method: the same estimates, tick for tick, and the same score.
  const std::string altpilot = std::string(ALTPILOT_BINARY_DIR) + "/bin/altpilot";
  const json same = json::parse(LastLine(altpilot + " replay " + file + " --json", &rc), nullptr, false);
  ASSERT_EQ(rc, 0);
  ASSERT_TRUE(same.is_object());
  EXPECT_EQ(same["max_estimate_difference_m"].get<double>(), 0.0);
  EXPECT_EQ(same["ape_mean_m"].get<double>(), drive.ape_mean_m);
  EXPECT_EQ(same["ticks"].get<uint64_t>(), drive.ticks);
  EXPECT_EQ(same["frames"].get<int>(), frames);
  for (const char* key : {"distance_m", "converged_after_m", "wall_s"}) EXPECT_TRUE(same.contains(key)) << key;

  // Another method on the same frames: its own metrics, nothing to compare tick by tick.
  const json other =
      json::parse(LastLine(altpilot + " replay " + file + " --method maplite --json", &rc), nullptr, false);
  ASSERT_EQ(rc, 0);
  EXPECT_EQ(other["method"], "maplite");
  EXPECT_TRUE(other["max_estimate_difference_m"].is_null());
  EXPECT_EQ(other["ticks"].get<uint64_t>(), drive.ticks);
  EXPECT_GT(other["ape_mean_m"].get<double>(), 0.0);

  // A file that is not a recording is a clear error.
  LastLine(altpilot + " replay " + town, &rc);
  EXPECT_NE(rc, 0);
  std::remove(file.c_str());
  std::remove(town.c_str());
}

}  // namespace
}  // namespace altpilot
