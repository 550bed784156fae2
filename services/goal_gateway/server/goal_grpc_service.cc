#include "services/goal_gateway/server/goal_grpc_service.h"

#include "common/rpc/reactors.h"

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

}  // namespace altpilot::goal_gateway::server
