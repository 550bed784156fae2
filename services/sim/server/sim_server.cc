#include "services/sim/server/sim_server.h"

#include "absl/strings/str_cat.h"

namespace altpilot::sim::server {

absl::StatusOr<rpc::ServerOptions> SimServerOptionsFrom(const Config& c) {
  rpc::ServerOptions o;
  auto address = c.GetString("server.address", absl::StrCat("127.0.0.1:", kDefaultSimPort));
  if (!address.ok()) return address.status();
  o.address = *address;
  auto metrics = c.GetString("server.metrics_address", absl::StrCat("127.0.0.1:", kDefaultSimMetricsPort));
  if (!metrics.ok()) return metrics.status();
  o.metrics_address = *metrics;
  auto bytes = c.GetInt("server.max_message_bytes", o.max_message_bytes);
  if (!bytes.ok()) return bytes.status();
  if (*bytes < 1024 || *bytes > (1LL << 30)) {
    return absl::InvalidArgumentError("server.max_message_bytes must be in [1 KiB, 1 GiB]");
  }
  o.max_message_bytes = static_cast<int>(*bytes);
  return o;
}

absl::StatusOr<std::unique_ptr<SimServer>> SimServer::Start(const rpc::ServerOptions& options) {
  std::unique_ptr<SimServer> s(new SimServer());
  s->service_ = std::make_unique<SimGrpcService>();
  rpc::ServerOptions named = options;
  named.name = "sim service";
  named.health_names = {v1::SimService::service_full_name()};
  auto runner = rpc::ServerRunner::Start(named, {s->service_.get()});
  if (!runner.ok()) return runner.status();
  s->runner_ = std::move(*runner);
  return s;
}

SimServer::~SimServer() {
  if (runner_) {
    runner_->Shutdown();
    runner_->Wait();
  }
}

}  // namespace altpilot::sim::server
