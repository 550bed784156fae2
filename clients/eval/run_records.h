#ifndef ALTPILOT_CLIENTS_EVAL_RUN_RECORDS_H_
#define ALTPILOT_CLIENTS_EVAL_RUN_RECORDS_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "clients/eval/eval_types.h"

// Run records on disk (DIR/runs.jsonl), so that the shards of one evaluation, run on different
// machines, can be merged into the tables of the whole (`altpilot eval merge`). Every value is
// written so that it reads back bit-identical (trace values are already rounded to
// kTraceResolution), hence the merged results.csv, tables.md and report.html are exactly those of
// one unsharded run.
namespace altpilot::eval {

inline constexpr const char* kRunRecordsFile = "runs.jsonl";

// Which part of which evaluation a runs.jsonl holds.
struct ShardInfo {
  int shard_index = 1;     // 1-based
  int shard_count = 1;
  int total_runs = 0;      // of the whole evaluation
  std::string fingerprint;  // PlanFingerprint of the whole run list
};

// A hash (16 hex digits) of the run list: maps, methods, modes, conditions, scenarios and seeds
// in order. Shards of one evaluation have the same; any change to the command gives another.
std::string PlanFingerprint(const std::vector<RunSpec>& runs);

// One JSON object per line: the ShardInfo, then one record per line (with its trace).
std::string RunRecordsJsonl(const ShardInfo& info, const std::vector<RunRecord>& records);
absl::Status WriteRunRecords(const ShardInfo& info, const std::vector<RunRecord>& records, const std::string& dir);

struct ShardRecords {
  ShardInfo info;
  std::vector<RunRecord> records;
};
// INVALID_ARGUMENT naming the line when the text is not a runs.jsonl.
absl::StatusOr<ShardRecords> ParseRunRecords(const std::string& text);
// DIR/runs.jsonl; NOT_FOUND when there is none.
absl::StatusOr<ShardRecords> ReadRunRecords(const std::string& dir);

// The records of the whole evaluation in plan order, from its shards (any order). Refused
// (FAILED_PRECONDITION) when the shards are of different evaluations, overlap, or miss runs (the
// error says how many and which shards were given).
absl::StatusOr<std::vector<RunRecord>> MergeShards(const std::vector<ShardRecords>& shards);

}  // namespace altpilot::eval

#endif  // ALTPILOT_CLIENTS_EVAL_RUN_RECORDS_H_
