#include "services/pilot/server/pilot_server.h"

#include "absl/strings/str_cat.h"
#include "common/rpc/latest_value_writer.h"
#include "common/rpc/reactors.h"
#include "common/status_macros.h"

namespace altpilot::pilot::server {

grpc::ServerUnaryReactor* PilotGrpcService::StartMission(grpc::CallbackServerContext* ctx,
                                                         const v1::StartMissionRequest* req,
                                                         v1::MissionStatus* resp) {
  auto s = pilot_->Start(*req);
  if (s.ok()) *resp = std::move(*s);
  return rpc::FinishNow(ctx, s.status());
}

grpc::ServerUnaryReactor* PilotGrpcService::CancelMission(grpc::CallbackServerContext* ctx,
                                                          const v1::CancelMissionRequest* req,
                                                          v1::MissionStatus* resp) {
  auto s = pilot_->Cancel(req->mission_id());
  if (s.ok()) *resp = std::move(*s);
  return rpc::FinishNow(ctx, s.status());
}

grpc::ServerUnaryReactor* PilotGrpcService::GetMission(grpc::CallbackServerContext* ctx,
                                                       const v1::GetMissionRequest* req, v1::MissionStatus* resp) {
  auto s = pilot_->Get(req->mission_id());
  if (s.ok()) *resp = std::move(*s);
  return rpc::FinishNow(ctx, s.status());
}

grpc::ServerWriteReactor<v1::MissionStatus>* PilotGrpcService::Watch(grpc::CallbackServerContext*,
                                                                     const v1::WatchMissionRequest*) {
  using Writer = rpc::LatestValueWriter<v1::MissionStatus>;
  std::shared_ptr<Pilot> pilot = pilot_;
  return new Writer([pilot](Writer::Offer offer, Writer::End) { return pilot->Subscribe(std::move(offer)); },
                    [pilot](int token) { pilot->Unsubscribe(token); });
}

absl::StatusOr<PilotServerConfig> PilotServerConfigFrom(const Config& c) {
  PilotServerConfig p;
  ALTPILOT_ASSIGN_OR_RETURN(p.server.address,
                            c.GetString("server.address", absl::StrCat("127.0.0.1:", kDefaultPilotPort)));
  ALTPILOT_ASSIGN_OR_RETURN(p.server.metrics_address, c.GetString("server.metrics_address",
                                                                  absl::StrCat("127.0.0.1:", kDefaultPilotMetricsPort)));
  ALTPILOT_ASSIGN_OR_RETURN(p.pilot.sim, c.GetString("sim", p.pilot.sim));
  ALTPILOT_ASSIGN_OR_RETURN(p.pilot.perception, c.GetString("perception", p.pilot.perception));
  ALTPILOT_ASSIGN_OR_RETURN(p.pilot.localization, c.GetString("localization", p.pilot.localization));
  ALTPILOT_ASSIGN_OR_RETURN(p.pilot.planner, c.GetString("planner", p.pilot.planner));
  int64_t ms = 0;
  ALTPILOT_ASSIGN_OR_RETURN(ms, c.GetInt("stage_deadline_ms", p.pilot.stage_deadline.count()));
  if (ms < 10 || ms > 600000) return absl::InvalidArgumentError("stage_deadline_ms must be in [10, 600000]");
  p.pilot.stage_deadline = std::chrono::milliseconds(ms);
  ALTPILOT_ASSIGN_OR_RETURN(ms, c.GetInt("vehicle_deadline_ms", p.pilot.vehicle_deadline.count()));
  if (ms < 10 || ms > 600000) return absl::InvalidArgumentError("vehicle_deadline_ms must be in [10, 600000]");
  p.pilot.vehicle_deadline = std::chrono::milliseconds(ms);
  return p;
}

absl::StatusOr<std::unique_ptr<PilotServer>> PilotServer::Start(const PilotServerConfig& config) {
  std::unique_ptr<PilotServer> s(new PilotServer());
  s->pilot_ = std::make_shared<Pilot>(config.pilot);
  s->service_ = std::make_unique<PilotGrpcService>(s->pilot_);
  rpc::ServerOptions named = config.server;
  named.name = "pilot service";
  auto runner = rpc::ServerRunner::Start(named, {s->service_.get()});
  if (!runner.ok()) return runner.status();
  s->runner_ = std::move(*runner);
  return s;
}

PilotServer::~PilotServer() {
  if (runner_) {
    runner_->Shutdown();
    runner_->Wait();
  }
  pilot_.reset();
}

}  // namespace altpilot::pilot::server
