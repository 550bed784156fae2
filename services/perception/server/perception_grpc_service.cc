#include "services/perception/server/perception_grpc_service.h"

#include "common/rpc/reactors.h"
#include "services/perception/server/process_request.h"

namespace altpilot::perception::server {
PerceptionGrpcService::PerceptionGrpcService(std::shared_ptr<const Perception> perception,
                                             std::shared_ptr<const text::TextEncoder> text_encoder, int workers,
                                             int max_queued)
    : perception_(std::move(perception)),
      text_encoder_(std::move(text_encoder)),
      executor_(std::make_unique<rpc::BoundedExecutor>(workers, max_queued)) {}

PerceptionGrpcService::~PerceptionGrpcService() { executor_.reset(); }

grpc::ServerUnaryReactor* PerceptionGrpcService::Process(grpc::CallbackServerContext* ctx,
                                                         const v1::ProcessRequest* req, v1::PerceptionResult* resp) {
  return rpc::FinishOnExecutor(
      *executor_, ctx, [this, req, resp] { return ProcessRequest(*perception_, *text_encoder_, *req, resp); },
      "perception is busy (frame queue full); drop this frame or retry");
}

}  // namespace altpilot::perception::server
