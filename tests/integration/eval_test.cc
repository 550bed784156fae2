// The evaluation harness end to end on a generated town: the in-process fast path and the services
// over gRPC give identical numbers for the same run; a small evaluation writes results.csv,
// tables.md and report.html; bad input is refused before any run starts.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "absl/strings/match.h"
#include "absl/strings/str_split.h"
#include "clients/eval/evaluation.h"
#include "clients/eval/open_loop_run.h"
#include "clients/eval/report.h"
#include "clients/eval/run_backend.h"
#include "clients/eval/run_records.h"
#include "clients/eval/scenarios.h"
#include "clients/eval/tick_bench.h"
#include "services/map/testing/osm_fixtures.h"
#include "services/map/town_generator.h"
#include "tests/integration/child_process.h"

namespace altpilot::eval {
namespace {

namespace fs = std::filesystem;

const std::string& Town() {
  static const std::string path = [] {
    map::TownOptions t;
    t.seed = 4;
    t.size_m = 500;
    const std::string p = map::testing::TempPath("eval_town.osm");
    EXPECT_TRUE(map::WriteTownOsm(t, p).ok());
    return p;
  }();
  return path;
}

std::string TempDir(const std::string& name) {
  const std::string d = map::testing::TempPath(name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

Scenario FirstScenario() {
  auto m = map::RoadMap::Load(Town());
  EXPECT_TRUE(m.ok());
  auto s = MakeScenarios(*m, 1, 3);
  EXPECT_TRUE(s.ok()) << s.status();
  return s.ok() ? s->front() : Scenario{};
}

TEST(Eval, InProcessAndGrpcGiveIdenticalResults) {
  const Scenario scenario = FirstScenario();
  ASSERT_FALSE(scenario.route.empty());
  RunSpec spec{"eval_town.osm", Town(), "altpilot", kModeOpenLoop, {10, 20, 0, 0}, 0, 5};
  OpenLoopOptions o;
  o.max_ticks = 40;
  auto local = MakeInProcessBackend();
  ASSERT_TRUE(local.ok()) << local.status();
  auto grpc = MakeGrpcBackend();
  ASSERT_TRUE(grpc.ok()) << grpc.status();
  auto a = RunOpenLoop(spec, scenario, **local, TempDir("eval_local"), o);
  ASSERT_TRUE(a.ok()) << a.status();
  auto b = RunOpenLoop(spec, scenario, **grpc, TempDir("eval_grpc"), o);
  ASSERT_TRUE(b.ok()) << b.status();
  ASSERT_EQ(a->trace.size(), 40u);
  ASSERT_EQ(a->trace.size(), b->trace.size());
  double max_diff = 0;
  for (size_t i = 0; i < a->trace.size(); ++i) {
    max_diff = std::max({max_diff, std::abs(a->trace[i].est_x - b->trace[i].est_x),
                         std::abs(a->trace[i].est_y - b->trace[i].est_y),
                         std::abs(a->trace[i].sigma_m - b->trace[i].sigma_m),
                         std::abs(a->trace[i].true_x - b->trace[i].true_x)});
  }
  std::printf("in-process vs gRPC: max |Δ| over %zu ticks = %g; APE %.3f m\n", a->trace.size(), max_diff, *a->ape_m);
  EXPECT_EQ(max_diff, 0.0) << "both paths must run exactly the same services";
  EXPECT_EQ(*a->ape_m, *b->ape_m);
  EXPECT_EQ(*a->recall_at_3, *b->recall_at_3);
  EXPECT_EQ(*a->dclr_10_m, *b->dclr_10_m);
  EXPECT_LT(*a->ape_m, 5.0) << "a known start on a 10 % scaled map stays localized over 40 ticks";
  EXPECT_GT(a->distance_m, 30.0) << "the car followed its route";
}

TEST(Eval, ASmallEvaluationWritesItsResultsAndReports) {
  EvalOptions o;
  o.maps = {Town()};
  o.methods = {"deadreck", "altpilot"};
  o.noise_pct = {0};
  o.scenarios = 1;
  o.seeds = 1;
  o.jobs = 2;
  o.open_loop.max_ticks = 60;
  o.out_dir = TempDir("eval_out");
  auto plan = PlanEvaluation(o);
  ASSERT_TRUE(plan.ok()) << plan.status();
  // deadreck open-loop, altpilot open-loop, altpilot global (dead reckoning has no global start).
  ASSERT_EQ(plan->runs.size(), 3u);
  int progressed = 0;
  const auto records = RunEvaluation(o, *plan, [&](int done, int total, const RunRecord&) {
    EXPECT_EQ(total, 3);
    progressed = std::max(progressed, done);
  });
  EXPECT_EQ(progressed, 3);
  ASSERT_EQ(records.size(), 3u);
  for (const RunRecord& r : records) EXPECT_TRUE(r.error.empty()) << r.error;
  EXPECT_EQ(records[2].spec.mode, kModeGlobal);
  ASSERT_TRUE(records[1].ape_m.has_value());
  EXPECT_LT(*records[1].ape_m, 3.0);
  for (const RunRecord& r : records) EXPECT_TRUE(r.converged.has_value()) << "one convergence test in every mode";
  ASSERT_TRUE(WriteResultsCsv(records, o.out_dir + "/results.csv").ok());
  ASSERT_TRUE(WriteReports(records, o.out_dir).ok());
  std::ifstream csv(o.out_dir + "/results.csv");
  std::string header, row;
  std::getline(csv, header);
  const std::vector<std::string> columns = absl::StrSplit(header, ',');
  for (const char* need : {"map", "method", "mode", "noise_pct", "fp_pct", "fn_pct", "seed", "ape_m", "recall_at_1",
                           "recall_at_3", "recall_at_5", "dclr_10_m", "converge_m", "reach_m", "goal_category",
                           "distance_m"}) {
    EXPECT_NE(std::find(columns.begin(), columns.end(), need), columns.end()) << need;
  }
  int rows = 0;
  while (std::getline(csv, row)) ++rows;
  EXPECT_EQ(rows, 3);
  EXPECT_GT(fs::file_size(o.out_dir + "/tables.md"), 100u);
  EXPECT_GT(fs::file_size(o.out_dir + "/report.html"), 1000u);
  EXPECT_FALSE(fs::exists(o.out_dir + "/.work-" + std::to_string(getpid()))) << "run directories are removed";
}

// --combine and --fleet-drives on a small town: one corrupted map with every error at once, the
// audited drives first, and every landmark run before / healed / clean, with the findings scored.
TEST(Eval, AFleetPhaseHealsTheMapBeforeTheHealedRuns) {
  EvalOptions o;
  o.maps = {Town()};
  o.methods = {"deadreck", "altpilot"};
  o.noise_pct = {0};
  o.fp_pct = {40};
  o.fn_pct = {40};
  o.landmark_noise_m = {5};
  o.combine = true;
  o.fleet_drives = 2;
  o.global = false;
  o.scenarios = 1;
  o.seeds = 1;
  o.jobs = 2;
  o.open_loop.max_ticks = 150;
  o.out_dir = TempDir("eval_fleet_out");
  auto plan = PlanEvaluation(o);
  ASSERT_TRUE(plan.ok()) << plan.status();
  // One condition (everything together); ALT-Pilot three times; dead reckoning uses no landmarks, so
  // landmark errors are not run for it.
  ASSERT_EQ(plan->runs.size(), 3u);
  std::vector<std::string> phases;
  for (const RunSpec& r : plan->runs) {
    phases.push_back(r.method + "/" + r.phase);
    if (r.phase != "clean") {
      EXPECT_EQ(r.condition.fp_pct, 40);
      EXPECT_EQ(r.condition.fn_pct, 40);
      EXPECT_EQ(r.condition.landmark_noise_m, 5);
    } else {
      EXPECT_EQ(r.condition.fp_pct + r.condition.fn_pct + r.condition.landmark_noise_m, 0);
    }
  }
  EXPECT_EQ(phases, (std::vector<std::string>{"altpilot/before", "altpilot/healed", "altpilot/clean"}));
  FleetReport fleet;
  const auto records = RunEvaluation(o, *plan, nullptr, &fleet);
  for (const RunRecord& r : records) EXPECT_TRUE(r.error.empty()) << r.error;
  EXPECT_TRUE(fleet.errors.empty()) << fleet.errors.front();
  EXPECT_EQ(fleet.worlds, 1);
  EXPECT_EQ(fleet.drives, 2);
  EXPECT_GT(fleet.evidence_batches, 0) << "localized drives past landmarks report evidence";
  const std::string csv = FindingsCsv(fleet.by_map);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "map,kind,proposed,correct,precision,recall");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5) << csv;  // one row per kind
  const std::string results = ResultsCsv(records);
  const std::string header = results.substr(0, results.find('\n'));
  EXPECT_TRUE(absl::EndsWith(header, ",phase")) << header;
  EXPECT_NE(results.find(",healed\n"), std::string::npos);
  const std::string summary = FleetMarkdown(records, fleet);
  EXPECT_NE(summary.find("| before | healed | clean |"), std::string::npos);
  EXPECT_NE(summary.find("| kind | proposed | correct | precision | errors passed | found | recall |"),
            std::string::npos)
      << summary;
  // --combine takes one value per sweep.
  EvalOptions two = o;
  two.fp_pct = {20, 40};
  EXPECT_EQ(ValidateEvalOptions(two).code(), absl::StatusCode::kInvalidArgument);
  EvalOptions closed = o;
  closed.closed_loop = true;
  EXPECT_EQ(ValidateEvalOptions(closed).code(), absl::StatusCode::kInvalidArgument);
}

TEST(Eval, BadInputIsRefusedBeforeAnyRun) {
  EvalOptions o;
  o.maps = {Town()};
  o.out_dir = TempDir("eval_bad");
  EXPECT_TRUE(ValidateEvalOptions(o).ok());
  EvalOptions missing = o;
  missing.maps = {"/nonexistent/town.osm"};
  EXPECT_EQ(ValidateEvalOptions(missing).code(), absl::StatusCode::kNotFound);
  EvalOptions method = o;
  method.methods = {"altpilot", "teleport"};
  auto st = ValidateEvalOptions(method);
  EXPECT_EQ(st.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(st.message().find("teleport"), std::string::npos) << st;
  EvalOptions pct = o;
  pct.fp_pct = {10, 120};
  st = ValidateEvalOptions(pct);
  EXPECT_EQ(st.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(st.message().find("120"), std::string::npos) << st;
  EvalOptions out = o;
  out.out_dir = "/proc/altpilot-eval-out";
  EXPECT_EQ(ValidateEvalOptions(out).code(), absl::StatusCode::kPermissionDenied);
  // Localization settings (--set): a valid key passes, an out-of-range value and a value of the
  // wrong type are refused naming the key, and they are not for gRPC runs.
  EvalOptions set = o;
  set.localization_overrides = {"observation.mixture_landmarks=false", "filter.recovery_global_after_m=0"};
  EXPECT_TRUE(ValidateEvalOptions(set).ok()) << ValidateEvalOptions(set);
  set.localization_overrides = {"observation.landmark_sigma_m=-1"};
  st = ValidateEvalOptions(set);
  EXPECT_EQ(st.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(st.message().find("landmark_sigma_m"), std::string::npos) << st;
  set.localization_overrides = {"filter.lost_log_odds=many"};
  st = ValidateEvalOptions(set);
  EXPECT_EQ(st.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(st.message().find("lost_log_odds"), std::string::npos) << st;
  set.localization_overrides = {"observation.mixture_landmarks=false"};
  set.via_grpc = true;
  EXPECT_EQ(ValidateEvalOptions(set).code(), absl::StatusCode::kInvalidArgument);

  // The command exits non-zero, before running anything.
  testing::ChildProcess child({testing::BinDir() + "/altpilot", "eval", "--map", Town(), "--methods", "altpilot,x",
                               "--out", TempDir("eval_cli")});
  ASSERT_TRUE(child.started());
  EXPECT_EQ(child.Wait(std::chrono::seconds(30)), 2);
  testing::ChildProcess pct_child({testing::BinDir() + "/altpilot", "eval", "--map", Town(), "--noise", "0,101",
                                   "--out", TempDir("eval_cli2")});
  EXPECT_EQ(pct_child.Wait(std::chrono::seconds(30)), 2);
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// results.csv without its last column (wall_s: the measured wall time, the one value two
// executions of the same runs do not share).
std::string WithoutWallTime(const std::string& csv) {
  std::string out;
  for (const std::string& line : std::vector<std::string>(absl::StrSplit(csv, '\n'))) {
    out += line.substr(0, line.rfind(',')) + "\n";
  }
  return out;
}

int RunCli(const std::vector<std::string>& args) {
  std::vector<std::string> argv = {testing::BinDir() + "/altpilot"};
  argv.insert(argv.end(), args.begin(), args.end());
  testing::ChildProcess child(argv);
  EXPECT_TRUE(child.started());
  return child.Wait(std::chrono::seconds(300));
}

// `--shard I/N` and `eval merge` through the command line: the merged shards are the unsharded
// evaluation (results.csv identical but for the wall times, tables.md and report.html
// identical), and a merge of one run's records split in two is byte-identical in every file.
// The new columns are there and within their ranges. Four short runs, one job: not accuracy.
TEST(Eval, ShardsMergeIntoTheUnshardedEvaluation) {
  const std::vector<std::string> common = {"eval", "--map", Town(), "--methods", "deadreck,altpilot", "--noise", "0",
                                           "--scenarios", "1", "--seeds", "2", "--modes", "open-loop",
                                           "--max-ticks", "30", "--jobs", "1"};
  const auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = common;
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  const std::string whole = TempDir("eval_whole"), s1 = TempDir("eval_s1"), s2 = TempDir("eval_s2"),
                    merged = TempDir("eval_merged") + "/new";  // merge creates its output directory
  ASSERT_EQ(RunCli(with({"--out", whole})), 0);
  ASSERT_EQ(RunCli(with({"--shard", "1/2", "--out", s1})), 0);
  ASSERT_EQ(RunCli(with({"--shard", "2/2", "--out", s2})), 0);
  ASSERT_EQ(RunCli({"eval", "merge", "--out", merged, s2, s1}), 0);
  const std::string csv = Slurp(whole + "/results.csv");
  EXPECT_EQ(WithoutWallTime(Slurp(merged + "/results.csv")), WithoutWallTime(csv));
  EXPECT_EQ(Slurp(merged + "/tables.md"), Slurp(whole + "/tables.md"));
  EXPECT_EQ(Slurp(merged + "/report.html"), Slurp(whole + "/report.html"));
  EXPECT_NE(RunCli({"eval", "merge", "--out", TempDir("eval_half"), s1}), 0) << "a missing shard is refused";
  EXPECT_EQ(RunCli(with({"--shard", "3/2", "--out", TempDir("eval_bad_shard")})), 2);

  // The unsharded run's own records split in two and merged: every byte the same.
  auto all = ReadRunRecords(whole);
  ASSERT_TRUE(all.ok()) << all.status();
  ASSERT_EQ(all->records.size(), 4u);
  ShardInfo half = all->info;
  half.shard_count = 2;
  std::vector<RunRecord> even, odd;
  for (const RunRecord& r : all->records) (r.spec.index % 2 == 0 ? even : odd).push_back(r);
  const std::string split1 = TempDir("eval_split1"), split2 = TempDir("eval_split2"), again = TempDir("eval_again");
  ASSERT_TRUE(WriteRunRecords(half, even, split1).ok());
  half.shard_index = 2;
  ASSERT_TRUE(WriteRunRecords(half, odd, split2).ok());
  ASSERT_EQ(RunCli({"eval", "merge", "--out", again, split2, split1}), 0);
  for (const char* file : {"results.csv", "tables.md", "report.html", "runs.jsonl"}) {
    EXPECT_EQ(Slurp(again + "/" + file), Slurp(whole + "/" + file)) << file;
  }

  // The new columns, present and sane.
  std::istringstream rows(csv);
  std::string line;
  std::getline(rows, line);
  const std::vector<std::string> header = absl::StrSplit(line, ',');
  const auto col = [&](const char* name) {
    const auto it = std::find(header.begin(), header.end(), name);
    EXPECT_NE(it, header.end()) << name;
    return it - header.begin();
  };
  int n = 0;
  while (std::getline(rows, line)) {
    if (line.empty()) continue;
    ++n;
    const std::vector<std::string> v = absl::StrSplit(line, ',');
    ASSERT_EQ(v.size(), header.size()) << line;
    const double median = std::stod(v[col("ape_median_m")]), max = std::stod(v[col("max_error_m")]);
    const double mean = std::stod(v[col("ape_m")]);
    EXPECT_LE(median, max);
    EXPECT_LE(mean, max + 1e-4);
    const double inside = std::stod(v[col("inside_95_pct")]);
    EXPECT_GE(inside, 0.0);
    EXPECT_LE(inside, 100.0);
    EXPECT_GE(std::stoi(v[col("confident_wrong_ticks")]), 0);
    EXPECT_TRUE(v[col("converged")] == "0" || v[col("converged")] == "1") << v[col("converged")];
    EXPECT_EQ(v[col("warp_m")], "0");
    EXPECT_GE(std::stod(v[col("truth_dclr_10_m")]), 0.0);
    EXPECT_TRUE(v[col("lost")] == "0" || v[col("lost")] == "1");
  }
  EXPECT_EQ(n, 4);
}

}  // namespace
}  // namespace altpilot::eval

namespace altpilot::eval {
namespace {

// `bench tick`'s measurement on the same town: both sides ran every stage (the planner included,
// in process and over gRPC), the quantiles are ordered, and the bytes between the services are
// counted per stage. Times are reported, never asserted.
TEST(TickBench, TimesEveryStageInProcessAndOverGrpcOnTheSameDrive) {
  TickBenchOptions o;
  o.map_path = Town();
  o.ticks = 20;
  o.particles = 500;
  auto j = RunTickBench(o);
  ASSERT_TRUE(j.ok()) << j.status();
  for (const char* side : {"in_process", "grpc"}) {
    for (const char* stage : {"vehicle", "perception", "localization", "planner", "tick"}) {
      const auto& q = (*j)[side][stage];
      ASSERT_TRUE(q.is_object()) << side << " " << stage;
      EXPECT_GT(q["p50"].get<double>(), 0.0) << side << " " << stage;
      EXPECT_LE(q["p50"].get<double>(), q["p90"].get<double>());
      EXPECT_LE(q["p90"].get<double>(), q["p99"].get<double>());
      EXPECT_LE(q["p99"].get<double>(), q["max"].get<double>());
    }
  }
  const auto& bytes = (*j)["bytes_per_tick"];
  for (const char* stage : {"vehicle", "perception", "localization", "planner"}) EXPECT_GT(bytes[stage].get<double>(), 0);
  EXPECT_GT(bytes["total"].get<double>(), bytes["vehicle"].get<double>());
  EXPECT_GT((*j)["sim_to_wall_in_process"].get<double>(), 0.0);
  EXPECT_GT((*j)["sim_to_wall_grpc"].get<double>(), 0.0);
  o.ticks = 5;
  EXPECT_EQ(RunTickBench(o).status().code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace altpilot::eval
