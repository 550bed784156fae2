// `altpilot demo`: the built-in main job. Generates a town, starts every service on free ports
// (real gRPC over loopback), and drives one mission from a seeded start at least 300 m of route
// away, from a global start (the car does not know where it is: the filter starts uniform over the
// town; --known-start tells it the start with a small covariance), to a goal away from any
// intersection; prints what happened and where it went.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>

#include "absl/strings/str_cat.h"
#include "clients/cli/commands.h"
#include "clients/cli/mission_runner.h"
#include "clients/cli/stack.h"
#include "services/map/road_map.h"
#include "services/map/town_generator.h"

namespace altpilot::cli {
namespace {

struct DemoFlags {
  uint64_t seed = 1;
  double size_m = 600;
  std::string dir;
  std::string method = "altpilot";
  bool known_start = false;
};

// A goal on a road at least 30 m from every intersection (the paper's "not near" goals), seeded.
absl::StatusOr<Eigen::Vector2d> GoalAwayFromIntersections(const map::RoadMap& m, uint64_t seed) {
  for (const geo::Pose2& p : m.SamplePoses(500, seed * 31 + 7, false)) {
    auto rp = m.index().Nearest(p.translation());
    if (!rp) continue;
    auto hit = m.index().NearestIntersection(rp->point);
    if (hit && hit->distance_m >= 30.0) return rp->point;
  }
  return absl::NotFoundError("no road point of the town is 30 m from every intersection");
}

absl::Status RunDemo(const DemoFlags& f) {
  const auto t0 = std::chrono::steady_clock::now();
  std::string dir = f.dir;
  if (dir.empty()) dir = (std::filesystem::temp_directory_path() / absl::StrCat("altpilot-demo-", getpid())).string();
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return absl::PermissionDeniedError(absl::StrCat("cannot create ", dir, ": ", ec.message()));
  const std::string osm = dir + "/town.osm";
  map::TownOptions town;
  town.seed = f.seed;
  town.size_m = f.size_m;
  auto stats = map::WriteTown(town, osm);
  if (!stats.ok()) return stats.status();
  std::cout << std::fixed << std::setprecision(2) << "town     " << stats->town_name << ": " << stats->road_ways
            << " streets, " << stats->road_km << " km, " << stats->landmarks << " landmarks, " << stats->buildings
            << " buildings -> " << osm << "\n";
  auto m = map::RoadMap::Load(osm);
  if (!m.ok()) return m.status();
  auto goal = GoalAwayFromIntersections(**m, f.seed);
  if (!goal.ok()) return goal.status();

  StackOptions so;
  so.store_path = dir + "/landmarks.db";
  auto stack = Stack::Start(so);
  if (!stack.ok()) return stack.status();
  for (const std::string& line : (*stack)->Describe()) std::cout << "service  " << line << "\n";

  MissionSpec spec;
  spec.map_path = osm;
  spec.goal_xy = *goal;
  spec.global_start = !f.known_start;
  spec.seed = f.seed;
  spec.method = f.method;
  spec.work_dir = dir;
  auto r = RunMission(spec, **stack, std::cout);
  if (!r.ok()) return r.status();
  const std::string result_path = dir + "/result.json";
  std::ofstream(result_path) << r->ToJson().dump(2) << "\n";
  std::cout << "result   " << r->state << (r->reached ? ", reached" : ", NOT reached") << ": stopped "
            << r->final_goal_error_m << " m from the goal (truth) after " << r->distance_m << " m on a "
            << r->route_length_m << " m route; converged after " << r->converged_after_m << " m"
            << (f.known_start ? "" : " from a global start") << "; mean position error " << r->ape_mean_m << " m\n";
  std::cout << "speed    " << r->ticks << " ticks, " << r->sim_s << " s simulated in " << r->wall_s << " s ("
            << (r->wall_s > 0 ? r->sim_s / r->wall_s : 0) << "x real time); tick p50 "
            << r->latency.value("tick", nlohmann::json::object()).value("p50", 0.0) << " ms\n";
  std::cout << "outputs  " << result_path << " (the run as JSON), " << osm << " (the town), " << dir
            << "/given.osm (the car's map)\n";
  std::cout << "done     in " << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()
            << " s\n";
  if (r->state != "ARRIVED") return absl::AbortedError(absl::StrCat("the mission ended ", r->state, ": ", r->reason));
  return absl::OkStatus();
}

}  // namespace

void RegisterDemoCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("demo", "The built-in demo: a generated town, one mission through every service");
  auto flags = std::make_shared<DemoFlags>();
  cmd->add_option("--seed", flags->seed, "Town and mission seed");
  cmd->add_option("--size", flags->size_m, "Town size in meters")->check(CLI::Range(200.0, 5000.0));
  cmd->add_option("--method", flags->method, "Localization: altpilot | altpilot-l | maplite | deadreck")
      ->check(CLI::IsMember({"altpilot", "altpilot-l", "maplite", "deadreck"}));
  cmd->add_flag("--known-start", flags->known_start,
                 "Start the filter around the true start (±1 m) instead of uniform over the town");
  cmd->add_option("--dir", flags->dir, "Where to write the town, the landmark store and the result (default: a temp dir)");
  cmd->callback([flags] { Exit(RunDemo(*flags)); });
}

}  // namespace altpilot::cli
