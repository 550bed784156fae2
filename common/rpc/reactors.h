#ifndef ALTPILOT_COMMON_RPC_REACTORS_H_
#define ALTPILOT_COMMON_RPC_REACTORS_H_

#include <functional>
#include <string>

#include <grpcpp/server_context.h>
#include <grpcpp/support/server_callback.h>

#include "absl/status/status.h"
#include "common/rpc/bounded_executor.h"

// How altpilot's callback handlers finish unary RPCs.
namespace altpilot::rpc {

// Finishes at once with `status` (fast work done on the callback thread).
grpc::ServerUnaryReactor* FinishNow(grpc::CallbackServerContext* ctx, const absl::Status& status);

// Runs `work` on `executor` (slow work must not block gRPC's callback threads) and finishes with its
// status; a call cancelled or past its deadline before it runs is not run. When the executor's
// queue is full the call finishes at once with RESOURCE_EXHAUSTED and `busy_message`.
grpc::ServerUnaryReactor* FinishOnExecutor(BoundedExecutor& executor, grpc::CallbackServerContext* ctx,
                                           std::function<absl::Status()> work, const std::string& busy_message);

// A server-streaming call answered with `status` at once (e.g. NOT_FOUND for an unknown id).
template <typename T>
class FinishedWriteReactor : public grpc::ServerWriteReactor<T> {
 public:
  explicit FinishedWriteReactor(const grpc::Status& status) { this->Finish(status); }
  void OnDone() override { delete this; }
};

}  // namespace altpilot::rpc

#endif  // ALTPILOT_COMMON_RPC_REACTORS_H_
