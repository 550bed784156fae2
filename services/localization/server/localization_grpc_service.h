#ifndef ALTPILOT_SERVICES_LOCALIZATION_SERVER_LOCALIZATION_GRPC_SERVICE_H_
#define ALTPILOT_SERVICES_LOCALIZATION_SERVER_LOCALIZATION_GRPC_SERVICE_H_

#include <chrono>
#include <map>
#include <memory>
#include <string>

#include "absl/synchronization/mutex.h"
#include "altpilot/v1/localization.grpc.pb.h"
#include "common/rpc/bounded_executor.h"
#include "services/map/client/map_source.h"
#include "services/localization/server/session.h"

namespace altpilot::localization::server {

struct LocalizationServiceLimits {
  int workers = 2;
  int max_queued = 8;
  int max_sessions = 64;
  // A session without calls for this long is closed when room is needed for a new one.
  std::chrono::seconds idle_timeout{600};
};

// The thin gRPC adapter of localization (callback API). Initialize and Update run on a bounded
// worker pool (a full queue answers RESOURCE_EXHAUSTED); one session's calls are serialized.
class LocalizationGrpcService final : public v1::LocalizationService::CallbackService {
 public:
  LocalizationGrpcService(std::shared_ptr<map::client::MapSource> source, LocalizerOptions defaults,
                          LocalizationServiceLimits limits);
  ~LocalizationGrpcService() override;

  grpc::ServerUnaryReactor* Initialize(grpc::CallbackServerContext*, const v1::InitializeRequest*,
                                       v1::PoseEstimate*) override;
  grpc::ServerUnaryReactor* Update(grpc::CallbackServerContext*, const v1::UpdateRequest*, v1::PoseEstimate*) override;
  grpc::ServerWriteReactor<v1::PoseEstimate>* Watch(grpc::CallbackServerContext*, const v1::WatchRequest*) override;
  grpc::ServerUnaryReactor* CloseSession(grpc::CallbackServerContext*, const v1::CloseSessionRequest*,
                                         v1::CloseSessionResponse*) override;

 private:
  absl::Status DoInitialize(const v1::InitializeRequest& request, v1::PoseEstimate* estimate);
  absl::StatusOr<std::shared_ptr<Session>> Find(const std::string& id);
  absl::Status MakeRoom() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);

  std::shared_ptr<map::client::MapSource> source_;
  const LocalizerOptions defaults_;
  const LocalizationServiceLimits limits_;
  absl::Mutex mu_;
  std::map<std::string, std::shared_ptr<Session>> sessions_ ABSL_GUARDED_BY(mu_);
  uint64_t next_id_ ABSL_GUARDED_BY(mu_) = 1;
  std::unique_ptr<rpc::BoundedExecutor> executor_;
};

}  // namespace altpilot::localization::server

#endif  // ALTPILOT_SERVICES_LOCALIZATION_SERVER_LOCALIZATION_GRPC_SERVICE_H_
