#ifndef ALTPILOT_SERVICES_GOAL_GATEWAY_SERVER_GOAL_GRPC_SERVICE_H_
#define ALTPILOT_SERVICES_GOAL_GATEWAY_SERVER_GOAL_GRPC_SERVICE_H_

#include <map>
#include <memory>

#include "altpilot/v1/goal.grpc.pb.h"
#include "common/rpc/bounded_executor.h"
#include "services/goal_gateway/server/goal_gateway.h"

namespace altpilot::goal_gateway::server {

// The thin gRPC adapter: the `authorization` metadata and the request go to the GoalGateway on a
// worker (its calls block on the map service, a pilot, or an LLM).
class GoalGrpcService final : public v1::GoalService::CallbackService {
 public:
  GoalGrpcService(GoalGateway* gateway, int workers, int max_queued)
      : gateway_(gateway), executor_(std::make_unique<rpc::BoundedExecutor>(workers, max_queued)) {}

  grpc::ServerUnaryReactor* Resolve(grpc::CallbackServerContext*, const v1::GoalRequest*, v1::GoalResolution*) override;
  grpc::ServerUnaryReactor* Submit(grpc::CallbackServerContext*, const v1::GoalRequest*, v1::GoalRecord*) override;
  grpc::ServerUnaryReactor* Get(grpc::CallbackServerContext*, const v1::GetGoalRequest*, v1::GoalRecord*) override;
  grpc::ServerUnaryReactor* ListLandmarks(grpc::CallbackServerContext*, const v1::ListLandmarksRequest*,
                                          v1::ListLandmarksResponse*) override;
  grpc::ServerUnaryReactor* SearchLandmarks(grpc::CallbackServerContext*, const v1::SearchLandmarksRequest*,
                                            v1::SearchLandmarksResponse*) override;
  grpc::ServerUnaryReactor* CreateLandmark(grpc::CallbackServerContext*, const v1::CreateLandmarkRequest*,
                                           v1::Landmark*) override;
  grpc::ServerUnaryReactor* UpdateLandmark(grpc::CallbackServerContext*, const v1::UpdateLandmarkRequest*,
                                           v1::Landmark*) override;
  grpc::ServerUnaryReactor* DeleteLandmark(grpc::CallbackServerContext*, const v1::DeleteLandmarkRequest*,
                                           v1::DeleteLandmarkResponse*) override;
  grpc::ServerUnaryReactor* GetMapInfo(grpc::CallbackServerContext*, const v1::GetMapInfoRequest*,
                                       v1::MapInfo*) override;
  grpc::ServerUnaryReactor* GetRoads(grpc::CallbackServerContext*, const v1::GetRoadsRequest*,
                                     v1::RoadNetwork*) override;
  grpc::ServerUnaryReactor* ListVehicles(grpc::CallbackServerContext*, const v1::ListVehiclesRequest*,
                                         v1::ListVehiclesResponse*) override;
  grpc::ServerUnaryReactor* GetVehicleHistory(grpc::CallbackServerContext*, const v1::GetVehicleHistoryRequest*,
                                              v1::VehicleHistory*) override;
  grpc::ServerWriteReactor<v1::MissionStatus>* WatchVehicle(grpc::CallbackServerContext*,
                                                            const v1::WatchVehicleRequest*) override;

 private:
  // Runs gateway->*method(authorization, *req) on the executor and finishes with its status.
  template <typename Req, typename Resp, typename Method>
  grpc::ServerUnaryReactor* Run(grpc::CallbackServerContext* ctx, const Req* req, Resp* resp, Method method);

  GoalGateway* gateway_;
  std::unique_ptr<rpc::BoundedExecutor> executor_;
  // The relays of open WatchVehicle streams, by subscription token.
  absl::Mutex watches_mu_;
  std::map<int, std::unique_ptr<VehicleWatch>> watches_ ABSL_GUARDED_BY(watches_mu_);
  int next_watch_ ABSL_GUARDED_BY(watches_mu_) = 1;
};

}  // namespace altpilot::goal_gateway::server

#endif  // ALTPILOT_SERVICES_GOAL_GATEWAY_SERVER_GOAL_GRPC_SERVICE_H_
