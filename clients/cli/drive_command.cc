// `altpilot drive`: one mission in simulation, through every service over gRPC.
#include <iostream>
#include <sstream>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "clients/cli/commands.h"
#include "clients/cli/flag_parsing.h"
#include "clients/cli/mission_runner.h"
#include "clients/cli/stack.h"
#include "services/localization/observation_model.h"

namespace altpilot::cli {
namespace {

struct DriveFlags {
  std::string map, goal_latlon, goal_xy, start_latlon, method = "altpilot", work_dir, config, record;
  std::vector<std::string> overrides;
  double noise = 0, max_sim_s = 600, reach_radius = 2.0, min_route = 300;
  uint64_t seed = 1;
  int particles = 0;
  bool global_start = false, json = false, oracle_world = false;
};

absl::Status Run(const DriveFlags& f) {
  MissionSpec spec;
  spec.map_path = f.map;
  if (!f.goal_latlon.empty() == !f.goal_xy.empty()) {
    return absl::InvalidArgumentError("give exactly one of --goal-latlon LAT,LON and --goal-xy X,Y");
  }
  if (!f.goal_latlon.empty()) {
    auto p = ParsePair(f.goal_latlon, "--goal-latlon");
    if (!p.ok()) return p.status();
    spec.goal_latlon = geo::LatLon{p->first, p->second};
    if (auto s = geo::ValidateLatLon(*spec.goal_latlon, "--goal-latlon"); !s.ok()) return s;
  } else {
    auto p = ParsePair(f.goal_xy, "--goal-xy");
    if (!p.ok()) return p.status();
    spec.goal_xy = Eigen::Vector2d(p->first, p->second);
  }
  if (!f.start_latlon.empty()) {
    auto p = ParsePair(f.start_latlon, "--start-latlon");
    if (!p.ok()) return p.status();
    spec.start_latlon = geo::LatLon{p->first, p->second};
    if (auto s = geo::ValidateLatLon(*spec.start_latlon, "--start-latlon"); !s.ok()) return s;
  }
  spec.method = f.method;
  spec.noise_pct = f.noise;
  spec.seed = f.seed;
  spec.global_start = f.global_start;
  spec.oracle_world = f.oracle_world;
  spec.particles = f.particles;
  spec.max_sim_s = f.max_sim_s;
  spec.reach_radius_m = f.reach_radius;
  spec.work_dir = f.work_dir;
  spec.min_route_m = f.min_route;
  std::vector<std::string> overrides = f.oracle_world ? OracleWorldOverrides() : std::vector<std::string>{};
  overrides.insert(overrides.end(), f.overrides.begin(), f.overrides.end());  // the caller's win
  spec.record_path = f.record;
  spec.localization_overrides = LocalizationOverrides(overrides);
  auto config = LoadDeploymentConfig(f.config, overrides);
  if (!config.ok()) return config.status();
  StackOptions so;
  if (f.config.empty()) {
    so.config = *config;
    so.store_path = ":memory:";
    so.services.erase("goal_gateway");  // a mission to a point: no goals to resolve
  } else {
    // A deployment's services (e.g. the car's half of deploy/car-edge/), the others reached where
    // the config says: the mission drives across the split.
    auto configured = ConfiguredStack(*config);
    if (!configured.ok()) return configured.status();
    so = *configured;
  }
  auto stack = Stack::Start(so);
  if (!stack.ok()) return stack.status();
  std::ostream& log = f.json ? std::cerr : std::cout;
  for (const std::string& line : (*stack)->Describe()) log << "service  " << line << "\n";
  auto r = RunMission(spec, **stack, log);
  if (!r.ok()) return r.status();
  log << "result   " << r->state << (r->reached ? " (reached)" : " (not reached)") << ": " << r->final_goal_error_m
      << " m from the goal (truth), mean position error " << r->ape_mean_m << " m over " << r->distance_m
      << " m driven, " << r->ticks << " ticks, " << r->sim_s << " s simulated in " << r->wall_s << " s ("
      << (r->wall_s > 0 ? r->sim_s / r->wall_s : 0) << "x real time), " << r->collisions << " collisions\n";
  if (f.json) std::cout << r->ToJson().dump() << std::endl;
  if (r->state != "ARRIVED") return absl::AbortedError(absl::StrCat("mission ended ", r->state, ": ", r->reason));
  return absl::OkStatus();
}

}  // namespace

void RegisterDriveCommand(CLI::App& app) {
  auto f = std::make_shared<DriveFlags>();
  auto* cmd = app.add_subcommand("drive", "Drive one mission in simulation through the services over gRPC");
  cmd->add_option("--map", f->map, "OSM file of the world (.osm/.osm.gz/.osm.bz2/.osm.pbf)")->required();
  cmd->add_option("--goal-latlon", f->goal_latlon, "Goal as LAT,LON");
  cmd->add_option("--goal-xy", f->goal_xy, "Goal as X,Y in the map frame (meters)");
  cmd->add_option("--start-latlon", f->start_latlon, "Start as LAT,LON (default: a seeded road pose >= 300 m of route away)");
  cmd->add_option("--method", f->method,
                  "Localization: altpilot | altpilot-l | maplite | deadreck, or an ablation: altpilot-noscale | "
                  "altpilot-noneg | altpilot-plain")
      ->check(CLI::IsMember(localization::MethodNames()));
  cmd->add_option("--noise", f->noise, "Map noise: the car's map scaled by this percentage")->check(CLI::Range(0.0, 50.0));
  cmd->add_option("--seed", f->seed, "Seed of the start, the sensors and the filter");
  cmd->add_flag("--global-start", f->global_start, "The filter starts uniform over the map (the car does not know where it is)");
  cmd->add_flag("--oracle-world", f->oracle_world,
                "The simulator's oracle world (the map is the world, near-oracle camera features, odometry drifting in "
                "scale and heading only): for plumbing checks and ablations, not for measurements");
  cmd->add_option("--particles", f->particles, "Particles while tracking (default: the localization service's)");
  cmd->add_option("--max-sim-s", f->max_sim_s, "Fail the mission after this much simulated time")->check(CLI::Range(1.0, 86400.0));
  cmd->add_option("--reach-radius", f->reach_radius, "`reached` = ARRIVED with the truth this close to the goal (m)");
  cmd->add_option("--work-dir", f->work_dir, "Where the car's (given) map is written (default: a temp dir)");
  cmd->add_option("--min-route", f->min_route, "Route length (m) at least, from the seeded start to the goal")
      ->check(CLI::Range(0.0, 100000.0));
  cmd->add_option("--config", f->config,
                  "Run the services of this deployment config (its services: list, configured addresses and TLS) "
                  "instead of every service on free loopback ports; the others are reached where it says");
  cmd->add_option("--set", f->overrides, "Config override key.path=value (repeatable), e.g. --set localization.particles=4000");
  cmd->add_option("--record", f->record,
                  "Record the drive as MCAP (Foxglove's schemas and the raw sensor frames; "
                  "`altpilot replay` reads it)");
  cmd->add_flag("--json", f->json, "Print one JSON object (the last line); progress goes to stderr");
  cmd->callback([f] { Exit(Run(*f)); });
}

}  // namespace altpilot::cli
