#include <iomanip>
#include <iostream>
#include <filesystem>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "absl/strings/str_split.h"
#include "clients/cli/commands.h"
#include "clients/eval/tick_bench.h"
#include "services/localization/localization_bench.h"
#include "services/map/town_generator.h"

namespace altpilot::cli {
namespace {

struct LocalizationBenchFlags {
  std::string particles = "1000,10000,100000";
  int landmarks = 20;
  bool json = false;
  uint64_t seed = 1;
};

absl::Status RunLocalization(const LocalizationBenchFlags& f) {
  std::vector<int> counts;
  for (const auto& part : absl::StrSplit(f.particles, ',')) {
    int n = 0;
    try {
      n = std::stoi(std::string(part));
    } catch (const std::exception&) {
      return absl::InvalidArgumentError("--particles must be a comma-separated list of integers");
    }
    if (n < 1 || n > 1000000) return absl::InvalidArgumentError("each --particles count must be in [1, 1000000]");
    counts.push_back(n);
  }
  auto rows = localization::RunLocalizationBench(counts, f.landmarks, f.seed);
  if (!rows.ok()) return rows.status();
  if (f.json) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& r : *rows) {
      out.push_back({{"particles", r.particles},
                     {"landmarks", r.landmarks},
                     {"points", r.points},
                     {"direct_ms", r.direct_ms},
                     {"fast_ms", r.fast_ms},
                     {"speedup", r.speedup},
                     {"match_ms", r.match_ms},
                     {"weights_ms", r.weights_ms},
                     {"total_ms", r.total_ms},
                     {"speedup_total", r.speedup_total},
                     {"max_rel_diff", r.max_rel_diff},
                     {"max_rel_diff_exact_roads", r.max_rel_diff_exact_roads},
                     {"direct_scaled_from", r.direct_scaled_from}});
    }
    std::cout << out.dump() << "\n";
    return absl::OkStatus();
  }
  std::cout << "particles landmarks points   direct_ms    match_ms  weights_ms    total_ms  speedup(total)  "
               "max_rel_diff  (direct timed on)\n";
  for (const auto& r : *rows) {
    std::cout << std::setw(9) << r.particles << std::setw(10) << r.landmarks << std::setw(7) << r.points
              << std::setw(12) << std::fixed << std::setprecision(2) << r.direct_ms << std::setw(12) << r.match_ms
              << std::setw(12) << r.weights_ms << std::setw(12) << r.total_ms << std::setw(16) << std::setprecision(0)
              << r.speedup_total << std::setw(14) << std::scientific
              << std::setprecision(1) << r.max_rel_diff << std::defaultfloat << "  (" << r.direct_scaled_from
              << " particles, scaled)\n";
  }
  return absl::OkStatus();
}

struct TickBenchFlags {
  std::string map;
  int ticks = 300;
  int particles = 2000;
  uint64_t seed = 1;
  bool json = false;
};

absl::Status RunTick(const TickBenchFlags& f) {
  eval::TickBenchOptions o;
  o.map_path = f.map;
  o.ticks = f.ticks;
  o.particles = f.particles;
  o.seed = f.seed;
  std::string generated;
  if (o.map_path.empty()) {  // the demo's town
    generated = (std::filesystem::temp_directory_path() / ("altpilot-bench-town-" + std::to_string(getpid()) + ".osm"))
                    .string();
    map::TownOptions town;
    town.seed = f.seed;
    town.size_m = 600;
    auto stats = map::WriteTown(town, generated);
    if (!stats.ok()) return stats.status();
    o.map_path = generated;
  }
  auto j = eval::RunTickBench(o);
  if (!generated.empty()) std::filesystem::remove(generated);
  if (!j.ok()) return j.status();
  if (f.json) {
    std::cout << j->dump() << "\n";
    return absl::OkStatus();
  }
  std::cout << "tick bench: " << f.ticks << " ticks, " << f.particles << " particles tracking, " << o.map_path << "\n";
  std::cout << "stage          in process: p50     p90     p99     max    over gRPC: p50     p90     p99     max  (ms)\n";
  for (const char* stage : {"vehicle", "perception", "localization", "planner", "tick"}) {
    std::cout << std::left << std::setw(14) << stage << std::right << std::fixed << std::setprecision(2);
    for (const char* side : {"in_process", "grpc"}) {
      std::cout << "            ";
      for (const char* q : {"p50", "p90", "p99", "max"}) std::cout << std::setw(8) << (*j)[side][stage][q].get<double>();
    }
    std::cout << "\n";
  }
  std::cout << "bytes per tick (median):";
  for (const auto& [stage, b] : (*j)["bytes_per_tick"].items()) std::cout << " " << stage << " " << b.get<double>();
  std::cout << "\nsimulated / wall time: " << (*j)["sim_to_wall_in_process"].get<double>() << "x in process, "
            << (*j)["sim_to_wall_grpc"].get<double>() << "x over gRPC\n";
  return absl::OkStatus();
}

}  // namespace

void RegisterBenchCommands(CLI::App& app) {
  auto* bench = app.add_subcommand("bench", "Benchmarks with a baseline run side by side");
  bench->require_subcommand(1);
  auto flags = std::make_shared<LocalizationBenchFlags>();
  auto* loc = bench->add_subcommand(
      "localization", "Algorithm 1 weights: the production path vs the direct form, same inputs, same weights");
  loc->add_option("--particles", flags->particles, "Comma-separated particle counts");
  loc->add_option("--landmarks", flags->landmarks, "Landmarks K")->check(CLI::Range(1, 1000));
  loc->add_option("--seed", flags->seed, "Seed of the synthetic scene");
  loc->add_flag("--json", flags->json, "One JSON array, an object per row");
  loc->callback([flags] { Exit(RunLocalization(*flags)); });
  auto tf = std::make_shared<TickBenchFlags>();
  auto* tick = bench->add_subcommand(
      "tick", "The closed-loop tick per stage, the same drive in process and over loopback gRPC side by side");
  tick->add_option("--map", tf->map, "OSM file (default: the demo's generated 600 m town)");
  tick->add_option("--ticks", tf->ticks, "Ticks of 0.1 s per side")->check(CLI::Range(10, 100000));
  tick->add_option("--particles", tf->particles, "Particles while tracking")->check(CLI::Range(1, 1000000));
  tick->add_option("--seed", tf->seed, "Seed of the route and the simulator");
  tick->add_flag("--json", tf->json,
                 "One JSON object: in_process / grpc {stage: {p50, p90, p99, max}} (ms), bytes_per_tick, "
                 "sim_to_wall_in_process, sim_to_wall_grpc");
  tick->callback([tf] { Exit(RunTick(*tf)); });
  AddGoalsBench(*bench);
}

}  // namespace altpilot::cli
