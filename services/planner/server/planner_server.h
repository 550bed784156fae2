#ifndef ALTPILOT_SERVICES_PLANNER_SERVER_PLANNER_SERVER_H_
#define ALTPILOT_SERVICES_PLANNER_SERVER_PLANNER_SERVER_H_

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "common/config.h"
#include "common/rpc/server_runner.h"
#include "services/map/client/map_source.h"
#include "services/planner/server/planner_grpc_service.h"

namespace altpilot::planner::server {

inline constexpr int kDefaultPlannerPort = 50054;
inline constexpr int kDefaultPlannerMetricsPort = 9154;

// `altpilot serve planner` config (see deploy/config/planner.yaml): server.address /
// server.metrics_address / server.max_message_bytes / server.workers, map_service (host:port),
// map_path (a local copy of the map instead of the file the map service reports), max_routes,
// idle_timeout_s, cruise_speed_m_s, lookahead_m, vehicle.* (limits shared by the Frenet planner
// and the controller), route.max_goal_snap_m / route.max_start_snap_m, frenet.* and tracking.*
// tuning. Absent keys keep the library defaults.
struct PlannerServerConfig {
  rpc::ServerOptions server;
  map::client::MapSourceOptions source;
  PlannerServiceLimits limits;
  PlannerOptions planner;
};

// The config with `server.address` = 127.0.0.1:50054 and `server.metrics_address` =
// 127.0.0.1:9154 unless given; INVALID_ARGUMENT naming the key for a wrong type or range.
absl::StatusOr<PlannerServerConfig> PlannerServerConfigFrom(const Config& config);

// A running planner service: map source, gRPC adapter and server in one object, with health
// checking, reflection and metrics. Lifecycle: Start → (serve) → Shutdown → Wait; the destructor
// shuts down if needed.
class PlannerServer {
 public:
  static absl::StatusOr<std::unique_ptr<PlannerServer>> Start(const PlannerServerConfig& config);
  ~PlannerServer();
  int port() const { return runner_->port(); }
  int metrics_port() const { return runner_->metrics_port(); }
  std::string address() const { return runner_->address(); }
  void Shutdown() { runner_->Shutdown(); }
  void Wait() { runner_->Wait(); }

 private:
  PlannerServer() = default;
  std::shared_ptr<map::client::MapSource> source_;
  std::unique_ptr<PlannerGrpcService> service_;
  std::unique_ptr<rpc::ServerRunner> runner_;
};

}  // namespace altpilot::planner::server

#endif  // ALTPILOT_SERVICES_PLANNER_SERVER_PLANNER_SERVER_H_
