#include "services/sim/server/sim_grpc_service.h"

#include "common/rpc/reactors.h"
#include "services/sim/given_map.h"
#include "services/sim/server/serialization.h"

namespace altpilot::sim::server {
namespace {

constexpr double kDefaultDtS = 0.1;

absl::Status NoRun() { return absl::FailedPreconditionError("no simulation is running: call Reset first"); }

}  // namespace

absl::StatusOr<std::unique_ptr<Simulator>> ResetFromRequest(const v1::ResetRequest& request, v1::ResetResponse* response) {
  auto scenario = FromProto(request);
  if (!scenario.ok()) return scenario.status();
  auto sim = Simulator::Create(*scenario);
  if (!sim.ok()) return sim.status();
  std::string osm, geojson;
  if (!request.given_map_dir().empty()) {
    osm = request.given_map_dir() + "/given.osm";
    geojson = request.given_map_dir() + "/given_landmarks.geojson";
    if (auto s = WriteGivenMap((*sim)->world().map(), (*sim)->given_roads(), (*sim)->corruption(),
                                   (*sim)->given_landmarks(), osm, geojson);
        !s.ok()) {
      return s;
    }
  }
  *response = ToResetResponse(**sim);
  for (const auto& p : request.points()) {
    const Eigen::Vector2d given = (*sim)->corruption().Apply(Eigen::Vector2d(p.x(), p.y()));
    auto* out = response->add_points_given();
    out->set_x(given.x());
    out->set_y(given.y());
  }
  response->set_given_osm_path(osm);
  response->set_given_landmarks_path(geojson);
  return sim;
}

absl::Status StepFromRequest(Simulator& sim, const v1::StepRequest& request, v1::SensorFrame* frame) {
  auto command = FromProto(request.command());
  if (!command.ok()) return command.status();
  const double dt = request.dt_s() == 0 ? kDefaultDtS : request.dt_s();
  auto sensed = sim.Step(*command, dt);
  if (!sensed.ok()) return sensed.status();
  *frame = ToProto(*sensed, sim.scenario());
  return absl::OkStatus();
}

SimGrpcService::SimGrpcService() : executor_(std::make_unique<rpc::BoundedExecutor>(1, 8)) {}

SimGrpcService::~SimGrpcService() { executor_.reset(); }

grpc::ServerUnaryReactor* SimGrpcService::Offload(grpc::CallbackServerContext* ctx,
                                                  std::function<absl::Status()> work) {
  return rpc::FinishOnExecutor(*executor_, ctx, std::move(work),
                               "simulator is busy (lockstep queue full); wait for the previous step");
}

grpc::ServerUnaryReactor* SimGrpcService::Reset(grpc::CallbackServerContext* ctx, const v1::ResetRequest* req,
                                                v1::ResetResponse* resp) {
  return Offload(ctx, [this, req, resp]() -> absl::Status {
    auto sim = ResetFromRequest(*req, resp);
    if (!sim.ok()) return sim.status();
    absl::MutexLock lock(&mu_);
    sim_ = std::move(*sim);
    return absl::OkStatus();
  });
}

grpc::ServerUnaryReactor* SimGrpcService::Step(grpc::CallbackServerContext* ctx, const v1::StepRequest* req,
                                               v1::SensorFrame* resp) {
  auto command = FromProto(req->command());
  if (!command.ok()) return rpc::FinishNow(ctx, command.status());
  return Offload(ctx, [this, req, resp]() -> absl::Status {
    absl::MutexLock lock(&mu_);
    if (!sim_) return NoRun();
    return StepFromRequest(*sim_, *req, resp);
  });
}

grpc::ServerUnaryReactor* SimGrpcService::GetTruth(grpc::CallbackServerContext* ctx, const v1::GetTruthRequest*,
                                                   v1::Truth* resp) {
  // On the lockstep worker like Reset and Step: it waits for a step in flight without blocking a
  // callback thread, and sees the state after it.
  return Offload(ctx, [this, resp]() -> absl::Status {
    absl::MutexLock lock(&mu_);
    if (!sim_) return NoRun();
    *resp = ToProto(sim_->truth());
    return absl::OkStatus();
  });
}

}  // namespace altpilot::sim::server
