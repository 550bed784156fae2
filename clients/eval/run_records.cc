#include "clients/eval/run_records.h"

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "common/atomic_file.h"
#include "nlohmann/json.hpp"

namespace altpilot::eval {
namespace {

using nlohmann::json;

constexpr int kFormat = 1;

void PutOptional(json& j, const char* key, const std::optional<double>& v) {
  if (v) j[key] = *v;
}
std::optional<double> GetOptional(const json& j, const char* key) {
  const auto it = j.find(key);
  if (it == j.end() || it->is_null()) return std::nullopt;
  return it->get<double>();
}

// The record's optional metrics, by name (one list for writing and reading).
struct NamedMetric {
  const char* key;
  std::optional<double> RunRecord::*field;
};
constexpr NamedMetric kMetrics[] = {
    {"ape_m", &RunRecord::ape_m},
    {"ape_median_m", &RunRecord::ape_median_m},
    {"max_error_m", &RunRecord::max_error_m},
    {"inside_95_pct", &RunRecord::inside_95_pct},
    {"confident_wrong_ticks", &RunRecord::confident_wrong_ticks},
    {"recall_at_1", &RunRecord::recall_at_1},
    {"recall_at_3", &RunRecord::recall_at_3},
    {"recall_at_5", &RunRecord::recall_at_5},
    {"dclr_5_m", &RunRecord::dclr_5_m},
    {"dclr_10_m", &RunRecord::dclr_10_m},
    {"dclr_20_m", &RunRecord::dclr_20_m},
    {"truth_dclr_10_m", &RunRecord::truth_dclr_10_m},
    {"variance_m2", &RunRecord::variance_m2},
    {"converge_m", &RunRecord::converge_m},
    {"reach_m", &RunRecord::reach_m},
    {"collisions", &RunRecord::collisions},
};

json ToJson(const RunRecord& r) {
  const RunSpec& s = r.spec;
  json j = {{"index", s.index},
            {"map", s.map},
            {"map_path", s.map_path},
            {"method", s.method},
            {"mode", s.mode},
            {"noise_pct", s.condition.noise_pct},
            {"warp_m", s.condition.warp_m},
            {"fp_pct", s.condition.fp_pct},
            {"fn_pct", s.condition.fn_pct},
            {"landmark_noise_m", s.condition.landmark_noise_m},
            {"scenario", s.scenario},
            {"seed", s.seed},
            {"goal_category", r.goal_category},
            {"route_length_m", r.route_length_m},
            {"distance_m", r.distance_m},
            {"went_lost", r.went_lost},
            {"state", r.state},
            {"reason", r.reason},
            {"error", r.error},
            {"wall_s", r.wall_s}};
  for (const NamedMetric& m : kMetrics) PutOptional(j, m.key, r.*(m.field));
  if (r.converged) j["converged"] = *r.converged;
  if (!s.phase.empty()) j["phase"] = s.phase;
  json trace = json::array();
  for (const TracePoint& p : r.trace) {
    trace.push_back({p.distance_m, p.true_x, p.true_y, p.est_x, p.est_y, p.error_m, p.sigma_m});
  }
  j["trace"] = std::move(trace);
  return j;
}

RunRecord FromJson(const json& j) {
  RunRecord r;
  RunSpec& s = r.spec;
  s.index = j.at("index").get<int>();
  s.map = j.at("map").get<std::string>();
  s.map_path = j.at("map_path").get<std::string>();
  s.method = j.at("method").get<std::string>();
  s.mode = j.at("mode").get<std::string>();
  s.condition.noise_pct = j.at("noise_pct").get<double>();
  s.condition.warp_m = j.at("warp_m").get<double>();
  s.condition.fp_pct = j.at("fp_pct").get<double>();
  s.condition.fn_pct = j.at("fn_pct").get<double>();
  s.condition.landmark_noise_m = j.at("landmark_noise_m").get<double>();
  s.scenario = j.at("scenario").get<int>();
  s.seed = j.at("seed").get<uint64_t>();
  if (j.contains("phase")) s.phase = j.at("phase").get<std::string>();
  r.goal_category = j.at("goal_category").get<std::string>();
  r.route_length_m = j.at("route_length_m").get<double>();
  r.distance_m = j.at("distance_m").get<double>();
  r.went_lost = j.at("went_lost").get<bool>();
  r.state = j.at("state").get<std::string>();
  r.reason = j.value("reason", std::string());  // absent in records written before it existed
  r.error = j.at("error").get<std::string>();
  r.wall_s = j.at("wall_s").get<double>();
  for (const NamedMetric& m : kMetrics) r.*(m.field) = GetOptional(j, m.key);
  if (j.contains("converged")) r.converged = j.at("converged").get<bool>();
  for (const json& p : j.at("trace")) {
    r.trace.push_back({p.at(0).get<double>(), p.at(1).get<double>(), p.at(2).get<double>(), p.at(3).get<double>(),
                       p.at(4).get<double>(), p.at(5).get<double>(), p.at(6).get<double>()});
  }
  return r;
}

}  // namespace

std::string PlanFingerprint(const std::vector<RunSpec>& runs) {
  uint64_t h = 1469598103934665603ULL;  // FNV-1a
  const auto mix = [&h](const std::string& text) {
    for (const unsigned char c : text) {
      h ^= c;
      h *= 1099511628211ULL;
    }
  };
  for (const RunSpec& r : runs) {
    const Condition& c = r.condition;
    mix(absl::StrFormat("%s|%s|%s|%.17g|%.17g|%.17g|%.17g|%.17g|%d|%d\n", r.map, r.method, r.mode, c.noise_pct,
                        c.warp_m, c.fp_pct, c.fn_pct, c.landmark_noise_m, r.scenario, r.seed));
    if (!r.phase.empty()) mix(r.phase);
  }
  return absl::StrFormat("%016x", h);
}

std::string RunRecordsJsonl(const ShardInfo& info, const std::vector<RunRecord>& records) {
  std::string out = json{{"altpilot_eval_runs", kFormat},
                         {"shard", info.shard_index},
                         {"shards", info.shard_count},
                         {"total_runs", info.total_runs},
                         {"fingerprint", info.fingerprint},
                         {"records", records.size()}}
                        .dump();
  out += '\n';
  for (const RunRecord& r : records) absl::StrAppend(&out, ToJson(r).dump(), "\n");
  return out;
}

absl::Status WriteRunRecords(const ShardInfo& info, const std::vector<RunRecord>& records, const std::string& dir) {
  return WriteFileAtomically((std::filesystem::path(dir) / kRunRecordsFile).string(), RunRecordsJsonl(info, records));
}

absl::StatusOr<ShardRecords> ParseRunRecords(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  ShardRecords out;
  int number = 0;
  size_t expected = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    try {
      const json j = json::parse(line);
      if (number == 1) {
        if (j.value("altpilot_eval_runs", 0) != kFormat) {
          return absl::InvalidArgumentError("not an altpilot eval runs.jsonl (line 1)");
        }
        out.info.shard_index = j.at("shard").get<int>();
        out.info.shard_count = j.at("shards").get<int>();
        out.info.total_runs = j.at("total_runs").get<int>();
        out.info.fingerprint = j.at("fingerprint").get<std::string>();
        expected = j.at("records").get<size_t>();
      } else {
        out.records.push_back(FromJson(j));
      }
    } catch (const json::exception& e) {
      return absl::InvalidArgumentError(absl::StrCat("runs.jsonl line ", number, ": ", e.what()));
    }
  }
  if (number == 0) return absl::InvalidArgumentError("runs.jsonl is empty");
  if (out.records.size() != expected) {
    return absl::InvalidArgumentError(
        absl::StrCat("runs.jsonl holds ", out.records.size(), " records, its header says ", expected, " (truncated?)"));
  }
  return out;
}

