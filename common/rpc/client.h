#ifndef ALTPILOT_COMMON_RPC_CLIENT_H_
#define ALTPILOT_COMMON_RPC_CLIENT_H_

#include <chrono>
#include <memory>
#include <string>

#include <grpcpp/channel.h>
#include <grpcpp/client_context.h>
#include <grpcpp/server_context.h>

#include "absl/status/statusor.h"

namespace altpilot::rpc {

struct ChannelOptions {
  // Largest message either side may send (bytes).
  int max_message_bytes = 64 << 20;
  // HTTP/2 pings on an idle connection, and how long an unanswered ping takes to declare it dead.
  std::chrono::milliseconds keepalive{10000}, keepalive_timeout{5000};
  // Longest wait between reconnection attempts once the peer is unreachable.
  std::chrono::milliseconds max_reconnect_backoff{4000};
  // The least time one connection attempt (TCP, TLS, HTTP/2 SETTINGS) is given. Over a cellular
  // link (300 ms round trips, a lost SYN retried after 1 s) that takes seconds: at 500 ms a car
  // never connected to the edge.
  std::chrono::milliseconds min_connect_timeout{5000};
};

// A channel to `address` ("host:port"), plaintext or mutual TLS as the process is configured
// (common/rpc/tls.h). Creating it does not connect.
std::shared_ptr<grpc::Channel> MakeChannel(const std::string& address, const ChannelOptions& options = {});

// Waits until the channel is connected or `timeout` passes.
absl::Status WaitForChannel(const std::shared_ptr<grpc::Channel>& channel, std::chrono::milliseconds timeout);

// A client context with a deadline `timeout` from now. Every client call in altpilot goes through
// this (or the overload below), so no call can hang forever.
std::unique_ptr<grpc::ClientContext> MakeClientContext(std::chrono::milliseconds timeout);

// Same, for a call made while serving `parent`: propagates cancellation and uses the earlier of
// the parent's deadline and now + timeout.
std::unique_ptr<grpc::ClientContext> MakeClientContext(std::chrono::milliseconds timeout,
                                                       const grpc::CallbackServerContext& parent);

}  // namespace altpilot::rpc

#endif  // ALTPILOT_COMMON_RPC_CLIENT_H_
