#ifndef ALTPILOT_COMMON_RPC_HEALTH_PROBE_H_
#define ALTPILOT_COMMON_RPC_HEALTH_PROBE_H_

#include <chrono>
#include <memory>
#include <string>

#include <grpcpp/channel.h>

#include "absl/status/statusor.h"

// A client of the standard gRPC health checking protocol (grpc.health.v1.Health/Check), which
// every altpilot server answers (server_runner.cc): for `altpilot health`, the image's
// HEALTHCHECK and probes from outside. Debian ships no compiled stubs for health.proto, so the
// call is generic and its two one-field messages are written and read with protobuf's own
// wire-format streams.
namespace altpilot::rpc {

enum class ServingStatus { kUnknown = 0, kServing = 1, kNotServing = 2, kServiceUnknown = 3 };

const char* ServingStatusName(ServingStatus status);

// The serving status of `service` ("" = the server as a whole) on `channel`, or the call's error
// (UNAVAILABLE when nothing answers, NOT_FOUND for a name the server does not know,
// DEADLINE_EXCEEDED after `timeout`).
absl::StatusOr<ServingStatus> CheckHealth(const std::shared_ptr<grpc::Channel>& channel, const std::string& service,
                                          std::chrono::milliseconds timeout);

// The same for a server of this machine by the address it listens on: a wildcard host
// ("0.0.0.0:P", "[::]:P", ":P") is reached on loopback, with the transport security the server
// chose for its listen address under the process's TLS (tls.h): a server on 0.0.0.0 speaks TLS
// even to a loopback client.
absl::StatusOr<ServingStatus> CheckLocalHealth(const std::string& listen_address, const std::string& service,
                                               std::chrono::milliseconds timeout);

// "0.0.0.0:P" -> "127.0.0.1:P", "[::]:P" -> "[::1]:P", ":P" -> "127.0.0.1:P"; others unchanged.
std::string LoopbackFor(const std::string& listen_address);

}  // namespace altpilot::rpc

#endif  // ALTPILOT_COMMON_RPC_HEALTH_PROBE_H_
