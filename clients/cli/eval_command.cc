// `altpilot eval`: the paper's tables for any OSM map (docs/evaluation.md), with plots; `--shard
// I/N` runs one slice of the run list, `altpilot eval merge` joins the slices.
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <iostream>
#include <thread>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "clients/cli/commands.h"
#include "clients/eval/evaluation.h"
#include "clients/eval/report.h"
#include "clients/eval/run_records.h"
#include "common/atomic_file.h"
#include "common/logging.h"
#include "services/localization/observation_model.h"

namespace altpilot::cli {
namespace {

struct EvalFlags {
  std::vector<std::string> maps;
  std::string methods = "deadreck,maplite,altpilot-l,altpilot", noise = "0,10,15,20", fp = "0", fn = "0",
              landmark_noise = "0", warp = "0", modes, out, shard = "1/1";
  int scenarios = 10, seeds = 3, jobs = 0, particles = 0, max_ticks = 0, fleet_drives = 0;
  uint64_t seed = 1;
  bool closed_loop = false, no_global = false, via_grpc = false, traces = false, combine = false;
  std::vector<std::string> settings;
};

struct MergeFlags {
  std::string out;
  std::vector<std::string> dirs;
};

absl::StatusOr<std::vector<double>> ParseList(const std::string& text, const char* flag) {
  std::vector<double> out;
  for (const std::string& part : std::vector<std::string>(absl::StrSplit(text, ',', absl::SkipWhitespace()))) {
    try {
      size_t used = 0;
      out.push_back(std::stod(part, &used));
      if (used != part.size()) throw std::invalid_argument(part);
    } catch (const std::exception&) {
      return absl::InvalidArgumentError(absl::StrCat(flag, ": '", part, "' is not a number"));
    }
  }
  if (out.empty()) return absl::InvalidArgumentError(absl::StrCat(flag, ": give at least one value"));
  return out;
}

// "I/N" → (I, N); the range is checked by ValidateEvalOptions.
absl::Status ParseShard(const std::string& text, int* index, int* count) {
  const std::vector<std::string> parts = absl::StrSplit(text, '/');
  try {
    if (parts.size() != 2) throw std::invalid_argument(text);
    size_t a = 0, b = 0;
    *index = std::stoi(parts[0], &a);
    *count = std::stoi(parts[1], &b);
    if (a != parts[0].size() || b != parts[1].size()) throw std::invalid_argument(text);
  } catch (const std::exception&) {
    return absl::InvalidArgumentError(absl::StrCat("--shard: '", text, "' is not I/N (e.g. 2/8)"));
  }
  return absl::OkStatus();
}

std::string Duration(double s) {
  if (s < 60) return absl::StrFormat("%.0fs", s);
  if (s < 3600) return absl::StrFormat("%dm%02ds", static_cast<int>(s) / 60, static_cast<int>(s) % 60);
  return absl::StrFormat("%dh%02dm", static_cast<int>(s) / 3600, static_cast<int>(s) / 60 % 60);
}

absl::Status Run(const EvalFlags& f) {
  // The services of closed-loop runs log at info; the evaluation's own output is the progress.
  if (std::getenv("ALTPILOT_LOG_LEVEL") == nullptr) SetLogLevel(LogLevel::kWarning);
  eval::EvalOptions o;
  o.maps = f.maps;
  o.methods = absl::StrSplit(f.methods, ',', absl::SkipWhitespace());
  auto noise = ParseList(f.noise, "--noise");
  if (!noise.ok()) return noise.status();
  auto fp = ParseList(f.fp, "--fp");
  if (!fp.ok()) return fp.status();
  auto fn = ParseList(f.fn, "--fn");
  if (!fn.ok()) return fn.status();
  auto lm = ParseList(f.landmark_noise, "--landmark-noise");
  if (!lm.ok()) return lm.status();
  auto warp = ParseList(f.warp, "--warp");
  if (!warp.ok()) return warp.status();
  if (auto s = ParseShard(f.shard, &o.shard_index, &o.shard_count); !s.ok()) return s;
  o.noise_pct = *noise;
  o.fp_pct = *fp;
  o.fn_pct = *fn;
  o.landmark_noise_m = *lm;
  o.warp_m = *warp;
  o.combine = f.combine;
  o.fleet_drives = f.fleet_drives;
  o.scenarios = f.scenarios;
  o.seeds = f.seeds;
  o.seed = f.seed;
  o.jobs = f.jobs;
  o.global = !f.no_global;
  o.closed_loop = f.closed_loop;
  if (!f.modes.empty()) {
    o.open_loop_runs = o.global = o.closed_loop = false;
    for (const std::string& m : std::vector<std::string>(absl::StrSplit(f.modes, ',', absl::SkipWhitespace()))) {
      if (m == eval::kModeOpenLoop) o.open_loop_runs = true;
      else if (m == eval::kModeGlobal) o.global = true;
      else if (m == eval::kModeClosedLoop) o.closed_loop = true;
      else return absl::InvalidArgumentError(absl::StrCat("--modes: unknown mode '", m, "' (open-loop, global, closed-loop)"));
    }
  }
  o.via_grpc = f.via_grpc;
  o.localization_overrides = f.settings;
  o.out_dir = f.out;
  o.open_loop.particles = f.particles;
  o.open_loop.max_ticks = f.max_ticks;
  if (auto s = eval::ValidateEvalOptions(o); !s.ok()) return s;

  auto plan = eval::PlanEvaluation(o);
  if (!plan.ok()) return plan.status();
  for (const std::string& n : plan->notes) std::cerr << "note: " << n << "\n";
  std::cerr << plan->runs.size() << " runs on " << o.maps.size() << " map(s)";
  if (o.shard_count > 1) std::cerr << " (shard " << o.shard_index << "/" << o.shard_count << " of " << plan->total_runs << ")";
  if (o.open_loop_runs || o.global) std::cerr << ", open-loop runs " << (o.via_grpc ? "through gRPC" : "in-process");
  if (o.closed_loop) std::cerr << ", closed-loop runs through gRPC";
  const int jobs = o.jobs > 0 ? o.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::cerr << ", " << jobs << " in parallel\n";
  const bool tty = isatty(fileno(stderr));
  const auto t0 = std::chrono::steady_clock::now();
  int failed = 0;
  if (o.fleet_drives > 0) std::cerr << "fleet phase: " << o.fleet_drives << " audited drives per world first\n";
  eval::FleetReport fleet;
  auto records = eval::RunEvaluation(o, *plan, [&](int done, int total, const eval::RunRecord& r) {
    failed += !r.error.empty();
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double eta = elapsed / done * (total - done);
    if (tty) {
      constexpr int kWidth = 30;
      const int fill = done * kWidth / total;
      std::cerr << "\r[" << std::string(fill, '#') << std::string(kWidth - fill, '.') << "] " << done << "/" << total
                << " runs, " << Duration(elapsed) << " elapsed, ETA " << Duration(eta)
                << (failed ? absl::StrCat(", ", failed, " failed") : "") << "   " << std::flush;
      if (done == total) std::cerr << "\n";
    } else {
      std::cerr << "run " << done << "/" << total << "  " << r.spec.map << " " << r.spec.method << " " << r.spec.mode
                << " noise " << r.spec.condition.noise_pct << " warp " << r.spec.condition.warp_m << " fp "
                << r.spec.condition.fp_pct << " fn " << r.spec.condition.fn_pct << " scenario " << r.spec.scenario
                << " seed " << r.spec.seed << (r.spec.phase.empty() ? "" : " " + r.spec.phase) << ": "
                << (r.error.empty() ? "" : "FAILED " + r.error)
                << (r.ape_m ? absl::StrFormat("APE %.2f m", *r.ape_m) : "")
                << (r.converge_m ? absl::StrFormat(", converged after %.1f m", *r.converge_m) : "")
                << (r.reach_m ? absl::StrFormat(", %s %.2f m from the goal", r.state, *r.reach_m) : "")
                << (r.state == "FAILED" && !r.reason.empty() ? " (" + r.reason + ")" : "") << " ("
                << absl::StrFormat("%.1f", r.wall_s) << " s), ETA " << Duration(eta) << std::endl;
    }
  }, o.fleet_drives > 0 ? &fleet : nullptr);
  const eval::ShardInfo info{o.shard_index, o.shard_count, plan->total_runs, plan->fingerprint};
  if (auto s = eval::WriteEvaluationOutputs(info, records, f.out); !s.ok()) return s;
  if (f.traces) {
    if (auto s = eval::WriteTraces(records, f.out + "/traces"); !s.ok()) return s;
  }
  if (o.fleet_drives > 0) {
    if (auto s = WriteFileAtomically(f.out + "/findings.csv", eval::FindingsCsv(fleet.by_map)); !s.ok()) return s;
    const std::string summary = eval::FleetMarkdown(records, fleet);
    if (auto s = WriteFileAtomically(f.out + "/fleet.md", summary); !s.ok()) return s;
    std::cout << eval::TablesMarkdown(eval::PhaseRecords(records, "before")) << "\n" << summary << "\n";
    std::cout << "wrote " << f.out << "/findings.csv, fleet.md, healed/ and clean/ tables; ";
  } else {
    std::cout << eval::TablesMarkdown(records) << "\n";
  }
  std::cout << "wrote " << f.out << "/results.csv, runs.jsonl, tables.md, report.html (" << records.size()
            << " runs, " << failed << " failed, "
            << Duration(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()) << ")";
  if (o.shard_count > 1) {
    std::cout << "; shard " << o.shard_index << "/" << o.shard_count << ": join with altpilot eval merge";
  }
  std::cout << "\n";
  if (!records.empty() && failed == static_cast<int>(records.size())) {
    return absl::AbortedError("every run failed; see results.csv");
  }
  return absl::OkStatus();
}

absl::Status Merge(const MergeFlags& f) {
  if (f.out.empty()) return absl::InvalidArgumentError("give --out DIR");
  if (f.dirs.empty()) return absl::InvalidArgumentError("give the shards' output directories");
  std::vector<eval::ShardRecords> shards;
  for (const std::string& d : f.dirs) {
    auto s = eval::ReadRunRecords(d);
    if (!s.ok()) return s.status();
    shards.push_back(std::move(*s));
  }
  auto records = eval::MergeShards(shards);
  if (!records.ok()) return records.status();
  const eval::ShardInfo& first = shards.front().info;
  const eval::ShardInfo info{1, 1, first.total_runs, first.fingerprint};
  if (auto s = eval::WriteEvaluationOutputs(info, *records, f.out); !s.ok()) return s;
  std::cout << "merged " << shards.size() << " shards, " << records->size() << " runs: wrote " << f.out
            << "/results.csv, runs.jsonl, tables.md, report.html\n";
  return absl::OkStatus();
}

}  // namespace

void RegisterEvalCommand(CLI::App& app) {
  auto f = std::make_shared<EvalFlags>();
  auto* cmd = app.add_subcommand("eval", "Reproduce the paper's tables on OSM maps: results.csv, tables.md, report.html");
  // --map and --out are checked by the command itself: `eval merge` needs neither.
  cmd->add_option("--map", f->maps, "OSM file of a world (repeatable; required)");
  cmd->add_option("--methods", f->methods,
                  absl::StrCat("Comma list of ", absl::StrJoin(localization::MethodNames(), ", "),
                               " (default deadreck,maplite,altpilot-l,altpilot)"));
  cmd->add_option("--noise", f->noise, "Map scale noise sweep, % (comma list; default 0,10,15,20)");
  cmd->add_option("--warp", f->warp, "Map warp sweep: amplitude of a smooth road displacement, m (comma list; default 0)");
  cmd->add_option("--fp", f->fp, "False-positive landmark sweep, % (e.g. 0,10,20,...,80)");
  cmd->add_option("--fn", f->fn, "False-negative landmark sweep, % (e.g. 0,10,20,...,80)");
  cmd->add_option("--landmark-noise", f->landmark_noise, "Landmark position noise sweep, sigma in m");
  cmd->add_flag("--combine", f->combine,
                "Apply the --noise, --fp, --fn, --landmark-noise and --warp values together in one corrupted map "
                "(one value each)");
  cmd->add_option("--fleet-drives", f->fleet_drives,
                  "Drive K audited missions through each corrupted world first, apply the findings, and run every "
                  "open-loop/global run before, healed and clean (phase column; DIR/findings.csv)");
  cmd->add_option("--scenarios", f->scenarios, "Start/goal pairs per map (default 10)");
  cmd->add_option("--seeds", f->seeds, "Repetitions of every run with seeds SEED, SEED+1, ... (default 3)");
  cmd->add_option("--seed", f->seed, "Seed of the scenarios and of the first repetition (default 1)");
  cmd->add_flag("--closed-loop", f->closed_loop, "Also drive every scenario on the car's own estimate (Table III)");
  cmd->add_flag("--no-global", f->no_global, "Skip the global-start runs (distance to converge)");
  cmd->add_option("--modes", f->modes, "Exactly these modes: open-loop,global,closed-loop (overrides the two flags)");
  cmd->add_flag("--via-grpc", f->via_grpc, "Run the open-loop runs through the services over loopback gRPC");
  cmd->add_option("--set", f->settings,
                  "KEY=VALUE of the localization config for the in-process runs (repeatable; e.g. "
                  "filter.recovery_global_after_m=0; keys in deploy/config/localization.yaml)");
  cmd->add_option("--jobs", f->jobs, "Runs in parallel (default: the number of cores)");
  cmd->add_option("--shard", f->shard,
                  "Run only slice I of N of the run list (runs with index % N = I-1; default 1/1); join with eval merge");
  cmd->add_option("--particles", f->particles, "Particles while tracking (default: the localization service's)");
  cmd->add_option("--max-ticks", f->max_ticks, "Stop every open-loop run after N ticks (quick checks; default: the route)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--traces", f->traces, "Also write every run's per-tick trace to DIR/traces/<run>.csv");
  cmd->add_option("--out", f->out, "Output directory (required)");

  auto m = std::make_shared<MergeFlags>();
  auto* merge = cmd->add_subcommand(
      "merge", "Merge the output directories of the shards of one evaluation into its results.csv, tables.md, report.html");
  merge->add_option("--out", m->out, "Output directory")->required();
  merge->add_option("dirs", m->dirs, "The shards' output directories (any order)")->required();
  merge->callback([m] { Exit(Merge(*m)); });
  cmd->callback([f, merge] {
    if (merge->parsed()) return;
    Exit(Run(*f));
  });
}

}  // namespace altpilot::cli
