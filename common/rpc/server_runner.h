#ifndef ALTPILOT_COMMON_RPC_SERVER_RUNNER_H_
#define ALTPILOT_COMMON_RPC_SERVER_RUNNER_H_

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include <grpcpp/server.h>
#include <prometheus/exposer.h>
#include <prometheus/registry.h>

#include "absl/status/statusor.h"
#include "common/rpc/metrics.h"
#include "common/rpc/reflection_v1.h"

namespace altpilot::rpc {

struct ServerOptions {
  // "host:port" to listen on; port 0 picks a free port (see ServerRunner::port()).
  std::string address = "127.0.0.1:0";
  // "host:port" of the Prometheus /metrics endpoint; port 0 picks a free one; empty disables it.
  std::string metrics_address = "127.0.0.1:0";
  // Largest request/response (bytes). Larger requests are refused with RESOURCE_EXHAUSTED.
  int max_message_bytes = 64 << 20;
  // Name used in logs.
  std::string name = "altpilot";
  // Full names of the gRPC services served ("altpilot.v1.MapService"): the health service answers
  // each of them as well as the server as a whole ("").
  std::vector<std::string> health_names;
};

// Starts a gRPC server for a set of services with what every altpilot service has: gRPC health
// checking (each service marked SERVING), server reflection (v1alpha, and v1 through
// ReflectionV1Relay), per-RPC Prometheus metrics and a
// /metrics endpoint. Lifecycle: Start → (serve) → Shutdown → Wait. Services must outlive the runner.
class ServerRunner {
 public:
  static absl::StatusOr<std::unique_ptr<ServerRunner>> Start(const ServerOptions& options,
                                                            const std::vector<grpc::Service*>& services,
                                                            std::shared_ptr<prometheus::Registry> registry = nullptr);
  ~ServerRunner();

  int port() const { return port_; }
  // "host:port" with the chosen port.
  std::string address() const;
  // 0 when metrics are disabled.
  int metrics_port() const { return metrics_port_; }
  prometheus::Registry& registry() { return *registry_; }

  // Marks every service NOT_SERVING, then stops accepting and waits up to `grace` for RPCs in flight.
  void Shutdown(std::chrono::milliseconds grace = std::chrono::milliseconds(2000));
  // Blocks until the server has shut down.
  void Wait();

 private:
  ServerRunner() = default;
  void StopExposer();

  ServerOptions options_;
  std::shared_ptr<prometheus::Registry> registry_;
  std::unique_ptr<RpcMetrics> metrics_;
  std::unique_ptr<prometheus::Exposer> exposer_;
  // Before server_: destroyed after it.
  std::unique_ptr<ReflectionV1Relay> reflection_v1_;
  std::unique_ptr<grpc::Server> server_;
  std::vector<std::string> service_names_;
  int port_ = 0;
  int metrics_port_ = 0;
  bool shut_down_ = false;
};

// Splits "host:port"; fails with a readable message on anything else.
absl::StatusOr<std::pair<std::string, int>> ParseHostPort(const std::string& address);

}  // namespace altpilot::rpc

#endif  // ALTPILOT_COMMON_RPC_SERVER_RUNNER_H_
