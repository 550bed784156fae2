#ifndef ALTPILOT_SERVICES_GOAL_GATEWAY_SERVER_GOAL_GATEWAY_SERVER_H_
#define ALTPILOT_SERVICES_GOAL_GATEWAY_SERVER_GOAL_GATEWAY_SERVER_H_

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "common/config.h"
#include "common/rpc/server_runner.h"
#include "services/goal_gateway/server/goal_gateway.h"
#include "services/goal_gateway/server/goal_grpc_service.h"
#include "services/goal_gateway/server/rest_server.h"

namespace altpilot::goal_gateway::server {

inline constexpr int kDefaultGoalGatewayPort = 50055;
inline constexpr int kDefaultGoalGatewayMetricsPort = 9155;
inline constexpr int kDefaultRestPort = 8080;

// `altpilot serve goal_gateway` config (deploy/config/goal_gateway.yaml documents every key):
//   server.address / server.metrics_address / server.workers, rest.address / rest.max_body_bytes /
//   rest.dashboard_dir (default: the source tree's clients/dashboard/dist),
//   map_service, vehicles ["id=host:port", ...], default_vehicle, auth.tokens_file /
//   auth.rate_per_s / auth.burst, goals.store, llm.url / llm.model / llm.api_key_env /
//   llm.deadline_ms, resolver.*, mission.* (riders' mission options), deadline_ms.
struct GoalGatewayServerConfig {
  rpc::ServerOptions server;
  int workers = 4;
  RestOptions rest;
  GatewayOptions gateway;
};

absl::StatusOr<GoalGatewayServerConfig> GoalGatewayServerConfigFrom(const Config& config);

// The running gateway: gRPC GoalService and the REST server over one GoalGateway.
class GoalGatewayServer {
 public:
  static absl::StatusOr<std::unique_ptr<GoalGatewayServer>> Start(const GoalGatewayServerConfig& config);
  ~GoalGatewayServer();

  std::string address() const { return runner_->address(); }
  int metrics_port() const { return runner_->metrics_port(); }
  std::string rest_url() const { return rest_ ? rest_->base_url() : ""; }
  int rest_port() const { return rest_ ? rest_->port() : 0; }
  std::string dashboard_url() const { return rest_ ? rest_->dashboard_url() : ""; }
  GoalGateway& gateway() { return *gateway_; }
  void Shutdown();
  void Wait() { runner_->Wait(); }

 private:
  GoalGatewayServer() = default;
  std::unique_ptr<GoalGateway> gateway_;
  std::unique_ptr<GoalGrpcService> service_;
  std::unique_ptr<rpc::ServerRunner> runner_;
  std::unique_ptr<RestServer> rest_;
};

}  // namespace altpilot::goal_gateway::server

#endif  // ALTPILOT_SERVICES_GOAL_GATEWAY_SERVER_GOAL_GATEWAY_SERVER_H_
