// The evaluation harness end to end on a generated town: the in-process fast path and the services
// over gRPC give identical numbers for the same run; a small evaluation writes results.csv,
// tables.md and report.html; bad input is refused before any run starts.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "absl/strings/str_split.h"
#include "clients/eval/evaluation.h"
#include "clients/eval/open_loop_run.h"
#include "clients/eval/report.h"
#include "clients/eval/run_backend.h"
#include "clients/eval/scenarios.h"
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
  EXPECT_FALSE(records[0].converge_m.has_value()) << "convergence is measured from a global start only";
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

  // The command exits non-zero, before running anything.
  testing::ChildProcess child({testing::BinDir() + "/altpilot", "eval", "--map", Town(), "--methods", "altpilot,x",
                               "--out", TempDir("eval_cli")});
  ASSERT_TRUE(child.started());
  EXPECT_EQ(child.Wait(std::chrono::seconds(30)), 2);
  testing::ChildProcess pct_child({testing::BinDir() + "/altpilot", "eval", "--map", Town(), "--noise", "0,101",
                                   "--out", TempDir("eval_cli2")});
  EXPECT_EQ(pct_child.Wait(std::chrono::seconds(30)), 2);
}

}  // namespace
}  // namespace altpilot::eval
