#ifndef ALTPILOT_CLIENTS_CLI_STACK_H_
#define ALTPILOT_CLIENTS_CLI_STACK_H_

#include <memory>
#include <set>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "common/config.h"
#include "services/goal_gateway/server/goal_gateway_server.h"
#include "services/localization/server/localization_server.h"
#include "services/map/server/map_server.h"
#include "services/perception/server/perception_server.h"
#include "services/pilot/server/pilot_server.h"
#include "services/planner/server/planner_server.h"
#include "services/sim/server/sim_server.h"

// The whole product in one process: every service on its own gRPC server (real sockets), wired to
// each other by the addresses they actually got. `altpilot up`, `drive` and `demo` run it; the
// services are the same as `altpilot serve <name>` runs one at a time.
namespace altpilot::cli {

struct StackOptions {
  // One section per service, each as that service's own config file: map:, sim:, perception:,
  // localization:, planner:, pilot:, goal_gateway: (deploy/config/altpilot.yaml). Empty: all defaults.
  Config config;
  // Every server on a free port of 127.0.0.1, metrics off (drive, demo, tests), instead of the
  // configured addresses (up).
  bool free_ports = true;
  // Services to run here (default all); the others are reached at their configured addresses.
  std::set<std::string> services = {"map", "sim", "perception", "localization", "planner", "pilot", "goal_gateway"};
  // Overrides of the map section: the OSM file loaded at start, whether to import its landmarks,
  // and the landmark store.
  std::string map_osm;
  bool import_landmarks = true;
  std::string store_path;
  // The goal gateway's goal records (default: the config's; ":memory:" with free_ports).
  std::string goals_store_path;
};

// A deployment's config file (empty path: all defaults) with `key.path=value` overrides applied;
// its tls: section (if any) becomes the process's transport security (common/rpc/tls.h), so call
// it before any server or channel exists.
absl::StatusOr<Config> LoadDeploymentConfig(const std::string& path, const std::vector<std::string>& overrides);

// The stack a deployment config describes: its `services:` list (default all) on their configured
// addresses, the others reached at theirs (`up`, `drive --config`).
absl::StatusOr<StackOptions> ConfiguredStack(const Config& config);

// A service of a deployment and the address it listens on ("map", "0.0.0.0:50051").
struct ServiceEndpoint {
  std::string name, address;
};

// The addresses a deployment config gives the services it runs here (its `services:` list, in
// start order), and the gateway's REST API (`rest_url`, "http://host:port/v1/"; empty when the
// gateway does not run here or has no REST address): what `altpilot health --config` checks.
struct ConfiguredEndpoints {
  std::vector<ServiceEndpoint> services;
  std::string rest_url;
};
absl::StatusOr<ConfiguredEndpoints> EndpointsOf(const StackOptions& options);

class Stack {
 public:
  static absl::StatusOr<std::unique_ptr<Stack>> Start(const StackOptions& options);
  ~Stack();

  // host:port of each service (running here or configured).
  const std::string& map() const { return map_address_; }
  const std::string& sim() const { return sim_address_; }
  const std::string& perception() const { return perception_address_; }
  const std::string& localization() const { return localization_address_; }
  const std::string& planner() const { return planner_address_; }
  const std::string& pilot() const { return pilot_address_; }
  const std::string& goal_gateway() const { return goal_gateway_address_; }
  // "http://host:port/v1/" of the gateway's REST API (empty when it does not run here).
  const std::string& rest_url() const { return rest_url_; }
  // "http://host:port/" of the dashboard (empty when it is not built or the gateway runs elsewhere).
  const std::string& dashboard_url() const { return dashboard_url_; }
  // The gateway's tokens for this run when no tokens file is configured (else empty).
  std::string rider_token() const;
  std::string operator_token() const;
  // "name: host:port" lines (and metrics), in start order.
  std::vector<std::string> Describe() const;
  // The services running here with the addresses they got, in start order.
  std::vector<ServiceEndpoint> Serving() const;

  // Fault injection for the service-level tests: Stop shuts one service down (its port goes dark;
  // "map", "perception", "localization", "planner", "pilot" or "goal_gateway"), Restart starts it
  // again with the same config on the same ports. A restarted service keeps nothing in memory from
  // before (sessions, routes, the gateway's run tokens and an in-memory store are new).
  // INVALID_ARGUMENT for another name or a service that does not run here.
  absl::Status Stop(const std::string& service);
  absl::Status Restart(const std::string& service);
  void StopPerception() { (void)Stop("perception"); }
  absl::Status RestartPerception() { return Restart("perception"); }

  // The pilot running in this process (null when it runs elsewhere): for in-process observers
  // such as the drive recorder.
  pilot::server::Pilot* pilot_instance() { return pilot_ ? &pilot_->pilot() : nullptr; }
  // The goal gateway running in this process (null when it runs elsewhere).
  goal_gateway::server::GoalGateway* gateway_instance() { return goal_gateway_ ? &goal_gateway_->gateway() : nullptr; }

  void Shutdown();

 private:
  friend absl::StatusOr<ConfiguredEndpoints> EndpointsOf(const StackOptions& options);
  Stack() = default;
  // Each service's config from options, the addresses of the others filled in as configured.
  static absl::StatusOr<std::unique_ptr<Stack>> Configure(const StackOptions& options);
  // Starts one service from its config below, then pins that config to the ports it got.
  absl::Status Launch(const std::string& service);
  std::string DescribeService(const std::string& service) const;
  // A service's listen address from its config (after Launch: the port it got).
  const std::string& ConfiguredAddress(const std::string& service) const;
  bool Running(const std::string& service) const;

  StackOptions options_;
  // Each service's config, with the addresses of the services it calls filled in.
  map::server::MapServerConfig map_config_;
  rpc::ServerOptions sim_config_;
  perception::server::PerceptionServerConfig perception_config_;
  localization::server::LocalizationServerConfig localization_config_;
  planner::server::PlannerServerConfig planner_config_;
  pilot::server::PilotServerConfig pilot_config_;
  goal_gateway::server::GoalGatewayServerConfig gateway_config_;
  std::string map_address_, sim_address_, perception_address_, localization_address_, planner_address_,
      pilot_address_, goal_gateway_address_, rest_url_, dashboard_url_;
  std::vector<std::string> describe_;
  std::unique_ptr<map::server::MapServer> map_;
  std::unique_ptr<sim::server::SimServer> sim_;
  std::unique_ptr<perception::server::PerceptionServer> perception_;
  std::unique_ptr<localization::server::LocalizationServer> localization_;
  std::unique_ptr<planner::server::PlannerServer> planner_;
  std::unique_ptr<pilot::server::PilotServer> pilot_;
  std::unique_ptr<goal_gateway::server::GoalGatewayServer> goal_gateway_;
};

}  // namespace altpilot::cli

#endif  // ALTPILOT_CLIENTS_CLI_STACK_H_
