#include "services/pilot/server/pilot_server.h"

#include <algorithm>
#include <cmath>

#include <prometheus/gauge.h>
#include <prometheus/histogram.h>

#include "absl/strings/str_cat.h"
#include "common/rpc/latest_value_writer.h"
#include "common/rpc/reactors.h"
#include "common/status_macros.h"
#include "services/pilot/server/status_view.h"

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
                                                                     const v1::WatchMissionRequest* req) {
  using Writer = rpc::LatestValueWriter<v1::MissionStatus>;
  std::shared_ptr<Pilot> pilot = pilot_;
  // Applied as each status is written (the writer calls it one at a time, under its lock).
  auto view = std::make_shared<StatusView>(*req);
  return new Writer([pilot](Writer::Offer offer, Writer::End) { return pilot->Subscribe(std::move(offer)); },
                    [pilot](int token) { pilot->Unsubscribe(token); },
                    [view](v1::MissionStatus* status) { view->Apply(status); });
}

namespace {

// What the pilot's status stream says, as Prometheus metrics (for the fleet's Grafana):
//   altpilot_pilot_stage_latency_seconds{stage}  vehicle, perception, localization, planner, tick
//   altpilot_localization_particles, altpilot_localization_health (1 LOCALIZING, 2 LOCALIZED,
//   3 LOST), altpilot_localization_position_sd_meters, altpilot_pilot_mission_state (MissionState)
// The listener runs under the pilot's lock: it only sets gauges and observes histograms.
Pilot::Listener MetricsListener(prometheus::Registry& registry) {
  auto& latency = prometheus::BuildHistogram()
                      .Name("altpilot_pilot_stage_latency_seconds")
                      .Help("Time of each stage of the pilot's tick")
                      .Register(registry);
  const prometheus::Histogram::BucketBoundaries buckets = {0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1, 2};
  struct Stages {
    prometheus::Histogram *vehicle, *perception, *localization, *planner, *tick;
  };
  auto stages = std::make_shared<Stages>(Stages{&latency.Add({{"stage", "vehicle"}}, buckets),
                                                &latency.Add({{"stage", "perception"}}, buckets),
                                                &latency.Add({{"stage", "localization"}}, buckets),
                                                &latency.Add({{"stage", "planner"}}, buckets),
                                                &latency.Add({{"stage", "tick"}}, buckets)});
  const auto gauge = [&registry](const char* name, const char* help) {
    return &prometheus::BuildGauge().Name(name).Help(help).Register(registry).Add({});
  };
  prometheus::Gauge* particles = gauge("altpilot_localization_particles", "Particles of the localization estimate");
  prometheus::Gauge* health =
      gauge("altpilot_localization_health", "Localization health: 1 LOCALIZING, 2 LOCALIZED, 3 LOST");
  prometheus::Gauge* spread = gauge("altpilot_localization_position_sd_meters", "Posterior position spread (m, 1 sigma)");
  prometheus::Gauge* state = gauge("altpilot_pilot_mission_state", "Mission state (altpilot.v1.MissionState number)");
  return [stages, particles, health, spread, state](const v1::MissionStatus& s) {
    state->Set(s.state());
    if (s.tick() == 0) return;
    const v1::StageLatency& l = s.latency();
    stages->vehicle->Observe(l.vehicle_ms() / 1e3);
    stages->perception->Observe(l.perception_ms() / 1e3);
    stages->localization->Observe(l.localization_ms() / 1e3);
    stages->planner->Observe(l.planner_ms() / 1e3);
    stages->tick->Observe(l.tick_ms() / 1e3);
    particles->Set(s.estimate().particle_count());
    health->Set(s.estimate().health());
    spread->Set(std::sqrt(std::max(0.0, s.estimate().position_variance_m2())));
  };
}

}  // namespace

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
  ALTPILOT_ASSIGN_OR_RETURN(p.evidence.map_address, c.GetString("audit.map", ""));
  ALTPILOT_ASSIGN_OR_RETURN(p.evidence.dir, c.GetString("audit.spool_dir", "altpilot-evidence"));
  ALTPILOT_ASSIGN_OR_RETURN(p.pilot.vehicle_id, c.GetString("audit.vehicle_id", p.pilot.vehicle_id));
  if (p.pilot.vehicle_id.empty() || p.pilot.vehicle_id.size() > 64 ||
      p.pilot.vehicle_id.find_first_of("/ ") != std::string::npos) {
    return absl::InvalidArgumentError("audit.vehicle_id must be 1-64 characters without '/' or spaces");
  }
  MissionConfig& m = p.pilot.mission;
  ALTPILOT_ASSIGN_OR_RETURN(m.arrival_radius_m, c.GetDouble("mission.arrival_radius_m", m.arrival_radius_m));
  ALTPILOT_ASSIGN_OR_RETURN(m.arrival_offset_m, c.GetDouble("mission.arrival_offset_m", m.arrival_offset_m));
  ALTPILOT_ASSIGN_OR_RETURN(m.max_drive_variance_m2,
                            c.GetDouble("mission.max_drive_variance_m2", m.max_drive_variance_m2));
  ALTPILOT_ASSIGN_OR_RETURN(m.uncertain_speed_m_s, c.GetDouble("mission.uncertain_speed_m_s", m.uncertain_speed_m_s));
  ALTPILOT_ASSIGN_OR_RETURN(m.replan_retry_m, c.GetDouble("mission.replan_retry_m", m.replan_retry_m));
  ALTPILOT_ASSIGN_OR_RETURN(m.max_localizing_m, c.GetDouble("mission.max_localizing_m", m.max_localizing_m));
  ALTPILOT_ASSIGN_OR_RETURN(m.max_outage_s, c.GetDouble("mission.max_outage_s", m.max_outage_s));
  ALTPILOT_ASSIGN_OR_RETURN(m.max_blocked_s, c.GetDouble("mission.max_blocked_s", m.max_blocked_s));
  ALTPILOT_ASSIGN_OR_RETURN(m.end_on_collision, c.GetBool("mission.end_on_collision", m.end_on_collision));
  if (auto s = ValidateMissionConfig(m); !s.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("mission: ", s.message()));
  }
  return p;
}

