#ifndef ALTPILOT_SERVICES_PERCEPTION_SERVER_PERCEPTION_GRPC_SERVICE_H_
#define ALTPILOT_SERVICES_PERCEPTION_SERVER_PERCEPTION_GRPC_SERVICE_H_

#include <memory>

#include "altpilot/v1/perception.grpc.pb.h"
#include "common/rpc/bounded_executor.h"
#include "common/text/text_encoder.h"
#include "services/perception/perception.h"

namespace altpilot::perception::server {

// The thin gRPC adapter of perception (callback API). Frames are processed on a bounded worker
// pool (a full queue answers RESOURCE_EXHAUSTED); landmark queries given as tags are encoded with
// `text_encoder`, which must be the map's encoder so the features share one space.
class PerceptionGrpcService final : public v1::PerceptionService::CallbackService {
 public:
  PerceptionGrpcService(std::shared_ptr<const Perception> perception,
                        std::shared_ptr<const text::TextEncoder> text_encoder, int workers = 2, int max_queued = 4);
  ~PerceptionGrpcService() override;

  grpc::ServerUnaryReactor* Process(grpc::CallbackServerContext*, const v1::ProcessRequest*,
                                    v1::PerceptionResult*) override;

 private:
  std::shared_ptr<const Perception> perception_;
  std::shared_ptr<const text::TextEncoder> text_encoder_;
  std::unique_ptr<rpc::BoundedExecutor> executor_;
};

}  // namespace altpilot::perception::server

#endif  // ALTPILOT_SERVICES_PERCEPTION_SERVER_PERCEPTION_GRPC_SERVICE_H_
