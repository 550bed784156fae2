#include "common/rpc/health_probe.h"

#include <future>
#include <vector>

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <google/protobuf/wire_format_lite.h>
#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/support/byte_buffer.h>

#include <grpcpp/create_channel.h>

#include "absl/strings/match.h"
#include "common/rpc/client.h"
#include "common/rpc/status.h"
#include "common/rpc/tls.h"

namespace altpilot::rpc {
namespace {

using google::protobuf::internal::WireFormatLite;

// HealthCheckRequest { string service = 1; }
grpc::ByteBuffer Request(const std::string& service) {
  std::string bytes;
  {
    google::protobuf::io::StringOutputStream raw(&bytes);
    google::protobuf::io::CodedOutputStream out(&raw);
    if (!service.empty()) WireFormatLite::WriteString(1, service, &out);
  }
  grpc::Slice slice(bytes);
  return grpc::ByteBuffer(&slice, 1);
}

// HealthCheckResponse { ServingStatus status = 1; } (absent = UNKNOWN; other fields skipped).
absl::StatusOr<ServingStatus> Response(const grpc::ByteBuffer& buffer) {
  std::vector<grpc::Slice> slices;
  if (!buffer.Dump(&slices).ok()) return absl::DataLossError("unreadable health check response");
  std::string bytes;
  for (const auto& s : slices) bytes.append(reinterpret_cast<const char*>(s.begin()), s.size());
  google::protobuf::io::CodedInputStream in(reinterpret_cast<const uint8_t*>(bytes.data()),
                                            static_cast<int>(bytes.size()));
  uint32_t status = 0;
  while (const uint32_t tag = in.ReadTag()) {
    if (tag == WireFormatLite::MakeTag(1, WireFormatLite::WIRETYPE_VARINT)) {
      if (!in.ReadVarint32(&status)) return absl::DataLossError("truncated health check response");
    } else if (!WireFormatLite::SkipField(&in, tag)) {
      return absl::DataLossError("malformed health check response");
    }
  }
  if (status > 3) return absl::DataLossError("health check response with an unknown status");
  return static_cast<ServingStatus>(status);
}

}  // namespace

const char* ServingStatusName(ServingStatus status) {
  switch (status) {
    case ServingStatus::kServing: return "SERVING";
    case ServingStatus::kNotServing: return "NOT_SERVING";
    case ServingStatus::kServiceUnknown: return "SERVICE_UNKNOWN";
    case ServingStatus::kUnknown: break;
  }
  return "UNKNOWN";
}

absl::StatusOr<ServingStatus> CheckHealth(const std::shared_ptr<grpc::Channel>& channel, const std::string& service,
                                          std::chrono::milliseconds timeout) {
  grpc::GenericStub stub(channel);
  auto ctx = MakeClientContext(timeout);
  const grpc::ByteBuffer request = Request(service);
  grpc::ByteBuffer response;
  std::promise<grpc::Status> done;
  stub.UnaryCall(ctx.get(), "/grpc.health.v1.Health/Check", grpc::StubOptions(), &request, &response,
                 [&done](grpc::Status s) { done.set_value(std::move(s)); });
  const grpc::Status status = done.get_future().get();
  if (!status.ok()) return FromGrpcStatus(status);
  return Response(response);
}

std::string LoopbackFor(const std::string& listen_address) {
  const auto colon = listen_address.rfind(':');
  if (colon == std::string::npos) return listen_address;
  const std::string host = listen_address.substr(0, colon), port = listen_address.substr(colon);
  if (host.empty() || host == "0.0.0.0" || host == "*") return "127.0.0.1" + port;
  if (host == "[::]") return "[::1]" + port;
  return listen_address;
}

absl::StatusOr<ServingStatus> CheckLocalHealth(const std::string& listen_address, const std::string& service,
                                               std::chrono::milliseconds timeout) {
  auto channel = grpc::CreateCustomChannel(LoopbackFor(listen_address), ChannelCredentialsFor(listen_address),
                                           grpc::ChannelArguments());
  return CheckHealth(channel, service, timeout);
}

}  // namespace altpilot::rpc
