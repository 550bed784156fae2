#include "clients/eval/run_backend.h"

#include <chrono>

#include "absl/strings/str_cat.h"
#include "altpilot/v1/localization.grpc.pb.h"
#include "altpilot/v1/map.grpc.pb.h"
#include "altpilot/v1/perception.grpc.pb.h"
#include "altpilot/v1/planner.grpc.pb.h"
#include "altpilot/v1/sim.grpc.pb.h"
#include "clients/cli/stack.h"
#include "common/config.h"
#include "common/rpc/client.h"
#include "common/rpc/status.h"
#include "services/localization/server/localization_server.h"
#include "services/localization/server/session.h"
#include "services/perception/server/perception_server.h"
#include "services/perception/server/process_request.h"
#include "services/planner/route_planner.h"
#include "services/planner/server/planner_server.h"
#include "services/planner/server/route_session.h"
#include "services/planner/server/serialization.h"
#include "services/sim/server/serialization.h"
#include "services/sim/server/sim_grpc_service.h"

namespace altpilot::eval {
namespace {

using std::chrono::milliseconds;

absl::Status NoRun() { return absl::FailedPreconditionError("no simulation: call Reset first"); }

class InProcessBackend final : public RunBackend {
 public:
  static absl::StatusOr<std::unique_ptr<RunBackend>> Create(const std::vector<std::string>& localization_overrides) {
    auto b = std::make_unique<InProcessBackend>();
    auto pc = perception::server::PerceptionServerConfigFrom(Config());
    if (!pc.ok()) return pc.status();
    auto text = text::MakeTextEncoder(pc->text_encoder);
    if (!text.ok()) return text.status();
    b->text_ = std::move(*text);
    auto perception = perception::server::MakePerception(*pc, b->text_);
    if (!perception.ok()) return perception.status();
    b->perception_ = std::move(*perception);
    Config localization;
    if (auto s = localization.ApplyOverrides(localization_overrides); !s.ok()) return s;
    auto lc = localization::server::LocalizationServerConfigFrom(localization);
    if (!lc.ok()) return lc.status();
    b->defaults_ = lc->defaults;
    auto planner = planner::server::PlannerServerConfigFrom(Config());
    if (!planner.ok()) return planner.status();
    b->planner_ = planner->planner;
    auto frenet = planner::FrenetPlanner::Create(b->planner_.frenet);
    if (!frenet.ok()) return frenet.status();
    b->frenet_ = std::make_unique<planner::FrenetPlanner>(std::move(*frenet));
    return std::unique_ptr<RunBackend>(std::move(b));
  }

