#ifndef ALTPILOT_COMMON_RPC_REFLECTION_V1_H_
#define ALTPILOT_COMMON_RPC_REFLECTION_V1_H_

#include <atomic>
#include <memory>

#include <grpcpp/channel.h>
#include <grpcpp/generic/async_generic_service.h>

namespace altpilot::rpc {

// gRPC server reflection under its stable name, grpc.reflection.v1.ServerReflection (what grpcurl,
// Postman and current grpc_cli ask first). The gRPC release this builds against serves only
// grpc.reflection.v1alpha; the two protocols are the same messages with the same field numbers
// under another package, so each v1 stream is relayed, byte for byte, to the server's own v1alpha
// service over an in-process channel. Registered as the server's generic service, it answers every
// other unknown method UNIMPLEMENTED, as the server would without it.
class ReflectionV1Relay : public grpc::CallbackGenericService {
 public:
  static constexpr const char* kMethod = "/grpc.reflection.v1.ServerReflection/ServerReflectionInfo";
  static constexpr const char* kTarget = "/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo";

  // The server's in-process channel, once it is built (before that, v1 answers UNAVAILABLE).
  void SetChannel(std::shared_ptr<grpc::Channel> channel) { std::atomic_store(&channel_, std::move(channel)); }

  grpc::ServerGenericBidiReactor* CreateReactor(grpc::GenericCallbackServerContext* ctx) override;

 private:
  std::shared_ptr<grpc::Channel> channel_;
};

}  // namespace altpilot::rpc

#endif  // ALTPILOT_COMMON_RPC_REFLECTION_V1_H_
