#include "common/rpc/server_runner.h"

#include <netdb.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <thread>

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/health_check_service_interface.h>
#include <grpcpp/security/server_credentials.h>
#include <grpcpp/server_builder.h>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "common/logging.h"
#include "common/rpc/tls.h"

namespace altpilot::rpc {

absl::StatusOr<std::pair<std::string, int>> ParseHostPort(const std::string& address) {
  const auto colon = address.rfind(':');
  int port = -1;
  if (colon == std::string::npos || colon == 0 || !absl::SimpleAtoi(address.substr(colon + 1), &port) || port < 0 ||
      port > 65535) {
    return absl::InvalidArgumentError(
        absl::StrCat("address '", address, "' is not host:port with a port in [0, 65535]"));
  }
  return std::make_pair(address.substr(0, colon), port);
}

absl::StatusOr<std::unique_ptr<ServerRunner>> ServerRunner::Start(const ServerOptions& options,
                                                                  const std::vector<grpc::Service*>& services,
                                                                  std::shared_ptr<prometheus::Registry> registry) {
  auto host_port = ParseHostPort(options.address);
  if (!host_port.ok()) return host_port.status();
  std::unique_ptr<ServerRunner> runner(new ServerRunner());
  runner->options_ = options;
  runner->registry_ = registry ? std::move(registry) : std::make_shared<prometheus::Registry>();
  runner->metrics_ = std::make_unique<RpcMetrics>(*runner->registry_);

  if (!options.metrics_address.empty()) {
    if (auto mp = ParseHostPort(options.metrics_address); !mp.ok()) return mp.status();
    try {
      // civetweb's defaults (2 threads, 30 s request timeout) let two idle sockets stall every
      // scrape for 30 s: more threads, and a connection that sends no request is dropped in 2 s.
      runner->exposer_ = std::make_unique<prometheus::Exposer>(std::vector<std::string>{
          "listening_ports", options.metrics_address, "num_threads", "8", "request_timeout_ms", "2000",
          "keep_alive_timeout_ms", "2000", "enable_keep_alive", "yes"});
    } catch (const std::exception& e) {
      return absl::UnavailableError(
          absl::StrCat("cannot serve metrics on ", options.metrics_address, ": ", e.what()));
    }
    runner->exposer_->RegisterCollectable(runner->registry_);
    const auto ports = runner->exposer_->GetListeningPorts();
    runner->metrics_port_ = ports.empty() ? 0 : ports.front();
  }

  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  builder.AddListeningPort(options.address, ServerCredentialsFor(options.address), &runner->port_);
  builder.SetMaxReceiveMessageSize(options.max_message_bytes);
  builder.SetMaxSendMessageSize(options.max_message_bytes);
  // Clients ping idle connections every 10 s (client.cc); a server that counted those as abuse
  // would close a car's landmark stream with "too_many_pings".
  builder.AddChannelArgument(GRPC_ARG_HTTP2_MIN_RECV_PING_INTERVAL_WITHOUT_DATA_MS, 5000);
  builder.AddChannelArgument(GRPC_ARG_KEEPALIVE_PERMIT_WITHOUT_CALLS, 1);
  builder.AddChannelArgument(GRPC_ARG_KEEPALIVE_TIME_MS, 30000);
  builder.AddChannelArgument(GRPC_ARG_KEEPALIVE_TIMEOUT_MS, 10000);
  for (grpc::Service* s : services) builder.RegisterService(s);
  runner->reflection_v1_ = std::make_unique<ReflectionV1Relay>();
  builder.RegisterCallbackGenericService(runner->reflection_v1_.get());
  std::vector<std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface>> interceptors;
  interceptors.push_back(std::make_unique<MetricsInterceptorFactory>(runner->metrics_.get()));
  builder.experimental().SetInterceptorCreators(std::move(interceptors));

  runner->server_ = builder.BuildAndStart();
  if (!runner->server_ || runner->port_ == 0) {
    return absl::UnavailableError(absl::StrCat("cannot listen on ", options.address,
                                               " (address in use, or not an address of this machine?)"));
  }
  runner->reflection_v1_->SetChannel(runner->server_->InProcessChannel(grpc::ChannelArguments()));
  if (auto* health = runner->server_->GetHealthCheckService()) {
    health->SetServingStatus(true);
    for (const std::string& name : options.health_names) health->SetServingStatus(name, true);
  }
  ALTPILOT_LOG(INFO) << options.name << " listening on " << runner->address()
                     << (runner->metrics_port_ ? absl::StrCat(", metrics on :", runner->metrics_port_, "/metrics")
                                               : std::string());
  return runner;
}

ServerRunner::~ServerRunner() {
  Shutdown(std::chrono::milliseconds(500));
  Wait();
  if (reflection_v1_) reflection_v1_->SetChannel(nullptr);  // the in-process channel before the server
  StopExposer();
}

std::string ServerRunner::address() const {
  auto hp = ParseHostPort(options_.address);
  return absl::StrCat(hp.ok() ? hp->first : "127.0.0.1", ":", port_);
}

void ServerRunner::Shutdown(std::chrono::milliseconds grace) {
  if (shut_down_ || !server_) return;
  shut_down_ = true;
  if (auto* health = server_->GetHealthCheckService()) health->SetServingStatus(false);
  server_->Shutdown(std::chrono::system_clock::now() + grace);
}

void ServerRunner::StopExposer() {
  if (!exposer_) return;
  // civetweb (behind prometheus::Exposer) polls its listening socket in 2 s quanta and sees its
  // stop flag only when poll returns; loopback connections made while it stops wake it at once.
  auto hp = ParseHostPort(options_.metrics_address);
  std::string host = hp.ok() ? hp->first : "127.0.0.1";
  if (host.empty() || host == "0.0.0.0" || host == "[::]") host = "127.0.0.1";
  std::atomic<bool> stopped{false};
  std::thread waker([&stopped, host, port = metrics_port_] {
    while (!stopped.load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      addrinfo* res = nullptr;
      if (getaddrinfo(host.c_str(), std::to_string(port).c_str(), nullptr, &res) != 0 || !res) continue;
      const int fd = socket(res->ai_family, SOCK_STREAM, 0);
      if (fd >= 0) {
        connect(fd, res->ai_addr, res->ai_addrlen);
        close(fd);
      }
      freeaddrinfo(res);
    }
  });
  exposer_.reset();
  stopped = true;
  waker.join();
}

void ServerRunner::Wait() {
  if (server_) server_->Wait();
}

}  // namespace altpilot::rpc