  absl::Status Reset(const v1::ResetRequest& request, v1::ResetResponse* response) override {
    auto sim = sim::server::ResetFromRequest(request, response);
    if (!sim.ok()) return sim.status();
    sim_ = std::move(*sim);
    session_.reset();
    return absl::OkStatus();
  }
  absl::Status Step(const v1::StepRequest& request, v1::SensorFrame* frame) override {
    if (!sim_) return NoRun();
    return sim::server::StepFromRequest(*sim_, request, frame);
  }
  absl::Status GetTruth(v1::Truth* truth) override {
    if (!sim_) return NoRun();
    *truth = sim::server::ToProto(sim_->truth());
    return absl::OkStatus();
  }
  absl::Status Process(const v1::ProcessRequest& request, v1::PerceptionResult* result) override {
    return perception::server::ProcessRequest(*perception_, *text_, request, result);
  }
  absl::Status LoadMap(const std::string& osm_path) override {
    auto m = map::RoadMap::Load(osm_path);
    if (!m.ok()) return m.status();
    map_ = std::move(*m);
    return absl::OkStatus();
  }
  absl::Status Initialize(const v1::InitializeRequest& request, v1::PoseEstimate* estimate) override {
    if (!map_) return absl::FailedPreconditionError("no map: call LoadMap first");
    if (!request.config().use_given_landmarks()) {
      return absl::FailedPreconditionError("in-process runs have no landmark store: give the landmarks");
    }
    auto entries = localization::server::GivenEntries(request.config());
    if (!entries.ok()) return entries.status();
    auto localizer = localization::server::StartLocalizer(request, defaults_, map_, std::move(*entries));
    if (!localizer.ok()) return localizer.status();
    session_ = std::make_unique<localization::server::Session>("eval", std::move(*localizer), nullptr, 0, 0.0);
    *estimate = session_->Current();
    return absl::OkStatus();
  }
  absl::Status Update(const v1::UpdateRequest& request, v1::PoseEstimate* estimate) override {
    if (!session_) return absl::FailedPreconditionError("no session: call Initialize first");
    auto e = session_->Update(request);
    if (!e.ok()) return e.status();
    *estimate = std::move(*e);
    return absl::OkStatus();
  }
  absl::Status SetTruthProbe(const v1::Pose2& pose) override {
    if (!session_) return absl::FailedPreconditionError("no session: call Initialize first");
    session_->SetProbe(geo::Pose2(pose.x(), pose.y(), pose.theta()));
    return absl::OkStatus();
  }
  std::optional<TruthScore> TruthScoreOfLastUpdate() override {
    if (!session_) return std::nullopt;
    const std::optional<localization::ProbeScore> p = session_->last_probe();
    if (!p.has_value()) return std::nullopt;
    return TruthScore{p->percentile, p->best_log_likelihood - p->log_likelihood};
  }
  // The planner service's steps (planner_grpc_service.cc) on this process's map: one route at a time.
  absl::Status PlanRoute(const v1::PlanRouteRequest& request, v1::Route* route) override {
    if (!map_) return absl::FailedPreconditionError("no map: call LoadMap first");
    auto start = planner::server::PoseFromProto(request.start(), "start");
    if (!start.ok()) return start.status();
    auto goal = planner::server::GoalFromProto(request, map_->projection());
    if (!goal.ok()) return goal.status();
    auto planner = planner::RoutePlanner::Create(map_, planner_.route);
    if (!planner.ok()) return planner.status();
    auto planned = planner->PlanRoute(*start, *goal);
    if (!planned.ok()) return planned.status();
    *route = planner::server::ToProto(*planned, "route-1");
    auto session = planner::server::RouteSession::Create("route-1", map_, std::move(*planned), planner_.tracker,
                                                         planner_.tracking.speed_pid);
    if (!session.ok()) return session.status();
    route_ = std::move(*session);
    return absl::OkStatus();
  }
  absl::Status Plan(const v1::PlanRequest& request, v1::PlanResponse* response) override {
    if (!route_ || request.route_id() != route_->id()) {
      return absl::NotFoundError(absl::StrCat("no route '", request.route_id(), "'"));
    }
    auto tick = planner::server::FromProto(request);
    if (!tick.ok()) return tick.status();
    auto plan = route_->Plan(*tick, *frenet_, planner_.tracking);
    if (!plan.ok()) return plan.status();
    *response = std::move(*plan);
    return absl::OkStatus();
  }

 private:
  std::shared_ptr<const text::TextEncoder> text_;
  std::shared_ptr<const perception::Perception> perception_;
  localization::LocalizerOptions defaults_;
  std::unique_ptr<sim::Simulator> sim_;
  std::shared_ptr<const map::RoadMap> map_;
  std::unique_ptr<localization::server::Session> session_;
  planner::server::PlannerOptions planner_;
  std::unique_ptr<planner::FrenetPlanner> frenet_;
  std::shared_ptr<planner::server::RouteSession> route_;
};

class GrpcBackend final : public RunBackend {
 public:
  static absl::StatusOr<std::unique_ptr<RunBackend>> Create() {
    cli::StackOptions so;
    so.services = {"map", "sim", "perception", "localization", "planner"};
    so.store_path = ":memory:";
    so.import_landmarks = false;
    auto stack = cli::Stack::Start(so);
    if (!stack.ok()) return stack.status();
    auto b = std::make_unique<GrpcBackend>();
    b->sim_ = v1::SimService::NewStub(rpc::MakeChannel((*stack)->sim()));
    b->perception_ = v1::PerceptionService::NewStub(rpc::MakeChannel((*stack)->perception()));
    b->localization_ = v1::LocalizationService::NewStub(rpc::MakeChannel((*stack)->localization()));
    b->map_ = v1::MapService::NewStub(rpc::MakeChannel((*stack)->map()));
    b->planner_ = v1::PlannerService::NewStub(rpc::MakeChannel((*stack)->planner()));
    b->stack_ = std::move(*stack);
    return std::unique_ptr<RunBackend>(std::move(b));
  }
  ~GrpcBackend() override {
    if (stack_) stack_->Shutdown();
  }

