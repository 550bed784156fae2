#include "clients/eval/evaluation.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_replace.h"
#include "absl/strings/str_split.h"
#include "clients/eval/closed_loop_run.h"
#include "clients/eval/report.h"
#include "clients/eval/run_backend.h"
#include "clients/eval/run_records.h"
#include "clients/eval/statistics.h"
#include "common/atomic_file.h"
#include "services/localization/observation_model.h"
#include "services/map/road_map.h"

namespace altpilot::eval {
namespace {

namespace fs = std::filesystem;

absl::Status CheckPercentages(const std::vector<double>& values, const char* flag) {
  if (values.empty()) return absl::InvalidArgumentError(absl::StrCat(flag, ": give at least one value"));
  for (double v : values) {
    if (!(v >= 0 && v <= 100)) {
      return absl::InvalidArgumentError(absl::StrCat(flag, ": ", v, " is not a percentage in [0, 100]"));
    }
  }
  return absl::OkStatus();
}

std::vector<Condition> Conditions(const EvalOptions& o) {
  std::vector<Condition> out;
  const auto add = [&out](Condition c) {
    for (const Condition& e : out) {
      if (e.noise_pct == c.noise_pct && e.fp_pct == c.fp_pct && e.fn_pct == c.fn_pct &&
          e.landmark_noise_m == c.landmark_noise_m && e.warp_m == c.warp_m) {
        return;
      }
    }
    out.push_back(c);
  };
  if (o.combine) {
    // One corrupted map with every value at once (ValidateEvalOptions: one value each).
    add({o.noise_pct.front(), o.fp_pct.front(), o.fn_pct.front(), o.landmark_noise_m.front(), o.warp_m.front()});
    return out;
  }
  for (double v : o.noise_pct) add({v, 0, 0, 0});
  for (double v : o.fp_pct) add({0, v, 0, 0});
  for (double v : o.fn_pct) add({0, 0, v, 0});
  for (double v : o.landmark_noise_m) add({0, 0, 0, v});
  for (double v : o.warp_m) add({0, 0, 0, 0, v});
  return out;
}

// A corrupted world: the map, the condition and the seed (what a fleet phase heals).
std::string WorldKey(const RunSpec& r) {
  const Condition& c = r.condition;
  return absl::StrFormat("%s|%.17g|%.17g|%.17g|%.17g|%.17g|%d", r.map_path, c.noise_pct, c.warp_m, c.fp_pct, c.fn_pct,
                         c.landmark_noise_m, static_cast<int64_t>(r.seed));
}

bool UsesLandmarks(const std::string& method) { return localization::MethodUsesLandmarks(method); }

// A sweep of the map's geometry (scale or warp) with error-free landmarks.
bool IsNoiseSweep(const Condition& c) { return c.fp_pct == 0 && c.fn_pct == 0 && c.landmark_noise_m == 0; }

std::string Cell(const std::optional<double>& v) { return v ? absl::StrFormat("%.4f", *v) : std::string(); }

std::string CsvText(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace

absl::Status ValidateEvalOptions(const EvalOptions& o) {
  if (o.maps.empty()) return absl::InvalidArgumentError("give at least one --map FILE");
  for (const std::string& m : o.maps) {
    std::error_code ec;
    if (!fs::is_regular_file(m, ec)) return absl::NotFoundError(absl::StrCat("map file '", m, "' does not exist"));
    std::ifstream probe(m);
    if (!probe) return absl::PermissionDeniedError(absl::StrCat("map file '", m, "' is not readable"));
  }
  if (o.methods.empty()) return absl::InvalidArgumentError("give at least one method");
  if (!o.localization_overrides.empty()) {
    if (o.via_grpc || o.closed_loop) {
      return absl::InvalidArgumentError("--set applies to in-process runs only: not with --via-grpc or closed-loop runs");
    }
    if (auto s = ValidateLocalizationOverrides(o.localization_overrides); !s.ok()) {
      return absl::InvalidArgumentError(absl::StrCat("--set: ", s.message()));
    }
  }
  const std::vector<std::string>& known = localization::MethodNames();
  for (const std::string& m : o.methods) {
    if (std::find(known.begin(), known.end(), m) == known.end()) {
      return absl::InvalidArgumentError(
          absl::StrCat("unknown method '", m, "' (known: ", absl::StrJoin(known, ", "), ")"));
    }
  }
  if (auto s = CheckPercentages(o.noise_pct, "--noise"); !s.ok()) return s;
  if (auto s = CheckPercentages(o.fp_pct, "--fp"); !s.ok()) return s;
  if (auto s = CheckPercentages(o.fn_pct, "--fn"); !s.ok()) return s;
  for (double v : o.landmark_noise_m) {
    if (!(v >= 0 && v <= 100)) {
      return absl::InvalidArgumentError(absl::StrCat("--landmark-noise: ", v, " m is not in [0, 100]"));
    }
  }
  if (o.warp_m.empty()) return absl::InvalidArgumentError("--warp: give at least one value");
  for (double v : o.warp_m) {
    if (!(v >= 0 && v <= 100)) return absl::InvalidArgumentError(absl::StrCat("--warp: ", v, " m is not in [0, 100]"));
  }
  if (o.combine && (o.noise_pct.size() != 1 || o.fp_pct.size() != 1 || o.fn_pct.size() != 1 ||
                    o.landmark_noise_m.size() != 1 || o.warp_m.size() != 1)) {
    return absl::InvalidArgumentError(
        "--combine applies one corrupted map: give one value each to --noise, --fp, --fn, --landmark-noise, --warp");
  }
  if (o.fleet_drives < 0 || o.fleet_drives > 100) return absl::InvalidArgumentError("--fleet-drives must be in [0, 100]");
  if (o.fleet_drives > 0 && (o.closed_loop || o.via_grpc)) {
    return absl::InvalidArgumentError(
        "--fleet-drives runs the open-loop and global modes in process: not with closed-loop runs or --via-grpc");
  }
  if (o.shard_count < 1 || o.shard_index < 1 || o.shard_index > o.shard_count) {
    return absl::InvalidArgumentError(
        absl::StrCat("--shard ", o.shard_index, "/", o.shard_count, ": want I/N with 1 ≤ I ≤ N"));
  }
  if (!o.open_loop_runs && !o.global && !o.closed_loop) return absl::InvalidArgumentError("no mode to run");
  if (o.scenarios < 1 || o.scenarios > 100) return absl::InvalidArgumentError("--scenarios must be in [1, 100]");
  if (o.seeds < 1 || o.seeds > 100) return absl::InvalidArgumentError("--seeds must be in [1, 100]");
  if (o.jobs < 0 || o.jobs > 256) return absl::InvalidArgumentError("--jobs must be in [0, 256]");
  if (o.out_dir.empty()) return absl::InvalidArgumentError("give --out DIR");
  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  if (ec || !fs::is_directory(o.out_dir)) {
    return absl::PermissionDeniedError(
        absl::StrCat("output directory '", o.out_dir, "' cannot be created: ", ec ? ec.message() : "not a directory"));
  }
  const std::string probe = (fs::path(o.out_dir) / absl::StrCat(".write-test-", getpid())).string();
  {
    std::ofstream out(probe);
    if (!out) return absl::PermissionDeniedError(absl::StrCat("output directory '", o.out_dir, "' is not writable"));
  }
  fs::remove(probe, ec);
  return absl::OkStatus();
}

absl::StatusOr<EvalPlan> PlanEvaluation(const EvalOptions& o) {
  if (auto s = ValidateEvalOptions(o); !s.ok()) return s;
  EvalPlan plan;
  const std::vector<Condition> conditions = Conditions(o);
  for (size_t mi = 0; mi < o.maps.size(); ++mi) {
    auto map = map::RoadMap::Load(o.maps[mi]);
    if (!map.ok()) return map.status();
    auto scenarios = MakeScenarios(*map, o.scenarios, o.seed, o.scenario);
    if (!scenarios.ok()) return scenarios.status();
    if (static_cast<int>(scenarios->size()) < o.scenarios) {
      plan.notes.push_back(absl::StrCat(o.maps[mi], ": ", scenarios->size(), " of ", o.scenarios,
                                        " scenarios found within the route bounds"));
    }
    const std::string name = fs::path(o.maps[mi]).filename().string();
    // A fleet drives the same streets every day: its audited drives go over the evaluated
    // start/goal pairs in turn (drive k: scenario k mod the count), each with its own sensors.
    if (o.fleet_drives > 0) plan.fleet_scenarios.push_back(*scenarios);
    for (int si = 0; si < static_cast<int>(scenarios->size()); ++si) {
      for (int k = 0; k < o.seeds; ++k) {
        for (const Condition& c : conditions) {
          for (const std::string& method : o.methods) {
            // Landmark errors cannot change a method that uses no landmarks: not run for them.
            if (!IsNoiseSweep(c) && !UsesLandmarks(method)) continue;
            RunSpec r{name, o.maps[mi], method, kModeOpenLoop, c, si, o.seed + static_cast<uint64_t>(k)};
            // (index is set below, over the whole list)
            if (o.open_loop_runs) plan.runs.push_back(r);
            // Dead reckoning cannot localize from nothing and is not in the paper's Tables II/III.
            if (method == "deadreck" || !IsNoiseSweep(c)) continue;
            if (o.global) {
              r.mode = kModeGlobal;
              plan.runs.push_back(r);
            }
            // The closed-loop mission has no warp setting: warp is an open-loop sweep.
            if (o.closed_loop && c.warp_m == 0) {
              r.mode = kModeClosedLoop;
              plan.runs.push_back(r);
            }
          }
        }
      }
    }
    plan.scenarios.push_back(std::move(*scenarios));
  }
  if (o.fleet_drives > 0) {
    std::vector<RunSpec> phased;
    for (RunSpec r : plan.runs) {
      if (!UsesLandmarks(r.method)) {
        phased.push_back(r);
        continue;
      }
      r.phase = "before";
      phased.push_back(r);
      r.phase = "healed";
      phased.push_back(r);
      r.phase = "clean";
      r.condition.fp_pct = r.condition.fn_pct = r.condition.landmark_noise_m = 0;
      phased.push_back(r);
    }
    plan.runs = std::move(phased);
  }
  for (size_t i = 0; i < plan.runs.size(); ++i) plan.runs[i].index = static_cast<int>(i);
  plan.total_runs = static_cast<int>(plan.runs.size());
  plan.fingerprint = PlanFingerprint(plan.runs);
  if (o.shard_count > 1) {
    // Round robin: every shard gets a share of every map, method and mode (similar run times).
    std::vector<RunSpec> mine;
    for (const RunSpec& r : plan.runs) {
      if (r.index % o.shard_count == o.shard_index - 1) mine.push_back(r);
    }
    plan.runs = std::move(mine);
  }
  return plan;
}

std::vector<RunRecord> RunEvaluation(const EvalOptions& o, const EvalPlan& plan, const ProgressFn& progress,
                                     FleetReport* fleet) {
  std::vector<RunRecord> records(plan.runs.size());
  std::map<std::string, size_t> map_index;
  for (size_t i = 0; i < o.maps.size(); ++i) map_index[o.maps[i]] = i;
  const int cores = o.jobs > 0 ? o.jobs : static_cast<int>(std::thread::hardware_concurrency());
  const int jobs = std::max(1, std::min<int>(cores, static_cast<int>(plan.runs.size())));
  const fs::path work_root = fs::path(o.out_dir) / absl::StrCat(".work-", getpid());

  // The fleet phase: the audited drives through every world a healed run is made in, in parallel
  // over the worlds (each world's drives in order, so its findings do not depend on --jobs).
  std::map<std::string, absl::StatusOr<FleetOutcome>> fleets;
  if (o.fleet_drives > 0) {
    std::vector<const RunSpec*> worlds;
    for (const RunSpec& r : plan.runs) {
      if (r.phase == "healed" && !fleets.count(WorldKey(r))) {
        fleets.emplace(WorldKey(r), absl::InternalError("not run"));
        worlds.push_back(&r);
      }
    }
    std::atomic<size_t> next_world{0};
    std::mutex fleet_mu;
    const auto fleet_worker = [&] {
      std::unique_ptr<RunBackend> backend;
      for (size_t i = next_world++; i < worlds.size(); i = next_world++) {
        const RunSpec& w = *worlds[i];
        const std::string dir = (work_root / absl::StrCat("fleet-", i)).string();
        std::error_code ec;
        fs::create_directories(dir, ec);
        absl::StatusOr<FleetOutcome> outcome = absl::InternalError("not run");
        if (!backend) {
          auto b = MakeInProcessBackend(o.localization_overrides);
          if (b.ok()) backend = std::move(*b);
          else outcome = b.status();
        }
        if (ec) {
          outcome = absl::PermissionDeniedError(absl::StrCat("cannot create ", dir, ": ", ec.message()));
        } else if (backend) {
          outcome = RunFleet(w, plan.fleet_scenarios[map_index.at(w.map_path)], o.fleet_drives, *backend, dir,
                             o.open_loop);
        }
        fs::remove_all(dir, ec);
        std::lock_guard<std::mutex> lock(fleet_mu);
        fleets.at(WorldKey(w)) = std::move(outcome);
      }
    };
    std::vector<std::thread> threads;
    for (int j = 0; j < std::max(1, std::min<int>(cores, static_cast<int>(worlds.size()))); ++j) {
      threads.emplace_back(fleet_worker);
    }
    for (auto& t : threads) t.join();
    if (fleet != nullptr) {
      for (const RunSpec* w : worlds) {
        const auto& outcome = fleets.at(WorldKey(*w));
        if (!outcome.ok()) {
          fleet->errors.push_back(absl::StrCat(w->map, " seed ", w->seed, ": ", outcome.status().message()));
          continue;
        }
        ++fleet->worlds;
        fleet->drives += outcome->drives;
        fleet->evidence_batches += outcome->evidence_batches;
        auto& scores = fleet->by_map[w->map];
        for (const auto& [kind, s] : outcome->scores) {
          FindingScore& t = scores[kind];
          t.proposed += s.proposed, t.correct += s.correct, t.relevant += s.relevant, t.recalled += s.recalled;
        }
        for (const map::Finding& f : outcome->findings) ++fleet->applied[w->map][f.kind];
      }
    }
  }

  std::atomic<size_t> next{0};
  std::mutex mu;
  int done = 0;
  const auto worker = [&] {
    std::unique_ptr<RunBackend> backend;
    absl::Status backend_status;
    for (size_t i = next++; i < plan.runs.size(); i = next++) {
      const RunSpec& spec = plan.runs[i];
      const Scenario& scenario = plan.scenarios[map_index.at(spec.map_path)][spec.scenario];
      const std::string dir = (work_root / std::to_string(i)).string();
      std::error_code ec;
      fs::create_directories(dir, ec);
      absl::StatusOr<RunRecord> r = absl::InternalError("not run");
      if (ec) {
        r = absl::PermissionDeniedError(absl::StrCat("cannot create ", dir, ": ", ec.message()));
      } else if (spec.mode == kModeClosedLoop) {
        r = RunClosedLoop(spec, scenario, dir);
      } else {
        if (!backend && backend_status.ok()) {
          auto b = o.via_grpc ? MakeGrpcBackend() : MakeInProcessBackend(o.localization_overrides);
          if (b.ok()) backend = std::move(*b);
          else backend_status = b.status();
        }
        RunExtras extras;
        if (spec.phase == "healed") {
          const auto& outcome = fleets.at(WorldKey(spec));
          if (outcome.ok()) extras.landmarks = &outcome->healed;
        }
        if (spec.phase == "healed" && extras.landmarks == nullptr) {
          r = absl::FailedPreconditionError(
              absl::StrCat("the fleet phase failed: ", fleets.at(WorldKey(spec)).status().message()));
        } else {
          r = backend ? RunOpenLoop(spec, scenario, *backend, dir, o.open_loop, extras)
                      : absl::StatusOr<RunRecord>(backend_status);
        }
      }
      fs::remove_all(dir, ec);
      RunRecord record;
      if (r.ok()) {
        record = std::move(*r);
      } else {
        record.spec = spec;
        record.goal_category = scenario.goal_category;
        record.route_length_m = scenario.route_length_m;
        record.error = std::string(r.status().message());
      }
      std::lock_guard<std::mutex> lock(mu);
      records[i] = std::move(record);
      ++done;
      if (progress) progress(done, static_cast<int>(plan.runs.size()), records[i]);
    }
  };
  std::vector<std::thread> threads;
  for (int j = 0; j < jobs; ++j) threads.emplace_back(worker);
  for (auto& t : threads) t.join();
  std::error_code ec;
  fs::remove_all(work_root, ec);
  return records;
}

std::string ResultsCsv(const std::vector<RunRecord>& records) {
  bool phased = false;
  for (const RunRecord& r : records) phased |= !r.spec.phase.empty();
  std::ostringstream out;
  out << "map,method,mode,noise_pct,warp_m,fp_pct,fn_pct,landmark_noise_m,seed,scenario,goal_category,"
         "route_length_m,distance_m,ape_m,ape_median_m,max_error_m,recall_at_1,recall_at_3,recall_at_5,dclr_5_m,"
         "dclr_10_m,dclr_20_m,truth_dclr_10_m,variance_m2,inside_95_pct,confident_wrong_ticks,lost,converged,"
         "converge_m,reach_m,collisions,state,reason,error,wall_s"
      << (phased ? ",phase\n" : "\n");
  for (const RunRecord& r : records) {
    const RunSpec& s = r.spec;
    const bool measured = r.error.empty();
    out << CsvText(s.map) << ',' << s.method << ',' << s.mode << ',' << s.condition.noise_pct << ','
        << s.condition.warp_m << ',' << s.condition.fp_pct << ',' << s.condition.fn_pct << ','
        << s.condition.landmark_noise_m << ',' << s.seed << ',' << s.scenario << ',' << CsvText(r.goal_category)
        << ',' << absl::StrFormat("%.1f", r.route_length_m) << ',' << absl::StrFormat("%.1f", r.distance_m) << ','
        << Cell(r.ape_m) << ',' << Cell(r.ape_median_m) << ',' << Cell(r.max_error_m) << ',' << Cell(r.recall_at_1)
        << ',' << Cell(r.recall_at_3) << ',' << Cell(r.recall_at_5) << ',' << Cell(r.dclr_5_m) << ','
        << Cell(r.dclr_10_m) << ',' << Cell(r.dclr_20_m) << ',' << Cell(r.truth_dclr_10_m) << ','
        << Cell(r.variance_m2) << ',' << Cell(r.inside_95_pct) << ','
        << (r.confident_wrong_ticks ? absl::StrCat(static_cast<int64_t>(*r.confident_wrong_ticks)) : "") << ','
        << (measured ? (r.went_lost ? "1" : "0") : "") << ','
        << (r.converged ? (*r.converged ? "1" : "0") : "") << ',' << Cell(r.converge_m) << ',' << Cell(r.reach_m)
        << ',' << (r.collisions ? absl::StrCat(static_cast<int64_t>(*r.collisions)) : "") << ','
        << CsvText(r.state) << ',' << CsvText(r.reason) << ',' << CsvText(r.error) << ','
        << absl::StrFormat("%.1f", r.wall_s);
    if (phased) out << ',' << s.phase;
    out << '\n';
  }
  return out.str();
}

std::vector<RunRecord> PhaseRecords(const std::vector<RunRecord>& records, const std::string& phase) {
  std::vector<RunRecord> out;
  for (const RunRecord& r : records) {
    // Runs of methods without landmarks have no phase: they belong with the corrupted map's.
    if (r.spec.phase == phase || (phase == "before" && r.spec.phase.empty())) out.push_back(r);
  }
  return out;
}

std::string FleetMarkdown(const std::vector<RunRecord>& records, const FleetReport& fleet) {
  std::string out = absl::StrFormat(
      "## The map that heals\n\n%d world(s), %d audited drives, %d evidence batches.\n\n"
      "APE (m), open-loop runs, median [95 %% CI] (n):\n\n| map | method | before | healed | clean |\n"
      "|---|---|---|---|---|\n",
      fleet.worlds, fleet.drives, fleet.evidence_batches);
  std::map<std::pair<std::string, std::string>, std::map<std::string, std::vector<double>>> ape;
  for (const RunRecord& r : records) {
    if (r.spec.phase.empty() || r.spec.mode != kModeOpenLoop || !r.ape_m) continue;
    ape[{r.spec.map, r.spec.method}][r.spec.phase].push_back(*r.ape_m);
  }
  for (const auto& [key, phases] : ape) {
    out += absl::StrCat("| ", key.first, " | ", key.second);
    for (const char* phase : {"before", "healed", "clean"}) {
      const auto it = phases.find(phase);
      if (it == phases.end()) {
        out += " | —";
        continue;
      }
      const auto median = Median(it->second);
      const auto ci = BootstrapMedianCi(it->second);
      out += absl::StrFormat(" | %.2f", median.value_or(std::nan("")));
      if (ci) out += absl::StrFormat(" [%.2f, %.2f]", ci->lo, ci->hi);
      out += absl::StrFormat(" (%d)", static_cast<int>(it->second.size()));
    }
    out += " |\n";
  }
  out += "\nFindings (findings.csv):\n\n| map | kind | proposed | correct | precision | recall |\n"
         "|---|---|---|---|---|---|\n";
  const std::string csv = FindingsCsv(fleet.by_map);
  bool header = true;
  for (const std::string& line : std::vector<std::string>(absl::StrSplit(csv, '\n', absl::SkipEmpty()))) {
    if (header) {
      header = false;
      continue;
    }
    out += absl::StrCat("| ", absl::StrReplaceAll(line, {{",", " | "}}), " |\n");
  }
  // Over every map: the counts behind the ratios (recall's denominator: errors a drive passed).
  out += "\nOver every map:\n\n| kind | proposed | correct | precision | errors passed | found | recall |\n"
         "|---|---|---|---|---|---|---|\n";
  std::map<map::FindingKind, FindingScore> all;
  for (const auto& [name, scores] : fleet.by_map) {
    for (const auto& [kind, sc] : scores) {
      FindingScore& t = all[kind];
      t.proposed += sc.proposed, t.correct += sc.correct, t.relevant += sc.relevant, t.recalled += sc.recalled;
    }
  }
  const auto ratio = [](int a, int b) { return b > 0 ? absl::StrFormat("%.3f", static_cast<double>(a) / b) : ""; };
  for (const auto& [kind, t] : all) {
    out += absl::StrCat("| ", std::string(map::FindingKindName(kind)), " | ", t.proposed, " | ", t.correct, " | ",
                        ratio(t.correct, t.proposed), " | ", t.relevant, " | ", t.recalled, " | ",
                        ratio(t.recalled, t.relevant), " |\n");
  }
  for (const std::string& e : fleet.errors) out += absl::StrCat("\nfleet phase failed: ", e, "\n");
  return out;
}

absl::Status WriteResultsCsv(const std::vector<RunRecord>& records, const std::string& path) {
  return WriteFileAtomically(path, ResultsCsv(records));
}

absl::Status WriteEvaluationOutputs(const ShardInfo& info, const std::vector<RunRecord>& records,
                                    const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return absl::PermissionDeniedError(absl::StrCat("cannot create output directory '", dir, "': ", ec.message()));
  if (auto s = WriteResultsCsv(records, (fs::path(dir) / "results.csv").string()); !s.ok()) return s;
  bool phased = false;
  for (const RunRecord& r : records) phased |= !r.spec.phase.empty();
  if (!phased) {
    if (auto s = WriteReports(records, dir); !s.ok()) return s;
  } else {
    // A fleet evaluation: the tables of the corrupted map here, those of the healed and the clean
    // map in their own directories (results.csv holds them all, with the phase column).
    if (auto s = WriteReports(PhaseRecords(records, "before"), dir); !s.ok()) return s;
    for (const char* phase : {"healed", "clean"}) {
      if (auto s = WriteReports(PhaseRecords(records, phase), (fs::path(dir) / phase).string()); !s.ok()) return s;
    }
  }
  return WriteRunRecords(info, records, dir);  // last: its presence means the directory is complete
}

absl::Status WriteTraces(const std::vector<RunRecord>& records, const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return absl::PermissionDeniedError(absl::StrCat("cannot create ", dir, ": ", ec.message()));
  for (size_t i = 0; i < records.size(); ++i) {
    const RunRecord& r = records[i];
    std::ostringstream out;
    out << "distance_m,true_x,true_y,est_x,est_y,error_m,sigma_m\n";
    for (const TracePoint& t : r.trace) {
      out << absl::StrFormat("%.2f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f\n", t.distance_m, t.true_x, t.true_y, t.est_x, t.est_y,
                             t.error_m, t.sigma_m);
    }
    std::string name = absl::StrCat(i, "-", r.spec.map, "-", r.spec.method, "-", r.spec.mode, ".csv");
    for (char& c : name) c = std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.' ? c : '_';
    if (auto s = WriteFileAtomically((fs::path(dir) / name).string(), out.str()); !s.ok()) return s;
  }
  return absl::OkStatus();
}

}  // namespace altpilot::eval
