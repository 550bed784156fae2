#include "common/rpc/client.h"

#include <grpcpp/create_channel.h>
#include <grpcpp/security/credentials.h>
#include <grpcpp/support/channel_arguments.h>

#include "absl/strings/str_cat.h"
#include "common/rpc/tls.h"

namespace altpilot::rpc {

std::shared_ptr<grpc::Channel> MakeChannel(const std::string& address, const ChannelOptions& options) {
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(options.max_message_bytes);
  args.SetMaxSendMessageSize(options.max_message_bytes);
  // Plaintext, or mutual TLS when the process is configured for it (common/rpc/tls.h).
  return grpc::CreateCustomChannel(address, ChannelCredentialsFor(address), args);
}

absl::Status WaitForChannel(const std::shared_ptr<grpc::Channel>& channel, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::system_clock::now() + timeout;
  if (channel->WaitForConnected(deadline)) return absl::OkStatus();
  return absl::UnavailableError(absl::StrCat("could not connect within ", timeout.count(), " ms"));
}

std::unique_ptr<grpc::ClientContext> MakeClientContext(std::chrono::milliseconds timeout) {
  auto ctx = std::make_unique<grpc::ClientContext>();
  ctx->set_deadline(std::chrono::system_clock::now() + timeout);
  return ctx;
}

std::unique_ptr<grpc::ClientContext> MakeClientContext(std::chrono::milliseconds timeout,
                                                       const grpc::CallbackServerContext& parent) {
  auto ctx = grpc::ClientContext::FromCallbackServerContext(parent);
  const auto own = std::chrono::system_clock::now() + timeout;
  // FromCallbackServerContext already carries the parent's deadline; only ever shorten it.
  if (own < ctx->deadline()) ctx->set_deadline(own);
  return ctx;
}

}  // namespace altpilot::rpc
