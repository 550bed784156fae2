#ifndef ALTPILOT_CLIENTS_EVAL_EVALUATION_H_
#define ALTPILOT_CLIENTS_EVAL_EVALUATION_H_

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "clients/eval/eval_types.h"
#include "clients/eval/fleet_audit.h"
#include "clients/eval/open_loop_run.h"
#include "clients/eval/run_records.h"
#include "clients/eval/scenarios.h"

// The evaluation of docs/evaluation.md on a set of maps: which runs (maps × scenarios × methods ×
// conditions × modes × seeds), running them in parallel, and results.csv. Every run is independent
// and seeded, so the numbers do not depend on --jobs or on the order runs finish in.
namespace altpilot::eval {

struct EvalOptions {
  std::vector<std::string> maps;
  // Localization method names (localization::MethodNames(), e.g. the ablations
  // altpilot-noscale, altpilot-noneg, altpilot-plain).
  std::vector<std::string> methods = {"deadreck", "maplite", "altpilot-l", "altpilot"};
  // Each sweep varies one thing with the others at 0 (the paper's tables do the same); the
  // condition with everything at 0 is run once.
  std::vector<double> noise_pct = {0, 10, 15, 20};
  std::vector<double> fp_pct = {0};
  std::vector<double> fn_pct = {0};
  std::vector<double> landmark_noise_m = {0};
  std::vector<double> warp_m = {0};  // amplitude (m) of the road network's smooth displacement
  // One corrupted map with every given value together (one value per sweep) instead of one axis
  // at a time.
  bool combine = false;
  // The map that heals (fleet_audit.h): before the runs, this many audited drives through each
  // run's world; every open-loop and global run is then made three times, phase "before" (the
  // corrupted map), "healed" (the findings applied) and "clean" (the same map without landmark
  // errors: fp, fn and landmark noise at 0), for the landmark-using methods. 0 = off.
  int fleet_drives = 0;
  int scenarios = 10;  // start/goal pairs per map
  int seeds = 3;       // repetitions of each run with seeds seed, seed + 1, ...
  uint64_t seed = 1;   // of the scenarios and the first repetition
  bool open_loop_runs = true;  // open-loop runs from a known start (Tables I, IV, Recall/DCLR)
  bool global = true;       // global-start runs (distance to converge) for the noise sweep
  bool closed_loop = false; // closed-loop runs (reachability) for the noise sweep
  bool via_grpc = false;    // open-loop runs through the services on loopback gRPC
  // "key=value" settings of the localization service's config (deploy/config/localization.yaml)
  // for the in-process open-loop and global runs, e.g. "filter.recovery_global_after_m=0": a
  // setting compared against the defaults without a rebuild. Not with via_grpc or closed-loop runs.
  std::vector<std::string> localization_overrides;
  int jobs = 0;             // parallel runs; 0 = the number of cores
  // This process runs shard shard_index (1-based) of shard_count disjoint slices of the run list:
  // the runs whose index % shard_count == shard_index − 1. The list is the same on every machine.
  int shard_index = 1;
  int shard_count = 1;
  std::string out_dir;
  ScenarioOptions scenario;
  OpenLoopOptions open_loop;
};

// Before any run: maps readable, methods known, percentages in [0, 100], counts ≥ 1, the output
// directory creatable and writable. INVALID_ARGUMENT / NOT_FOUND / PERMISSION_DENIED naming it.
absl::Status ValidateEvalOptions(const EvalOptions& options);

// The runs of an evaluation, in a fixed order, and the scenarios they refer to (per map).
struct EvalPlan {
  std::vector<RunSpec> runs;  // this shard's runs, in plan order (RunSpec::index into the full list)
  int total_runs = 0;         // runs of the whole evaluation (every shard)
  std::string fingerprint;    // of the whole run list (PlanFingerprint): shards of one evaluation share it
  std::vector<std::vector<Scenario>> scenarios;  // [map index][scenario]
  // [map index]: the audited drives' start/goal pairs (fleet_drives): the evaluated ones, in turn.
  std::vector<std::vector<Scenario>> fleet_scenarios;
  std::vector<std::string> notes;                // e.g. a map with fewer scenarios than asked
};
absl::StatusOr<EvalPlan> PlanEvaluation(const EvalOptions& options);

// Called after every run (from worker threads, serialized).
using ProgressFn = std::function<void(int done, int total, const RunRecord& record)>;

// Runs the plan's runs; a run that fails is recorded with its error (the others go on). The
// records come back in plan order.
// With fleet_drives, `fleet` (when given) receives the fleet phase's findings and their scores.
std::vector<RunRecord> RunEvaluation(const EvalOptions& options, const EvalPlan& plan, const ProgressFn& progress,
                                     FleetReport* fleet = nullptr);

// One row per run (the columns of results.csv, README "Evaluation"); empty cells where a metric
// does not apply. Written atomically.
std::string ResultsCsv(const std::vector<RunRecord>& records);
absl::Status WriteResultsCsv(const std::vector<RunRecord>& records, const std::string& path);

// A fleet evaluation's runs of one phase ("before" includes the runs of methods without landmarks).
std::vector<RunRecord> PhaseRecords(const std::vector<RunRecord>& records, const std::string& phase);
// The fleet phase's summary: APE before / healed / clean per map and method, and the findings'
// precision and recall (fleet.md).
std::string FleetMarkdown(const std::vector<RunRecord>& records, const FleetReport& fleet);

// Everything an evaluation (or a merge of its shards) writes to `dir`: results.csv, runs.jsonl
// (the records in full, for `altpilot eval merge`), tables.md and report.html. runs.jsonl is
// written last (atomically), so its presence means the directory is complete.
absl::Status WriteEvaluationOutputs(const ShardInfo& info, const std::vector<RunRecord>& records,
                                    const std::string& dir);

// Every run's trace as `dir`/<plan index>-<map>-<method>-<mode>.csv (distance_m, true_x, true_y,
// est_x, est_y, error_m, sigma_m), for plots of one's own.
absl::Status WriteTraces(const std::vector<RunRecord>& records, const std::string& dir);

}  // namespace altpilot::eval

#endif  // ALTPILOT_CLIENTS_EVAL_EVALUATION_H_
