#include "clients/eval/run_records.h"

#include <gtest/gtest.h>

#include "clients/eval/report.h"

namespace altpilot::eval {
namespace {

RunRecord Record(int index, double ape) {
  RunRecord r;
  r.spec = {"town.osm", "/maps/town.osm", "altpilot", kModeOpenLoop, {10, 0, 0, 0, 2.5}, 1, 1001, index};
  r.goal_category = kNearIntersection;
  r.route_length_m = 412.25;
  r.distance_m = 405.125;
  r.ape_m = ape;
  r.ape_median_m = ape / 3.0;  // not a short decimal: must still read back exactly
  r.inside_95_pct = 87.5;
  r.confident_wrong_ticks = 3;
  r.converged = index % 2 == 0;
  if (*r.converged) r.converge_m = 31.7;
  r.went_lost = index == 1;
  r.wall_s = 12.3;
  r.trace = {{0.5, 1.25, 2.125, 1.5, 2.0, 0.901, 0.333}, {1.0, 2.0, 3.0, 2.5, 3.25, 0.559, 0.25}};
  return r;
}

TEST(RunRecords, ReadBackBitIdentical) {
  std::vector<RunRecord> records = {Record(0, 1.1), Record(1, 2.0 / 7.0)};
  records[0].reason = "stopped 0.3 m from the goal (estimate)";
  const ShardInfo info{1, 1, 2, "0123456789abcdef"};
  const std::string text = RunRecordsJsonl(info, records);
  auto back = ParseRunRecords(text);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->info.fingerprint, info.fingerprint);
  ASSERT_EQ(back->records.size(), 2u);
  EXPECT_EQ(RunRecordsJsonl(back->info, back->records), text);
  EXPECT_EQ(*back->records[1].ape_median_m, *records[1].ape_median_m);
  EXPECT_EQ(back->records[0].reason, records[0].reason);
  // Records written before the mission's reason was kept read back with an empty one.
  std::string old = text;
  const std::string key = "\"reason\":\"\",";
  ASSERT_NE(old.find(key), std::string::npos);
  old.erase(old.find(key), key.size());
  auto old_back = ParseRunRecords(old);
  ASSERT_TRUE(old_back.ok()) << old_back.status();
  EXPECT_EQ(old_back->records[1].reason, "");
  EXPECT_EQ(TablesMarkdown(back->records), TablesMarkdown(records));
  EXPECT_EQ(ReportHtml(back->records), ReportHtml(records));
  EXPECT_FALSE(ParseRunRecords("{\"x\": 1}\n").ok());
  EXPECT_FALSE(ParseRunRecords(text.substr(0, text.rfind('{'))).ok()) << "a truncated file is refused";
}

TEST(RunRecords, MergeRestoresPlanOrderAndRefusesGapsOverlapsAndStrangers) {
  const std::vector<RunRecord> all = {Record(0, 1), Record(1, 2), Record(2, 3)};
  ShardRecords a{{1, 2, 3, "f"}, {all[0], all[2]}}, b{{2, 2, 3, "f"}, {all[1]}};
  auto merged = MergeShards({b, a});
  ASSERT_TRUE(merged.ok()) << merged.status();
  ASSERT_EQ(merged->size(), 3u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ((*merged)[i].spec.index, i);
  EXPECT_EQ(TablesMarkdown(*merged), TablesMarkdown(all));
  EXPECT_EQ(MergeShards({a}).status().code(), absl::StatusCode::kFailedPrecondition) << "a shard is missing";
  EXPECT_EQ(MergeShards({a, a, b}).status().code(), absl::StatusCode::kFailedPrecondition) << "overlap";
  ShardRecords other = b;
  other.info.fingerprint = "g";
  EXPECT_EQ(MergeShards({a, other}).status().code(), absl::StatusCode::kFailedPrecondition);
}

TEST(RunRecords, FingerprintChangesWithTheRunList) {
  std::vector<RunSpec> runs = {Record(0, 1).spec, Record(1, 1).spec};
  const std::string f = PlanFingerprint(runs);
  EXPECT_EQ(f.size(), 16u);
  EXPECT_EQ(PlanFingerprint(runs), f);
  runs[1].seed = 1002;
  EXPECT_NE(PlanFingerprint(runs), f);
}

}  // namespace
}  // namespace altpilot::eval
