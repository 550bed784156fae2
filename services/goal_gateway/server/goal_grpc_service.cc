#include "services/goal_gateway/server/goal_grpc_service.h"

#include "common/rpc/latest_value_writer.h"
#include "common/rpc/reactors.h"
#include "common/rpc/status.h"

namespace altpilot::goal_gateway::server {
namespace {

std::string AuthorizationOf(const grpc::CallbackServerContext* ctx) {
  const auto& md = ctx->client_metadata();
  const auto it = md.find("authorization");
  return it == md.end() ? std::string() : std::string(it->second.data(), it->second.size());
}

}  // namespace

template <typename Req, typename Resp, typename Method>
grpc::ServerUnaryReactor* GoalGrpcService::Run(grpc::CallbackServerContext* ctx, const Req* req, Resp* resp,
                                               Method method) {
  GoalGateway* gateway = gateway_;
  std::string authorization = AuthorizationOf(ctx);
  return rpc::FinishOnExecutor(
      *executor_, ctx,
      [gateway, authorization = std::move(authorization), req, resp, method]() -> absl::Status {
        auto r = (gateway->*method)(authorization, *req);
        if (!r.ok()) return r.status();
        *resp = std::move(*r);
        return absl::OkStatus();
      },
      "the goal gateway is busy; retry");
}

grpc::ServerUnaryReactor* GoalGrpcService::Resolve(grpc::CallbackServerContext* ctx, const v1::GoalRequest* req,
                                                   v1::GoalResolution* resp) {
  return Run(ctx, req, resp, &GoalGateway::Resolve);
}
grpc::ServerUnaryReactor* GoalGrpcService::Submit(grpc::CallbackServerContext* ctx, const v1::GoalRequest* req,
                                                  v1::GoalRecord* resp) {
  return Run(ctx, req, resp, &GoalGateway::Submit);
}
grpc::ServerUnaryReactor* GoalGrpcService::Get(grpc::CallbackServerContext* ctx, const v1::GetGoalRequest* req,
                                               v1::GoalRecord* resp) {
  return Run(ctx, req, resp, &GoalGateway::Get);
}
grpc::ServerUnaryReactor* GoalGrpcService::ListLandmarks(grpc::CallbackServerContext* ctx,
                                                         const v1::ListLandmarksRequest* req,
                                                         v1::ListLandmarksResponse* resp) {
  return Run(ctx, req, resp, &GoalGateway::ListLandmarks);
}
grpc::ServerUnaryReactor* GoalGrpcService::SearchLandmarks(grpc::CallbackServerContext* ctx,
                                                           const v1::SearchLandmarksRequest* req,
                                                           v1::SearchLandmarksResponse* resp) {
  return Run(ctx, req, resp, &GoalGateway::SearchLandmarks);
}
grpc::ServerUnaryReactor* GoalGrpcService::CreateLandmark(grpc::CallbackServerContext* ctx,
                                                          const v1::CreateLandmarkRequest* req, v1::Landmark* resp) {
  return Run(ctx, req, resp, &GoalGateway::CreateLandmark);
}
grpc::ServerUnaryReactor* GoalGrpcService::UpdateLandmark(grpc::CallbackServerContext* ctx,
                                                          const v1::UpdateLandmarkRequest* req, v1::Landmark* resp) {
  return Run(ctx, req, resp, &GoalGateway::UpdateLandmark);
}
grpc::ServerUnaryReactor* GoalGrpcService::DeleteLandmark(grpc::CallbackServerContext* ctx,
                                                          const v1::DeleteLandmarkRequest* req,
                                                          v1::DeleteLandmarkResponse* resp) {
  return Run(ctx, req, resp, &GoalGateway::DeleteLandmark);
}

grpc::ServerUnaryReactor* GoalGrpcService::GetMapInfo(grpc::CallbackServerContext* ctx, const v1::GetMapInfoRequest* req,
                                                      v1::MapInfo* resp) {
  return Run(ctx, req, resp, &GoalGateway::GetMapInfo);
}
grpc::ServerUnaryReactor* GoalGrpcService::GetRoads(grpc::CallbackServerContext* ctx, const v1::GetRoadsRequest* req,
                                                    v1::RoadNetwork* resp) {
  return Run(ctx, req, resp, &GoalGateway::GetRoads);
}
grpc::ServerUnaryReactor* GoalGrpcService::ListVehicles(grpc::CallbackServerContext* ctx,
                                                        const v1::ListVehiclesRequest* req,
                                                        v1::ListVehiclesResponse* resp) {
  return Run(ctx, req, resp, &GoalGateway::ListVehicles);
}

grpc::ServerUnaryReactor* GoalGrpcService::GetVehicleHistory(grpc::CallbackServerContext* ctx,
                                                             const v1::GetVehicleHistoryRequest* req,
                                                             v1::VehicleHistory* resp) {
  return Run(ctx, req, resp, &GoalGateway::GetVehicleHistory);
}

grpc::ServerWriteReactor<v1::MissionStatus>* GoalGrpcService::WatchVehicle(grpc::CallbackServerContext* ctx,
                                                                          const v1::WatchVehicleRequest* req) {
  using Writer = rpc::LatestValueWriter<v1::MissionStatus>;
  // The relay needs the writer's offer callback, which exists only inside subscribe: the watch is
  // made there, so an authorization failure is known first.
  const std::string authorization = AuthorizationOf(ctx);
  return new Writer(
      [&](Writer::Offer offer, Writer::End end) {
        auto watch = gateway_->WatchVehicle(authorization, req->vehicle_id(), std::move(offer));
        if (!watch.ok()) {
          end(rpc::ToGrpcStatus(watch.status()));
          return 0;
        }
        absl::MutexLock lock(&watches_mu_);
        const int token = next_watch_++;
        watches_[token] = std::move(*watch);
        return token;
      },
      [this](int token) {
        std::unique_ptr<VehicleWatch> watch;
        {
          absl::MutexLock lock(&watches_mu_);
          auto it = watches_.find(token);
          if (it == watches_.end()) return;
          watch = std::move(it->second);
          watches_.erase(it);
        }
        watch.reset();  // cancels the pilot stream and joins its thread, outside the lock
      });
}

}  // namespace altpilot::goal_gateway::server
