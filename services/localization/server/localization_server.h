#ifndef ALTPILOT_SERVICES_LOCALIZATION_SERVER_LOCALIZATION_SERVER_H_
#define ALTPILOT_SERVICES_LOCALIZATION_SERVER_LOCALIZATION_SERVER_H_

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "common/config.h"
#include "common/rpc/server_runner.h"
#include "services/localization/server/localization_grpc_service.h"

namespace altpilot::localization::server {

inline constexpr int kDefaultLocalizationPort = 50053;
inline constexpr int kDefaultLocalizationMetricsPort = 9153;

// `altpilot serve localization` config: server.address / server.metrics_address /
// server.max_message_bytes / server.workers, map_service (host:port), map_path (a local copy of
// the map instead of the file the map service reports), max_sessions, idle_timeout_s, and the
// session defaults: method, particles, max_landmark_queries, text_encoder.dimension.
struct LocalizationServerConfig {
  rpc::ServerOptions server;
  map::client::MapSourceOptions source;
  LocalizationServiceLimits limits;
  LocalizerOptions defaults;
};

absl::StatusOr<LocalizationServerConfig> LocalizationServerConfigFrom(const Config& config);

class LocalizationServer {
 public:
  static absl::StatusOr<std::unique_ptr<LocalizationServer>> Start(const LocalizationServerConfig& config);
  ~LocalizationServer();
  int port() const { return runner_->port(); }
  int metrics_port() const { return runner_->metrics_port(); }
  std::string address() const { return runner_->address(); }
  void Shutdown() { runner_->Shutdown(); }
  void Wait() { runner_->Wait(); }

 private:
  LocalizationServer() = default;
  std::shared_ptr<map::client::MapSource> source_;
  std::unique_ptr<LocalizationGrpcService> service_;
  std::unique_ptr<rpc::ServerRunner> runner_;
};

}  // namespace altpilot::localization::server

#endif  // ALTPILOT_SERVICES_LOCALIZATION_SERVER_LOCALIZATION_SERVER_H_