  absl::Status Reset(const v1::ResetRequest& request, v1::ResetResponse* response) override {
    auto ctx = rpc::MakeClientContext(milliseconds(180000));
    return rpc::FromGrpcStatus(sim_->Reset(ctx.get(), request, response), "sim service");
  }
  absl::Status Step(const v1::StepRequest& request, v1::SensorFrame* frame) override {
    auto ctx = rpc::MakeClientContext(milliseconds(30000));
    return rpc::FromGrpcStatus(sim_->Step(ctx.get(), request, frame), "sim service");
  }
  absl::Status GetTruth(v1::Truth* truth) override {
    auto ctx = rpc::MakeClientContext(milliseconds(30000));
    return rpc::FromGrpcStatus(sim_->GetTruth(ctx.get(), v1::GetTruthRequest(), truth), "sim service");
  }
  absl::Status Process(const v1::ProcessRequest& request, v1::PerceptionResult* result) override {
    auto ctx = rpc::MakeClientContext(milliseconds(30000));
    return rpc::FromGrpcStatus(perception_->Process(ctx.get(), request, result), "perception service");
  }
  absl::Status LoadMap(const std::string& osm_path) override {
    v1::LoadMapRequest req;
    req.set_path(osm_path);
    v1::MapInfo info;
    auto ctx = rpc::MakeClientContext(milliseconds(180000));
    return rpc::FromGrpcStatus(map_->LoadMap(ctx.get(), req, &info), "map service");
  }
  absl::Status Initialize(const v1::InitializeRequest& request, v1::PoseEstimate* estimate) override {
    auto ctx = rpc::MakeClientContext(milliseconds(120000));
    return rpc::FromGrpcStatus(localization_->Initialize(ctx.get(), request, estimate), "localization service");
  }
  absl::Status Update(const v1::UpdateRequest& request, v1::PoseEstimate* estimate) override {
    auto ctx = rpc::MakeClientContext(milliseconds(30000));
    return rpc::FromGrpcStatus(localization_->Update(ctx.get(), request, estimate), "localization service");
  }
  absl::Status PlanRoute(const v1::PlanRouteRequest& request, v1::Route* route) override {
    auto ctx = rpc::MakeClientContext(milliseconds(60000));
    return rpc::FromGrpcStatus(planner_->PlanRoute(ctx.get(), request, route), "planner service");
  }
  absl::Status Plan(const v1::PlanRequest& request, v1::PlanResponse* response) override {
    auto ctx = rpc::MakeClientContext(milliseconds(30000));
    return rpc::FromGrpcStatus(planner_->Plan(ctx.get(), request, response), "planner service");
  }

 private:
  std::unique_ptr<cli::Stack> stack_;
  std::unique_ptr<v1::PlannerService::Stub> planner_;
  std::unique_ptr<v1::SimService::Stub> sim_;
  std::unique_ptr<v1::PerceptionService::Stub> perception_;
  std::unique_ptr<v1::LocalizationService::Stub> localization_;
  std::unique_ptr<v1::MapService::Stub> map_;
};

}  // namespace

absl::Status ValidateLocalizationOverrides(const std::vector<std::string>& localization_overrides) {
  Config localization;
  if (auto s = localization.ApplyOverrides(localization_overrides); !s.ok()) return s;
  return localization::server::LocalizationServerConfigFrom(localization).status();
}

absl::StatusOr<std::unique_ptr<RunBackend>> MakeInProcessBackend(const std::vector<std::string>& localization_overrides) {
  return InProcessBackend::Create(localization_overrides);
}

absl::StatusOr<std::unique_ptr<RunBackend>> MakeGrpcBackend() { return GrpcBackend::Create(); }

}  // namespace altpilot::eval
