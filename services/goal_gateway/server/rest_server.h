#ifndef ALTPILOT_SERVICES_GOAL_GATEWAY_SERVER_REST_SERVER_H_
#define ALTPILOT_SERVICES_GOAL_GATEWAY_SERVER_REST_SERVER_H_

#include <atomic>
#include <memory>
#include <string>
#include <vector>
#include <thread>

#include "absl/status/statusor.h"
#include "services/goal_gateway/server/goal_gateway.h"

namespace httplib {
class Server;
}
namespace prometheus {
class Registry;
}

namespace altpilot::goal_gateway::server {

class StreamSlots;

struct RestOptions {
  // "host:port"; port 0 picks a free one.
  std::string address = "127.0.0.1:8080";
  // Larger request bodies are refused with 413.
  size_t max_body_bytes = 64 * 1024;
  // The built dashboard (clients/dashboard/dist) served at "/"; empty or missing: not served.
  std::string dashboard_dir;
  // Connections served at once. Each holds a thread while open (cpp-httplib), started on demand
  // (ElasticTaskQueue), so idle or slow sockets cannot starve the rest below this bound.
  int threads = 256;
  // Open event streams (a dashboard watching a vehicle holds one for hours) in all and per
  // token; more are refused with 429.
  int max_streams = 64;
  int max_streams_per_token = 4;
  // HTTPS with this certificate and key (PEM files); both empty: plain HTTP (loopback, or behind
  // a TLS-terminating proxy). Clients authenticate with their bearer tokens, not certificates.
  std::string tls_cert, tls_key;
};

// REST/JSON for the mobile app and the dashboard: the GoalService's messages in protobuf's JSON
// mapping, over HTTP/1.1 or HTTPS (cpp-httplib). Routes (docs/goal_gateway.md):
//   POST   /v1/goals               Submit      GET /v1/goals/{id}           Get
//   POST   /v1/goals:resolve       Resolve
//   GET    /v1/landmarks?bbox=min_lat,min_lon,max_lat,max_lon&limit=N    ListLandmarks
//   GET    /v1/landmarks:search?q=TEXT&k=N                               SearchLandmarks
//   POST   /v1/landmarks           CreateLandmark (operator)
//   PATCH  /v1/landmarks/{id}      UpdateLandmark (operator)
//   DELETE /v1/landmarks/{id}      DeleteLandmark (operator)
//   GET    /v1/map  /v1/map/roads  /v1/vehicles                           GetMapInfo, GetRoads, ListVehicles
//   GET    /v1/vehicles/{id}/history  GetVehicleHistory (?mission=ID for a recent one)
//   GET    /v1/vehicles/{id}/events  server-sent events of the vehicle's MissionStatus (the token
//                                    may come as ?access_token=, since EventSource sends no headers)
//   GET    /v1/healthz             no token needed
//   GET    /                       the dashboard, when RestOptions::dashboard_dir holds it
// Errors: the gRPC code mapped to HTTP (400, 401, 403, 404, 409, 413, 415, 429, 503, 504) with
// {"error": {"code", "status", "message"}}, "code" the HTTP status. A body whose Content-Length
// is over max_body_bytes is refused before it is read. Every answer carries nosniff and, for the
// dashboard, a Content-Security-Policy that allows only the page's own scripts.
class RestServer {
 public:
  // With `metrics`, every answer is counted in altpilot_rest_requests_total{route, code} (route:
  // one of a fixed set, so a client cannot make new series).
  static absl::StatusOr<std::unique_ptr<RestServer>> Start(const RestOptions& options, GoalGateway* gateway,
                                                           prometheus::Registry* metrics = nullptr);
  ~RestServer();

  int port() const { return port_; }
  // "http://host:port/v1/"
  std::string base_url() const;
  // "http://host:port/" when the dashboard is served, else empty.
  std::string dashboard_url() const;
  // "METHOD /path" of every route served, path parameters in braces ("GET /v1/goals/{id}").
  const std::vector<std::string>& routes() const { return routes_; }
  void Shutdown();

 private:
  RestServer() = default;
  void Routes();

  RestOptions options_;
  GoalGateway* gateway_ = nullptr;
  std::vector<std::string> routes_;
  std::unique_ptr<httplib::Server> http_;  // an httplib::SSLServer with rest.tls
  std::string scheme_ = "http";
  bool dashboard_ = false;
  // Set by Shutdown: open event streams end (they hold the server's worker threads).
  std::shared_ptr<std::atomic<bool>> stopping_ = std::make_shared<std::atomic<bool>>(false);
  std::shared_ptr<StreamSlots> streams_;
  std::thread thread_;
  std::string host_;
  int port_ = 0;
};

}  // namespace altpilot::goal_gateway::server

#endif  // ALTPILOT_SERVICES_GOAL_GATEWAY_SERVER_REST_SERVER_H_