absl::StatusOr<std::unique_ptr<PilotServer>> PilotServer::Start(const PilotServerConfig& config) {
  std::unique_ptr<PilotServer> s(new PilotServer());
  std::shared_ptr<map::client::EvidenceSpool> evidence;
  if (config.evidence.map_address == "auto") {
    return absl::InvalidArgumentError(
        "audit.map: auto names the map service of the stack the pilot runs in (altpilot up); give HOST:PORT");
  }
  if (!config.evidence.map_address.empty()) {
    auto spool = map::client::EvidenceSpool::Open(config.evidence);
    if (!spool.ok()) return spool.status();
    evidence = std::move(*spool);
  }
  s->pilot_ = std::make_shared<Pilot>(config.pilot, evidence);
  s->service_ = std::make_unique<PilotGrpcService>(s->pilot_);
  rpc::ServerOptions named = config.server;
  named.name = "pilot service";
  named.health_names = {v1::PilotService::service_full_name()};
  auto runner = rpc::ServerRunner::Start(named, {s->service_.get()});
  if (!runner.ok()) return runner.status();
  s->runner_ = std::move(*runner);
  s->metrics_token_ = s->pilot_->Subscribe(MetricsListener(s->runner_->registry()));
  return s;
}

PilotServer::~PilotServer() {
  if (pilot_ && metrics_token_ != 0) pilot_->Unsubscribe(metrics_token_);
  if (runner_) {
    runner_->Shutdown();
    runner_->Wait();
  }
  pilot_.reset();
}

}  // namespace altpilot::pilot::server
