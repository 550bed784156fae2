#ifndef ALTPILOT_TESTS_INTEGRATION_GRPC_PROBE_H_
#define ALTPILOT_TESTS_INTEGRATION_GRPC_PROBE_H_

#include <memory>
#include <string>

#include <grpcpp/channel.h>

// Protocol-level probes of gRPC's standard services, spoken with the generic stub and hand-encoded
// protobuf bytes (Debian ships neither the health/reflection .proto files nor grpcurl, and linking
// a second generated copy of them into one binary conflicts with libgrpc++'s own).
namespace altpilot::testing {

// grpc.health.v1.Health/Check for `service` ("" = the server as a whole), by the product's own
// client (common/rpc/health_probe.h). Returns the ServingStatus number (1 = SERVING,
// 2 = NOT_SERVING) or -1 on an RPC error.
int HealthCheck(const std::shared_ptr<grpc::Channel>& channel, const std::string& service);

// grpc.reflection.<version>.ServerReflection list_services ("v1alpha" or "v1"): the raw response
// bytes (service names appear in them as strings), or empty on failure.
std::string ReflectionListServices(const std::shared_ptr<grpc::Channel>& channel,
                                   const std::string& version = "v1alpha");

// HTTP GET http://127.0.0.1:port/path; empty on failure.
std::string HttpGet(int port, const std::string& path);

// A raw TCP connection to 127.0.0.1:port: what an idle, slow or hostile client holds open.
// Receives wait at most 3 s (servers here time reads out after 5–10 s, so an answer that comes
// only after a timeout is not seen).
class RawSocket {
 public:
  explicit RawSocket(int port);
  ~RawSocket();
  RawSocket(const RawSocket&) = delete;
  RawSocket& operator=(const RawSocket&) = delete;

  bool connected() const { return connected_; }
  bool Send(const std::string& bytes);
  // What arrives within 3 s, until `until` is seen or the peer closes.
  std::string Receive(const std::string& until);

 private:
  int fd_;
  bool connected_ = false;
};

}  // namespace altpilot::testing

#endif  // ALTPILOT_TESTS_INTEGRATION_GRPC_PROBE_H_
