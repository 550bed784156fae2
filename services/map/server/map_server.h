#ifndef ALTPILOT_SERVICES_MAP_SERVER_MAP_SERVER_H_
#define ALTPILOT_SERVICES_MAP_SERVER_MAP_SERVER_H_

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "common/config.h"
#include "common/rpc/server_runner.h"
#include "services/map/map_state.h"
#include "services/map/server/map_grpc_service.h"

namespace altpilot::map::server {

// Everything `altpilot serve map` reads from its config (see deploy/config/map.yaml):
//   server.address / server.metrics_address / server.max_message_bytes
//   map.osm (optional file loaded at start), map.import_landmarks, map.sample_spacing_m,
//   map.lane_width_m, map.extra_highways
//   landmarks.store (SQLite path; ":memory:" for a throwaway store)
//   text_encoder.kind / text_encoder.dimension
struct MapServerConfig {
  rpc::ServerOptions server;
  std::string osm_path;
  bool import_landmarks = true;
  MapOptions map;
  std::string store_path = "altpilot-landmarks.db";
  text::TextEncoderOptions encoder;
  MapServiceLimits limits;
};

inline constexpr int kDefaultMapPort = 50051;
inline constexpr int kDefaultMapMetricsPort = 9151;

absl::StatusOr<MapServerConfig> MapServerConfigFrom(const Config& config);

// A running map service: state, gRPC adapter and server, in one object. Shutdown on destruction.
class MapServer {
 public:
  static absl::StatusOr<std::unique_ptr<MapServer>> Start(const MapServerConfig& config);
  ~MapServer();

  int port() const { return runner_->port(); }
  int metrics_port() const { return runner_->metrics_port(); }
  std::string address() const { return runner_->address(); }
  MapState& state() { return *state_; }
  void Shutdown() { runner_->Shutdown(); }
  void Wait() { runner_->Wait(); }

 private:
  MapServer() = default;
  std::unique_ptr<MapState> state_;
  std::unique_ptr<MapGrpcService> service_;
  std::unique_ptr<rpc::ServerRunner> runner_;
  int count_subscription_ = 0;  // the landmark-count gauge's change listener
};

}  // namespace altpilot::map::server

#endif  // ALTPILOT_SERVICES_MAP_SERVER_MAP_SERVER_H_
