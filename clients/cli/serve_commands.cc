#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "absl/strings/str_cat.h"
#include "clients/cli/commands.h"
#include "common/config.h"
#include "common/logging.h"
#include "common/rpc/tls.h"
#include "services/map/server/map_server.h"
#include "clients/cli/serving_file.h"
#include "clients/cli/stack.h"
#include "services/localization/server/localization_server.h"
#include "services/perception/server/perception_server.h"
#include "services/sim/server/sim_server.h"

namespace altpilot::cli {
namespace {

struct ServeFlags {
  std::string config;
  int port = -1;
  int metrics_port = -1;
  std::vector<std::string> overrides;
};

absl::StatusOr<Config> LoadConfig(const ServeFlags& f) { return LoadDeploymentConfig(f.config, f.overrides); }

// Blocks SIGINT/SIGTERM in every thread (call before starting servers), then waits for one.
void BlockTerminationSignals(sigset_t* set) {
  sigemptyset(set);
  sigaddset(set, SIGINT);
  sigaddset(set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, set, nullptr);
}

void AddServeFlags(CLI::App* cmd, ServeFlags& f) {
  cmd->add_option("--config", f.config, "YAML config file (see deploy/config/)");
  cmd->add_option("--port", f.port, "gRPC port (0 = pick a free one); overrides server.address's port")
      ->check(CLI::Range(0, 65535));
  cmd->add_option("--metrics-port", f.metrics_port, "Prometheus /metrics port (0 = pick a free one)")
      ->check(CLI::Range(0, 65535));
  cmd->add_option("--set", f.overrides, "Config override key.path=value (repeatable), e.g. --set map.osm=town.osm");
}

std::string WithPort(const std::string& address, int port) {
  const auto colon = address.rfind(':');
  return absl::StrCat(colon == std::string::npos ? address : address.substr(0, colon), ":", port);
}

// Prints the machine-readable address lines (stdout; logs go to stderr), then serves until
// SIGINT/SIGTERM. `server` has address(), metrics_port(), Shutdown(), Wait().
template <typename Server>
void ServeUntilSignal(const std::string& name, Server& server, const std::string& metrics_address, sigset_t* signals) {
  std::cout << name << ": " << server.address() << "\n";
  if (server.metrics_port()) std::cout << "metrics: http://" << WithPort(metrics_address, server.metrics_port()) << "/metrics\n";
  std::cout.flush();
  int sig = 0;
  sigwait(signals, &sig);
  ALTPILOT_LOG(INFO) << "signal " << sig << ": shutting down " << name;
  server.Shutdown();
  server.Wait();
}

void ApplyPorts(const ServeFlags& flags, rpc::ServerOptions* options) {
  if (flags.port >= 0) options->address = WithPort(options->address, flags.port);
  if (flags.metrics_port >= 0) options->metrics_address = WithPort(options->metrics_address, flags.metrics_port);
}

}  // namespace

void RegisterServeCommands(CLI::App& app) {
  auto* serve = app.add_subcommand("serve", "Run one altpilot service until SIGINT/SIGTERM");
  serve->require_subcommand(1);
  auto flags = std::make_shared<ServeFlags>();

  auto* map_cmd = serve->add_subcommand("map", "The map service: OSM road network and landmark store over gRPC");
  AddServeFlags(map_cmd, *flags);
  map_cmd->callback([flags] {
    auto config = LoadConfig(*flags);
    Exit(config.status());
    auto mc = map::server::MapServerConfigFrom(*config);
    Exit(mc.status());
    ApplyPorts(*flags, &mc->server);
    sigset_t signals;
    BlockTerminationSignals(&signals);
    auto server = map::server::MapServer::Start(*mc);
    Exit(server.status());
    ServeUntilSignal("map", **server, mc->server.metrics_address, &signals);
  });

  auto* sim_cmd = serve->add_subcommand("sim", "The simulator: Reset a scenario, Step it, GetTruth, over gRPC");
  AddServeFlags(sim_cmd, *flags);
  sim_cmd->callback([flags] {
    auto config = LoadConfig(*flags);
    Exit(config.status());
    auto options = sim::server::SimServerOptionsFrom(*config);
    Exit(options.status());
    ApplyPorts(*flags, &*options);
    sigset_t signals;
    BlockTerminationSignals(&signals);
    auto server = sim::server::SimServer::Start(*options);
    Exit(server.status());
    ServeUntilSignal("sim", **server, options->metrics_address, &signals);
  });

  auto* perception_cmd =
      serve->add_subcommand("perception", "Perception: road segmentation, BEV ESDF and landmark matching over gRPC");
  AddServeFlags(perception_cmd, *flags);
  perception_cmd->callback([flags] {
    auto config = LoadConfig(*flags);
    Exit(config.status());
    auto pc = perception::server::PerceptionServerConfigFrom(*config);
    Exit(pc.status());
    ApplyPorts(*flags, &pc->server);
    sigset_t signals;
    BlockTerminationSignals(&signals);
    auto server = perception::server::PerceptionServer::Start(*pc);
    Exit(server.status());
    ServeUntilSignal("perception", **server, pc->server.metrics_address, &signals);
  });

  auto* localization_cmd = serve->add_subcommand(
      "localization", "Localization: particle-filter sessions (Initialize, Update, Watch) over gRPC");
  AddServeFlags(localization_cmd, *flags);
  localization_cmd->callback([flags] {
    auto config = LoadConfig(*flags);
    Exit(config.status());
    auto lc = localization::server::LocalizationServerConfigFrom(*config);
    Exit(lc.status());
    ApplyPorts(*flags, &lc->server);
    sigset_t signals;
    BlockTerminationSignals(&signals);
    auto server = localization::server::LocalizationServer::Start(*lc);
    Exit(server.status());
    ServeUntilSignal("localization", **server, lc->server.metrics_address, &signals);
  });

  auto* planner_cmd =
      serve->add_subcommand("planner", "Planner: A* routes, Frenet trajectories on the ESDF, Stanley + PID over gRPC");
  AddServeFlags(planner_cmd, *flags);
  planner_cmd->callback([flags] {
    auto config = LoadConfig(*flags);
    Exit(config.status());
    auto pc = planner::server::PlannerServerConfigFrom(*config);
    Exit(pc.status());
    ApplyPorts(*flags, &pc->server);
    sigset_t signals;
    BlockTerminationSignals(&signals);
    auto server = planner::server::PlannerServer::Start(*pc);
    Exit(server.status());
    ServeUntilSignal("planner", **server, pc->server.metrics_address, &signals);
  });

  auto* pilot_cmd = serve->add_subcommand("pilot", "Pilot: missions and the tick loop over the other services");
  AddServeFlags(pilot_cmd, *flags);
  pilot_cmd->callback([flags] {
    auto config = LoadConfig(*flags);
    Exit(config.status());
    auto pc = pilot::server::PilotServerConfigFrom(*config);
    Exit(pc.status());
    ApplyPorts(*flags, &pc->server);
    sigset_t signals;
    BlockTerminationSignals(&signals);
    auto server = pilot::server::PilotServer::Start(*pc);
    Exit(server.status());
    ServeUntilSignal("pilot", **server, pc->server.metrics_address, &signals);
  });

  auto* gateway_cmd = serve->add_subcommand(
      "goal_gateway", "Goal gateway: language / GPS / map-click goals to missions, gRPC and REST/JSON for apps");
  AddServeFlags(gateway_cmd, *flags);
  gateway_cmd->callback([flags] {
    auto config = LoadConfig(*flags);
    Exit(config.status());
    auto gc = goal_gateway::server::GoalGatewayServerConfigFrom(*config);
    Exit(gc.status());
    ApplyPorts(*flags, &gc->server);
    sigset_t signals;
    BlockTerminationSignals(&signals);
    auto server = goal_gateway::server::GoalGatewayServer::Start(*gc);
    Exit(server.status());
    if (!(*server)->rest_url().empty()) std::cout << "rest: " << (*server)->rest_url() << "\n";
    if (!(*server)->dashboard_url().empty()) std::cout << "dashboard: " << (*server)->dashboard_url() << "\n";
    if (!(*server)->gateway().run_rider_token().empty()) {
      std::cout << "token rider: " << (*server)->gateway().run_rider_token() << "\n"
                << "token operator: " << (*server)->gateway().run_operator_token() << "\n";
    }
    ServeUntilSignal("goal_gateway", **server, gc->server.metrics_address, &signals);
  });
}

void RegisterUpCommand(CLI::App& app) {
  auto* up = app.add_subcommand("up", "Every service on its configured ports until SIGINT/SIGTERM");
  auto flags = std::make_shared<ServeFlags>();
  auto osm = std::make_shared<std::string>();
  up->add_option("--config", flags->config,
                 "YAML with one section per service: map, sim, perception, localization, planner, pilot, "
                 "goal_gateway "
                 "(deploy/config/altpilot.yaml)");
  up->add_option("--set", flags->overrides, "Config override key.path=value (repeatable), e.g. --set map.map.osm=town.osm");
  up->add_option("--map", *osm, "OSM file the map service loads at start");
  auto serving_file = std::make_shared<std::string>();
  if (const char* env = std::getenv("ALTPILOT_SERVING_FILE")) *serving_file = env;
  up->add_option("--serving-file", *serving_file,
                 "Write what is served here (JSON) for `altpilot health` (default $ALTPILOT_SERVING_FILE)");
  up->callback([flags, osm, serving_file] {
    auto config = LoadConfig(*flags);
    Exit(config.status());
    auto o = ConfiguredStack(*config);
    Exit(o.status());
    o->map_osm = *osm;
    sigset_t signals;
    BlockTerminationSignals(&signals);
    auto stack = Stack::Start(*o);
    Exit(stack.status());
    for (const std::string& line : (*stack)->Describe()) std::cout << line << "\n";
    if (!serving_file->empty()) {
      const ServingFile serving{flags->config, flags->overrides, {(*stack)->Serving(), (*stack)->rest_url()}};
      Exit(WriteServingFile(*serving_file, serving));
    }
    std::cout << "ready: Ctrl-C stops every service" << std::endl;
    int sig = 0;
    sigwait(&signals, &sig);
    ALTPILOT_LOG(INFO) << "signal " << sig << ": shutting down every service";
    (*stack)->Shutdown();
    if (!serving_file->empty()) std::remove(serving_file->c_str());
  });
}

}  // namespace altpilot::cli
