#ifndef ALTPILOT_SERVICES_PLANNER_SERVER_PLANNER_GRPC_SERVICE_H_
#define ALTPILOT_SERVICES_PLANNER_SERVER_PLANNER_GRPC_SERVICE_H_

#include <chrono>
#include <map>
#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "altpilot/v1/planner.grpc.pb.h"
#include "common/rpc/bounded_executor.h"
#include "services/map/client/map_source.h"
#include "services/planner/controllers.h"
#include "services/planner/frenet_planner.h"
#include "services/planner/route_planner.h"
#include "services/planner/route_window.h"
#include "services/planner/server/route_session.h"

namespace altpilot::planner::server {

struct PlannerServiceLimits {
  int workers = 2;
  int max_queued = 16;
  int max_routes = 256;
  // When max_routes are held, the least recently used route unused for this long is dropped to
  // make room for a new one; if none is that idle, PlanRoute answers RESOURCE_EXHAUSTED.
  std::chrono::seconds idle_timeout{300};
};

// The planner's algorithm options, held const by the service. The vehicle limits in `frenet` and
// `tracking` are the same car's and must agree.
struct PlannerOptions {
  RoutePlannerOptions route;
  RouteTrackerOptions tracker;  // tracker.lookahead_m is the length of PlanResponse.waypoints
  FrenetOptions frenet;
  TrackingOptions tracking;
};

// OK, or INVALID_ARGUMENT naming the first bad field.
absl::Status ValidatePlannerOptions(const PlannerOptions& options);

// The thin gRPC adapter of the planner (callback API). PlanRoute and Plan run on a bounded worker
// pool (a full queue answers RESOURCE_EXHAUSTED); one route's ticks are serialized, different
// routes plan in parallel. DropRoute answers on the callback thread.
class PlannerGrpcService final : public v1::PlannerService::CallbackService {
 public:
  // INVALID_ARGUMENT for invalid options or limits.
  static absl::StatusOr<std::unique_ptr<PlannerGrpcService>> Create(std::shared_ptr<map::client::MapSource> source,
                                                                    const PlannerOptions& options,
                                                                    const PlannerServiceLimits& limits);
  ~PlannerGrpcService() override;

  grpc::ServerUnaryReactor* PlanRoute(grpc::CallbackServerContext*, const v1::PlanRouteRequest*, v1::Route*) override;
  grpc::ServerUnaryReactor* Plan(grpc::CallbackServerContext*, const v1::PlanRequest*, v1::PlanResponse*) override;
  grpc::ServerUnaryReactor* DropRoute(grpc::CallbackServerContext*, const v1::DropRouteRequest*,
                                      v1::DropRouteResponse*) override;

 private:
  PlannerGrpcService(std::shared_ptr<map::client::MapSource> source, const PlannerOptions& options,
                     FrenetPlanner frenet, const PlannerServiceLimits& limits);

  absl::Status DoPlanRoute(const v1::PlanRouteRequest& request, v1::Route* route);
  absl::Status DoPlan(const v1::PlanRequest& request, v1::PlanResponse* response);
  absl::StatusOr<std::shared_ptr<RouteSession>> Find(const std::string& id);
  absl::Status MakeRoom() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);

  std::shared_ptr<map::client::MapSource> source_;
  const PlannerOptions options_;
  const FrenetPlanner frenet_;  // immutable; Plan is const and thread-safe
  const PlannerServiceLimits limits_;
  absl::Mutex mu_;
  std::map<std::string, std::shared_ptr<RouteSession>> routes_ ABSL_GUARDED_BY(mu_);
  uint64_t next_id_ ABSL_GUARDED_BY(mu_) = 1;
  std::unique_ptr<rpc::BoundedExecutor> executor_;
};

}  // namespace altpilot::planner::server

#endif  // ALTPILOT_SERVICES_PLANNER_SERVER_PLANNER_GRPC_SERVICE_H_
