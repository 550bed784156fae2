#ifndef ALTPILOT_SERVICES_PERCEPTION_SERVER_PERCEPTION_SERVER_H_
#define ALTPILOT_SERVICES_PERCEPTION_SERVER_PERCEPTION_SERVER_H_

#include <memory>

#include "absl/status/statusor.h"
#include "common/config.h"
#include "common/rpc/server_runner.h"
#include "services/perception/server/perception_grpc_service.h"

namespace altpilot::perception::server {

inline constexpr int kDefaultPerceptionPort = 50052;
inline constexpr int kDefaultPerceptionMetricsPort = 9152;

// `altpilot serve perception` config: server.address / server.metrics_address /
// server.max_message_bytes / server.workers, text_encoder.kind / .dimension (must equal the map
// service's), image_encoder.kind ("feature_image": the camera delivers a feature image),
// matching.score ("softmax" | "cosine") / matching.temperature, bev.length_m / bev.width_m /
// bev.x_min_m / bev.resolution_m, max_points.
struct PerceptionServerConfig {
  rpc::ServerOptions server;
  int workers = 2;
  text::TextEncoderOptions text_encoder;
  std::string image_encoder = "feature_image";
  PerceptionOptions perception;
};

absl::StatusOr<PerceptionServerConfig> PerceptionServerConfigFrom(const Config& config);

// Builds the pipeline the config describes (shared by the server and the CLI).
absl::StatusOr<std::shared_ptr<const Perception>> MakePerception(const PerceptionServerConfig& config,
                                                                 std::shared_ptr<const text::TextEncoder> text);

class PerceptionServer {
 public:
  static absl::StatusOr<std::unique_ptr<PerceptionServer>> Start(const PerceptionServerConfig& config);
  ~PerceptionServer();
  int port() const { return runner_->port(); }
  int metrics_port() const { return runner_->metrics_port(); }
  std::string address() const { return runner_->address(); }
  void Shutdown() { runner_->Shutdown(); }
  void Wait() { runner_->Wait(); }

 private:
  PerceptionServer() = default;
  std::unique_ptr<PerceptionGrpcService> service_;
  std::unique_ptr<rpc::ServerRunner> runner_;
};

}  // namespace altpilot::perception::server

#endif  // ALTPILOT_SERVICES_PERCEPTION_SERVER_PERCEPTION_SERVER_H_
