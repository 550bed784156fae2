#ifndef ALTPILOT_SERVICES_PILOT_SERVER_PILOT_SERVER_H_
#define ALTPILOT_SERVICES_PILOT_SERVER_PILOT_SERVER_H_

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "altpilot/v1/pilot.grpc.pb.h"
#include "common/config.h"
#include "common/rpc/server_runner.h"
#include "services/pilot/server/pilot.h"

namespace altpilot::pilot::server {

inline constexpr int kDefaultPilotPort = 50057;
inline constexpr int kDefaultPilotMetricsPort = 9157;

// The thin gRPC adapter of the pilot (callback API; the tick loop runs on the Pilot's thread).
class PilotGrpcService final : public v1::PilotService::CallbackService {
 public:
  explicit PilotGrpcService(std::shared_ptr<Pilot> pilot) : pilot_(std::move(pilot)) {}
  grpc::ServerUnaryReactor* StartMission(grpc::CallbackServerContext*, const v1::StartMissionRequest*,
                                         v1::MissionStatus*) override;
  grpc::ServerUnaryReactor* CancelMission(grpc::CallbackServerContext*, const v1::CancelMissionRequest*,
                                          v1::MissionStatus*) override;
  grpc::ServerUnaryReactor* GetMission(grpc::CallbackServerContext*, const v1::GetMissionRequest*,
                                       v1::MissionStatus*) override;
  grpc::ServerWriteReactor<v1::MissionStatus>* Watch(grpc::CallbackServerContext*,
                                                     const v1::WatchMissionRequest*) override;

 private:
  std::shared_ptr<Pilot> pilot_;
};

// `altpilot serve pilot` config: server.address / server.metrics_address, and the services the
// pilot drives: sim, perception, localization, planner (host:port each), stage_deadline_ms,
// vehicle_deadline_ms.
struct PilotServerConfig {
  rpc::ServerOptions server;
  PilotConfig pilot;
  // The landmark audit's outbox (audit.map: the map service; "" = no audit).
  map::client::EvidenceSpoolOptions evidence;
};

absl::StatusOr<PilotServerConfig> PilotServerConfigFrom(const Config& config);

class PilotServer {
 public:
  static absl::StatusOr<std::unique_ptr<PilotServer>> Start(const PilotServerConfig& config);
  ~PilotServer();
  int port() const { return runner_->port(); }
  int metrics_port() const { return runner_->metrics_port(); }
  std::string address() const { return runner_->address(); }
  Pilot& pilot() { return *pilot_; }
  void Shutdown() { runner_->Shutdown(); }
  void Wait() { runner_->Wait(); }

 private:
  PilotServer() = default;
  std::shared_ptr<Pilot> pilot_;
  std::unique_ptr<PilotGrpcService> service_;
  std::unique_ptr<rpc::ServerRunner> runner_;
  int metrics_token_ = 0;  // the status listener that keeps the pilot's Prometheus metrics
};

}  // namespace altpilot::pilot::server

#endif  // ALTPILOT_SERVICES_PILOT_SERVER_PILOT_SERVER_H_
