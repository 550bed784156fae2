#include "services/planner/server/planner_grpc_service.h"

#include <utility>

#include "absl/strings/str_cat.h"
#include "common/rpc/reactors.h"
#include "services/planner/server/serialization.h"

namespace altpilot::planner::server {

absl::Status ValidatePlannerOptions(const PlannerOptions& o) {
  if (auto s = ValidateRoutePlannerOptions(o.route); !s.ok()) return s;
  if (auto s = ValidateRouteTrackerOptions(o.tracker); !s.ok()) return s;
  if (auto s = ValidateFrenetOptions(o.frenet); !s.ok()) return s;
  if (auto s = ValidateTrackingOptions(o.tracking); !s.ok()) return s;
  const VehicleLimits &a = o.frenet.limits, &b = o.tracking.limits;
  if (a.wheelbase_m != b.wheelbase_m || a.max_steer_rad != b.max_steer_rad || a.max_accel_m_s2 != b.max_accel_m_s2 ||
      a.max_brake_m_s2 != b.max_brake_m_s2 || a.max_speed_m_s != b.max_speed_m_s || a.width_m != b.width_m) {
    return absl::InvalidArgumentError("the Frenet planner's and the tracker's vehicle limits differ; give one car");
  }
  return absl::OkStatus();
}

absl::StatusOr<std::unique_ptr<PlannerGrpcService>> PlannerGrpcService::Create(
    std::shared_ptr<map::client::MapSource> source, const PlannerOptions& options, const PlannerServiceLimits& limits) {
  if (source == nullptr) return absl::InvalidArgumentError("the planner needs a map source, got null");
  if (limits.workers < 1 || limits.max_queued < 0 || limits.max_routes < 1 || limits.idle_timeout.count() < 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("planner limits out of range: workers = ", limits.workers,
                     " (>= 1), max_queued = ", limits.max_queued, " (>= 0), max_routes = ", limits.max_routes,
                     " (>= 1), idle_timeout = ", limits.idle_timeout.count(), " s (>= 0)"));
  }
  if (auto s = ValidatePlannerOptions(options); !s.ok()) return s;
  auto frenet = FrenetPlanner::Create(options.frenet);
  if (!frenet.ok()) return frenet.status();
  return std::unique_ptr<PlannerGrpcService>(
      new PlannerGrpcService(std::move(source), options, std::move(*frenet), limits));
}

PlannerGrpcService::PlannerGrpcService(std::shared_ptr<map::client::MapSource> source, const PlannerOptions& options,
                                       FrenetPlanner frenet, const PlannerServiceLimits& limits)
    : source_(std::move(source)),
      options_(options),
      frenet_(std::move(frenet)),
      limits_(limits),
      executor_(std::make_unique<rpc::BoundedExecutor>(limits.workers, limits.max_queued)) {}

// The pool is drained first: queued work refers to this service.
PlannerGrpcService::~PlannerGrpcService() { executor_.reset(); }

absl::StatusOr<std::shared_ptr<RouteSession>> PlannerGrpcService::Find(const std::string& id) {
  absl::MutexLock lock(&mu_);
  auto it = routes_.find(id);
  if (it == routes_.end()) {
    return absl::NotFoundError(absl::StrCat("unknown route '", id, "'; plan one with PlanRoute"));
  }
  return it->second;
}

absl::Status PlannerGrpcService::MakeRoom() {
  if (routes_.size() < static_cast<size_t>(limits_.max_routes)) return absl::OkStatus();
  const auto now = std::chrono::steady_clock::now();
  auto oldest = routes_.end();
  std::chrono::steady_clock::time_point oldest_use;
  for (auto it = routes_.begin(); it != routes_.end(); ++it) {
    const auto used = it->second->last_used();
    if (now - used >= limits_.idle_timeout && (oldest == routes_.end() || used < oldest_use)) {
      oldest = it;
      oldest_use = used;
    }
  }
  if (oldest == routes_.end()) {
    return absl::ResourceExhaustedError(absl::StrCat(limits_.max_routes, " routes are held and none has been idle for ",
                                                     limits_.idle_timeout.count(),
                                                     " s; drop finished ones with DropRoute"));
  }
  // A Plan already running on it keeps its shared_ptr and finishes; later ticks get NOT_FOUND.
  routes_.erase(oldest);
  return absl::OkStatus();
}

absl::Status PlannerGrpcService::DoPlanRoute(const v1::PlanRouteRequest& req, v1::Route* resp) {
  auto start = PoseFromProto(req.start(), "start");
  if (!start.ok()) return start.status();
  auto map = source_->Map();
  if (!map.ok()) return map.status();
  std::shared_ptr<const map::RoadMap> road_map = map->first;
  auto goal = GoalFromProto(req, road_map->projection());
  if (!goal.ok()) return goal.status();
  auto planner = RoutePlanner::Create(road_map, options_.route);
  if (!planner.ok()) return planner.status();
  auto route = planner->PlanRoute(*start, *goal);
  if (!route.ok()) return route.status();

  absl::MutexLock lock(&mu_);
  if (auto s = MakeRoom(); !s.ok()) return s;
  std::string id;
  do {
    id = absl::StrCat("route-", next_id_++);
  } while (routes_.count(id) > 0);
  // The response is built before the route moves into its session.
  *resp = ToProto(*route, id);
  auto session =
      RouteSession::Create(id, std::move(road_map), std::move(*route), options_.tracker, options_.tracking.speed_pid);
  if (!session.ok()) return session.status();
  routes_[id] = std::move(*session);
  return absl::OkStatus();
}

absl::Status PlannerGrpcService::DoPlan(const v1::PlanRequest& req, v1::PlanResponse* resp) {
  auto tick = FromProto(req);
  if (!tick.ok()) return tick.status();
  auto session = Find(req.route_id());
  if (!session.ok()) return session.status();
  auto plan = (*session)->Plan(*tick, frenet_, options_.tracking);
  if (!plan.ok()) return plan.status();
  *resp = std::move(*plan);
  return absl::OkStatus();
}

grpc::ServerUnaryReactor* PlannerGrpcService::PlanRoute(grpc::CallbackServerContext* ctx,
                                                        const v1::PlanRouteRequest* req, v1::Route* resp) {
  return rpc::FinishOnExecutor(
      *executor_, ctx, [this, req, resp] { return DoPlanRoute(*req, resp); }, "planner is busy (queue full); retry");
}

grpc::ServerUnaryReactor* PlannerGrpcService::Plan(grpc::CallbackServerContext* ctx, const v1::PlanRequest* req,
                                                   v1::PlanResponse* resp) {
  return rpc::FinishOnExecutor(
      *executor_, ctx, [this, req, resp] { return DoPlan(*req, resp); },
      "planner is busy (queue full); retry next tick");
}

grpc::ServerUnaryReactor* PlannerGrpcService::DropRoute(grpc::CallbackServerContext* ctx,
                                                        const v1::DropRouteRequest* req, v1::DropRouteResponse*) {
  size_t erased = 0;
  {
    absl::MutexLock lock(&mu_);
    erased = routes_.erase(req->route_id());
  }
  if (erased == 0) {
    return rpc::FinishNow(ctx, absl::NotFoundError(absl::StrCat("unknown route '", req->route_id(), "'")));
  }
  return rpc::FinishNow(ctx, absl::OkStatus());
}

}  // namespace altpilot::planner::server