absl::StatusOr<ShardRecords> ReadRunRecords(const std::string& dir) {
  const std::string path = (std::filesystem::path(dir) / kRunRecordsFile).string();
  std::ifstream in(path);
  if (!in) return absl::NotFoundError(absl::StrCat("no ", path, " (not the output of altpilot eval?)"));
  std::stringstream text;
  text << in.rdbuf();
  auto r = ParseRunRecords(text.str());
  if (!r.ok()) return absl::Status(r.status().code(), absl::StrCat(path, ": ", r.status().message()));
  return r;
}

absl::StatusOr<std::vector<RunRecord>> MergeShards(const std::vector<ShardRecords>& shards) {
  if (shards.empty()) return absl::InvalidArgumentError("no shards to merge");
  const ShardInfo& first = shards.front().info;
  std::vector<std::optional<RunRecord>> slots(static_cast<size_t>(std::max(first.total_runs, 0)));
  std::vector<std::string> given;
  for (const ShardRecords& s : shards) {
    given.push_back(absl::StrCat(s.info.shard_index, "/", s.info.shard_count));
    if (s.info.fingerprint != first.fingerprint || s.info.total_runs != first.total_runs) {
      return absl::FailedPreconditionError(absl::StrCat("shard ", given.back(), " is of another evaluation (runs ",
                                                        s.info.total_runs, ", fingerprint ", s.info.fingerprint,
                                                        "; the first: ", first.total_runs, ", ", first.fingerprint,
                                                        "): shards must come from the same command"));
    }
    for (const RunRecord& r : s.records) {
      if (r.spec.index < 0 || r.spec.index >= first.total_runs) {
        return absl::FailedPreconditionError(absl::StrCat("shard ", given.back(), ": run index ", r.spec.index,
                                                          " outside the evaluation's ", first.total_runs, " runs"));
      }
      auto& slot = slots[static_cast<size_t>(r.spec.index)];
      if (slot) {
        return absl::FailedPreconditionError(
            absl::StrCat("run ", r.spec.index, " is in more than one shard (shards given: ", absl::StrJoin(given, ", "),
                         ")"));
      }
      slot = r;
    }
  }
  std::vector<RunRecord> out;
  int missing = 0;
  for (auto& slot : slots) {
    if (slot) out.push_back(std::move(*slot));
    else ++missing;
  }
  if (missing > 0) {
    return absl::FailedPreconditionError(absl::StrCat(missing, " of ", first.total_runs,
                                                      " runs are in none of the shards given (",
                                                      absl::StrJoin(given, ", "), " of ", first.shard_count, ")"));
  }
  return out;
}

}  // namespace altpilot::eval
