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
  // A car's link to the edge fails without a word (out of coverage, a cable pulled): pings find a
  // dead connection within keepalive time + timeout instead of TCP's minutes, and a link that is
  // back is retried within max_reconnect_backoff instead of gRPC's default two minutes. The
  // servers permit these pings (server_runner.cc).
  args.SetInt(GRPC_ARG_KEEPALIVE_TIME_MS, static_cast<int>(options.keepalive.count()));
  args.SetInt(GRPC_ARG_KEEPALIVE_TIMEOUT_MS, static_cast<int>(options.keepalive_timeout.count()));
  args.SetInt(GRPC_ARG_KEEPALIVE_PERMIT_WITHOUT_CALLS, 1);
  args.SetInt(GRPC_ARG_HTTP2_MAX_PINGS_WITHOUT_DATA, 0);
  args.SetInt(GRPC_ARG_MAX_RECONNECT_BACKOFF_MS, static_cast<int>(options.max_reconnect_backoff.count()));
  args.SetInt(GRPC_ARG_INITIAL_RECONNECT_BACKOFF_MS, 500);
  // gRPC reads this one as the minimum connect timeout (not a backoff).
  args.SetInt(GRPC_ARG_MIN_RECONNECT_BACKOFF_MS, static_cast<int>(options.min_connect_timeout.count()));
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
