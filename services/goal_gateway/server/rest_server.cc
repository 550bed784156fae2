#include "services/goal_gateway/server/rest_server.h"

#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>

#include <google/protobuf/util/json_util.h>
#include <httplib.h>
#include <nlohmann/json.hpp>
#include <prometheus/counter.h>
#include <prometheus/registry.h>

#include "absl/container/flat_hash_map.h"
#include "absl/hash/hash.h"
#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/synchronization/mutex.h"
#include "common/logging.h"
#include "common/rpc/server_runner.h"
#include "services/goal_gateway/server/elastic_task_queue.h"
#include "services/goal_gateway/server/openapi.h"

namespace altpilot::goal_gateway::server {

// Open event streams, in all and per token (kept as a hash: the token itself is not stored).
class StreamSlots {
 public:
  StreamSlots(int max_total, int max_per_token) : max_total_(max_total), max_per_token_(max_per_token) {}

  absl::Status Acquire(size_t token) {
    absl::MutexLock lock(&mu_);
    if (total_ >= max_total_) {
      return absl::ResourceExhaustedError(
          absl::StrCat("the gateway has ", total_, " event streams open, its limit; retry later"));
    }
    int& mine = per_token_[token];
    if (mine >= max_per_token_) {
      return absl::ResourceExhaustedError(absl::StrCat(
          "this token has ", mine, " event streams open, its limit; close one (another tab?) first"));
    }
    ++mine;
    ++total_;
    return absl::OkStatus();
  }

  void Release(size_t token) {
    absl::MutexLock lock(&mu_);
    --total_;
    if (--per_token_[token] <= 0) per_token_.erase(token);
  }

 private:
  const int max_total_;
  const int max_per_token_;
  absl::Mutex mu_;
  int total_ ABSL_GUARDED_BY(mu_) = 0;
  absl::flat_hash_map<size_t, int> per_token_ ABSL_GUARDED_BY(mu_);
};

namespace {

using google::protobuf::Message;

int HttpCode(absl::StatusCode code) {
  switch (code) {
    case absl::StatusCode::kOk: return 200;
    case absl::StatusCode::kInvalidArgument:
    case absl::StatusCode::kOutOfRange: return 400;
    case absl::StatusCode::kUnauthenticated: return 401;
    case absl::StatusCode::kPermissionDenied: return 403;
    case absl::StatusCode::kNotFound: return 404;
    case absl::StatusCode::kAlreadyExists:
    case absl::StatusCode::kAborted:
    case absl::StatusCode::kFailedPrecondition: return 409;
    case absl::StatusCode::kResourceExhausted: return 429;
    case absl::StatusCode::kCancelled: return 499;
    case absl::StatusCode::kUnimplemented: return 501;
    case absl::StatusCode::kUnavailable: return 503;
    case absl::StatusCode::kDeadlineExceeded: return 504;
    default: return 500;
  }
}

std::string CodeName(absl::StatusCode code) {
  std::string s = absl::StatusCodeToString(code);  // "INVALID_ARGUMENT"-style, as gRPC names them
  for (char& c : s) c = c == ' ' ? '_' : static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

// `http_status` 0: the code's mapping (HttpCode); 413, 415: the statuses no gRPC code maps to.
void Error(httplib::Response& res, const absl::Status& s, int http_status = 0) {
  res.status = http_status != 0 ? http_status : HttpCode(s.code());
  if (s.code() == absl::StatusCode::kUnauthenticated) res.set_header("WWW-Authenticate", "Bearer");
  const nlohmann::json body = {
      {"error", {{"code", res.status}, {"status", CodeName(s.code())}, {"message", std::string(s.message())}}}};
  res.set_content(body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n", "application/json");
}

absl::StatusOr<std::string> ToJson(const Message& m) {
  google::protobuf::util::JsonPrintOptions o;
  o.always_print_primitive_fields = true;
  std::string body;
  if (auto s = google::protobuf::util::MessageToJsonString(m, &body, o); !s.ok()) {
    return absl::InternalError(absl::StrCat("cannot write the answer as JSON: ", s.message().ToString()));
  }
  return body;
}

void Reply(httplib::Response& res, const Message& m) {
  auto body = ToJson(m);
  if (!body.ok()) return Error(res, body.status());
  res.status = 200;
  res.set_content(*body + "\n", "application/json");
}

// The JSON body into `m`; false (and `res` set) when it is not JSON for that message.
bool ParseBody(const httplib::Request& req, httplib::Response& res, Message* m) {
  const std::string type = req.get_header_value("Content-Type");
  // The media type before any parameters (";charset=utf-8"), exactly: "text/plain;x=application/json" is not JSON.
  std::string media_type = absl::AsciiStrToLower(type.substr(0, type.find(';')));
  absl::StripAsciiWhitespace(&media_type);
  if (!type.empty() && media_type != "application/json") {
    Error(res, absl::InvalidArgumentError(absl::StrCat("send JSON (Content-Type: application/json), not ", type)), 415);
    return false;
  }
  google::protobuf::util::JsonParseOptions o;
  o.ignore_unknown_fields = false;  // a misspelled field is an error, not a silent default
  if (auto s = google::protobuf::util::JsonStringToMessage(req.body, m, o); !s.ok()) {
    Error(res, absl::InvalidArgumentError(
                   absl::StrCat("the body is not a valid ", m->GetDescriptor()->name(), ": ", s.message().ToString())));
    return false;
  }
  return true;
}

template <typename Resp>
void Answer(httplib::Response& res, const absl::StatusOr<Resp>& r) {
  if (!r.ok()) {
    Error(res, r.status());
  } else {
    Reply(res, *r);
  }
}

absl::Status ParseBbox(const std::string& text, v1::LatLonBox* box) {
  std::vector<std::string> parts = absl::StrSplit(text, ',');
  double v[4];
  if (parts.size() != 4 || !absl::SimpleAtod(parts[0], &v[0]) || !absl::SimpleAtod(parts[1], &v[1]) ||
      !absl::SimpleAtod(parts[2], &v[2]) || !absl::SimpleAtod(parts[3], &v[3])) {
    return absl::InvalidArgumentError(
        absl::StrCat("bbox must be min_lat,min_lon,max_lat,max_lon in degrees, got '", text, "'"));
  }
  box->mutable_min()->set_lat(v[0]);
  box->mutable_min()->set_lon(v[1]);
  box->mutable_max()->set_lat(v[2]);
  box->mutable_max()->set_lon(v[3]);
  return absl::OkStatus();
}

absl::Status ParseCount(const httplib::Request& req, const char* name, uint32_t* out) {
  if (!req.has_param(name)) return absl::OkStatus();
  if (!absl::SimpleAtoi(req.get_param_value(name), out)) {
    return absl::InvalidArgumentError(absl::StrCat(name, " must be a non-negative integer"));
  }
  return absl::OkStatus();
}

// The route a request took, from a fixed set: the metric's label.
std::string RouteLabel(const httplib::Request& req) {
  const std::string& p = req.path;
  const bool known_method = req.method == "GET" || req.method == "POST" || req.method == "PATCH" || req.method == "DELETE";
  const std::string method = known_method ? req.method : "OTHER";
  for (const char* route : {"/v1/healthz", "/v1/openapi.json", "/v1/goals:resolve", "/v1/goals",
                            "/v1/landmarks:search", "/v1/landmarks", "/v1/map/roads", "/v1/map", "/v1/vehicles"}) {
    if (p.rfind(route, 0) != 0) continue;
    if (std::string_view(route) == "/v1/vehicles" && p.size() > 12) {
      return method + (absl::EndsWith(p, "/history") ? " /v1/vehicles/{id}/history" : " /v1/vehicles/{id}/events");
    }
    return absl::StrCat(method, " ", route);
  }
  return p.rfind("/v1/", 0) == 0 ? "unknown /v1" : "dashboard";
}

}  // namespace

absl::StatusOr<std::unique_ptr<RestServer>> RestServer::Start(const RestOptions& options, GoalGateway* gateway,
                                                              prometheus::Registry* metrics) {
  auto hp = rpc::ParseHostPort(options.address);
  if (!hp.ok()) return hp.status();
  std::unique_ptr<RestServer> s(new RestServer());
  s->options_ = options;
  s->gateway_ = gateway;
  s->host_ = hp->first;
  if (options.tls_cert.empty() != options.tls_key.empty()) {
    return absl::InvalidArgumentError("rest.tls needs both cert and key (PEM files), or neither for plain HTTP");
  }
  if (!options.tls_cert.empty()) {
    for (const std::string* f : {&options.tls_cert, &options.tls_key}) {
      if (access(f->c_str(), R_OK) != 0) {
        return absl::InvalidArgumentError(absl::StrCat("rest.tls: cannot read '", *f, "'"));
      }
    }
    auto https = std::make_unique<httplib::SSLServer>(options.tls_cert.c_str(), options.tls_key.c_str());
    if (!https->is_valid()) {
      return absl::InvalidArgumentError(absl::StrCat("rest.tls: '", options.tls_cert, "' and '", options.tls_key,
                                                     "' are not a PEM certificate and its private key"));
    }
    s->scheme_ = "https";
    s->http_ = std::move(https);
  } else {
    s->http_ = std::make_unique<httplib::Server>();
  }
  s->http_->set_payload_max_length(options.max_body_bytes);
  const size_t threads = static_cast<size_t>(std::max(8, options.threads));
  s->http_->new_task_queue = [threads] {
    return new ElasticTaskQueue({.min_threads = 4, .max_threads = threads, .idle_timeout = std::chrono::seconds(30)});
  };
  s->streams_ = std::make_shared<StreamSlots>(std::max(1, options.max_streams), std::max(1, options.max_streams_per_token));
  s->http_->set_read_timeout(10, 0);
  s->http_->set_write_timeout(10, 0);
  s->http_->set_keep_alive_timeout(5);
  // An answer is written as headers, then body: with Nagle's algorithm the body waited for the
  // client's delayed ACK of the headers on a kept-alive connection (+40 ms per request; a fresh
  // connection escaped it only while the kernel still ACKed at once).
  s->http_->set_tcp_nodelay(true);
  // The dashboard runs only its own bundle (no inline script: a tag that slipped into the DOM as
  // HTML still could not run); Leaflet positions with inline styles; tiles are not fetched.
  s->http_->set_default_headers({
      {"X-Content-Type-Options", "nosniff"},
      {"Content-Security-Policy",
       "default-src 'self'; script-src 'self'; style-src 'self' 'unsafe-inline'; img-src 'self' data:; "
       "connect-src 'self'; object-src 'none'; base-uri 'none'; form-action 'self'; frame-ancestors 'none'"},
      {"X-Frame-Options", "DENY"},
      // The event stream's token may ride in the URL (EventSource sends no headers).
      {"Referrer-Policy", "no-referrer"},
  });
  if (!options.dashboard_dir.empty() && std::filesystem::is_regular_file(options.dashboard_dir + "/index.html")) {
    s->dashboard_ = s->http_->set_mount_point("/", options.dashboard_dir);
  } else if (!options.dashboard_dir.empty()) {
    ALTPILOT_LOG(WARNING) << "no dashboard in " << options.dashboard_dir
                          << " (build it: cd clients/dashboard && npm ci && npm run build)";
  }
  s->Routes();
  if (metrics != nullptr) {
    auto& family = prometheus::BuildCounter()
                       .Name("altpilot_rest_requests_total")
                       .Help("REST answers by route and HTTP status (401, 413, 429 included)")
                       .Register(*metrics);
    // Called once per answered request, refusals before routing included.
    s->http_->set_logger([&family](const httplib::Request& req, const httplib::Response& res) {
      family.Add({{"route", RouteLabel(req)}, {"code", std::to_string(res.status)}}).Increment();
    });
  }
  if (hp->second == 0) {
    s->port_ = s->http_->bind_to_any_port(s->host_);
  } else if (s->http_->bind_to_port(s->host_, hp->second)) {
    s->port_ = hp->second;
  } else {
    s->port_ = -1;
  }
  if (s->port_ <= 0) {
    return absl::UnavailableError(absl::StrCat("the REST server cannot listen on ", options.address,
                                               " (in use, or not an address of this machine)"));
  }
  httplib::Server* http = s->http_.get();
  s->thread_ = std::thread([http] { http->listen_after_bind(); });
  for (int i = 0; i < 500 && !http->is_running(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ALTPILOT_LOG(INFO) << "goal gateway REST on " << s->base_url();
  return s;
}

std::string RestServer::base_url() const { return absl::StrCat(scheme_, "://", host_, ":", port_, "/v1/"); }

std::string RestServer::dashboard_url() const {
  return dashboard_ ? absl::StrCat(scheme_, "://", host_, ":", port_, "/") : "";
}

namespace {

// Shuts down (both directions) every connection this process accepted on local `port`: the
// sockets httplib's workers are blocked reading from or writing to. Their reads return at once,
// so the workers close them and finish; without this a client trickling a request a byte at a
// time held Shutdown for as long as it kept trickling (every read succeeds, so no read timeout).
// httplib does not hand out its accepted sockets; on Linux each is an fd of this process whose
// local port is the server's and that does not listen.
void ShutdownAcceptedConnections(int port) {
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator("/proc/self/fd", ec)) {
    int fd = -1;
    if (!absl::SimpleAtoi(entry.path().filename().string(), &fd) || fd < 0) continue;
    sockaddr_storage local{};
    socklen_t len = sizeof(local);
    if (getsockname(fd, reinterpret_cast<sockaddr*>(&local), &len) != 0) continue;  // not a socket
    int local_port = -1;
    if (local.ss_family == AF_INET) local_port = ntohs(reinterpret_cast<const sockaddr_in&>(local).sin_port);
    if (local.ss_family == AF_INET6) local_port = ntohs(reinterpret_cast<const sockaddr_in6&>(local).sin6_port);
    if (local_port != port) continue;
    int listening = 0;
    socklen_t optlen = sizeof(listening);
    if (getsockopt(fd, SOL_SOCKET, SO_ACCEPTCONN, &listening, &optlen) != 0 || listening) continue;
    ::shutdown(fd, SHUT_RDWR);
  }
}

}  // namespace

void RestServer::Shutdown() {
  stopping_->store(true);
  if (!http_) return;
  http_->stop();  // the listening socket is closed: nothing more is accepted
  // The listener's thread returns once every connection's worker has finished: a worker between
  // two ticks of an event stream sees `stopping_` within a second, the others are cut off here.
  if (thread_.joinable()) {
    ShutdownAcceptedConnections(port_);
    thread_.join();
  }
}

RestServer::~RestServer() { Shutdown(); }

void RestServer::Routes() {
  GoalGateway* g = gateway_;
  httplib::Server& h = *http_;
  const auto auth = [](const httplib::Request& req) { return req.get_header_value("Authorization"); };

  // A body over the limit is refused from its Content-Length, before a byte of it is read (else
  // the answer waits for the whole body, or for the read timeout when the client never sends it).
  const size_t max_body = options_.max_body_bytes;
  // Every route is registered here, and recorded as "METHOD /template" (routes()): the OpenAPI
  // document must describe exactly these (a test compares the two).
  const auto route = [this, &h](const char* method, const char* path, const std::string& pattern,
                                httplib::Server::Handler handler) {
    routes_.push_back(absl::StrCat(method, " ", path));
    const std::string_view m = method;
    if (m == "GET") h.Get(pattern, std::move(handler));
    if (m == "POST") h.Post(pattern, std::move(handler));
    if (m == "PATCH") h.Patch(pattern, std::move(handler));
    if (m == "DELETE") h.Delete(pattern, std::move(handler));
  };
  h.set_pre_routing_handler([max_body](const httplib::Request& req, httplib::Response& res) {
    const std::string length = req.get_header_value("Content-Length");
    uint64_t bytes = 0;
    if (length.empty() || !absl::SimpleAtoi(length, &bytes) || bytes <= max_body) {
      return httplib::Server::HandlerResponse::Unhandled;
    }
    Error(res, absl::InvalidArgumentError(absl::StrCat("the request body has ", bytes, " bytes, more than the ",
                                                       max_body, " allowed")),
          413);
    res.set_header("Connection", "close");  // the unread body must not be taken for the next request
    return httplib::Server::HandlerResponse::Handled;
  });
  route("GET", "/v1/healthz", "/v1/healthz", [](const httplib::Request&, httplib::Response& res) {
    res.set_content("{\"status\":\"SERVING\"}\n", "application/json");
  });
  auto openapi = std::make_shared<const std::string>(OpenApiDocument().dump(1) + "\n");
  route("GET", "/v1/openapi.json", "/v1/openapi.json", [openapi](const httplib::Request&, httplib::Response& res) {
    res.set_content(*openapi, "application/json");
  });
  route("POST", "/v1/goals", "/v1/goals", [g, auth](const httplib::Request& req, httplib::Response& res) {
    v1::GoalRequest q;
    if (ParseBody(req, res, &q)) Answer(res, g->Submit(auth(req), q));
  });
  route("POST", "/v1/goals:resolve", "/v1/goals:resolve",
        [g, auth](const httplib::Request& req, httplib::Response& res) {
    v1::GoalRequest q;
    if (ParseBody(req, res, &q)) Answer(res, g->Resolve(auth(req), q));
  });
  route("GET", "/v1/goals/{id}", R"(/v1/goals/([A-Za-z0-9_\-]{1,64}))",
        [g, auth](const httplib::Request& req, httplib::Response& res) {
    v1::GetGoalRequest q;
    q.set_id(req.matches[1]);
    Answer(res, g->Get(auth(req), q));
  });
  route("GET", "/v1/landmarks", "/v1/landmarks", [g, auth](const httplib::Request& req, httplib::Response& res) {
    v1::ListLandmarksRequest q;
    uint32_t limit = 0;
    absl::Status s = ParseCount(req, "limit", &limit);
    if (s.ok() && req.has_param("bbox")) s = ParseBbox(req.get_param_value("bbox"), q.mutable_box());
    if (!s.ok()) return Error(res, s);
    q.set_limit(limit);
    Answer(res, g->ListLandmarks(auth(req), q));
  });
  route("GET", "/v1/landmarks:search", "/v1/landmarks:search",
        [g, auth](const httplib::Request& req, httplib::Response& res) {
    v1::SearchLandmarksRequest q;
    q.set_query(req.get_param_value("q"));
    uint32_t k = 10;
    if (auto s = ParseCount(req, "k", &k); !s.ok()) return Error(res, s);
    q.set_k(k);
    Answer(res, g->SearchLandmarks(auth(req), q));
  });
  route("POST", "/v1/landmarks", "/v1/landmarks", [g, auth](const httplib::Request& req, httplib::Response& res) {
    v1::CreateLandmarkRequest q;
    if (ParseBody(req, res, &q)) Answer(res, g->CreateLandmark(auth(req), q));
  });
  route("PATCH", "/v1/landmarks/{id}", R"(/v1/landmarks/([A-Za-z0-9_\-/]{1,80}))",
        [g, auth](const httplib::Request& req, httplib::Response& res) {
    v1::UpdateLandmarkRequest q;
    if (!ParseBody(req, res, &q)) return;
    q.set_id(req.matches[1]);
    Answer(res, g->UpdateLandmark(auth(req), q));
  });
  route("DELETE", "/v1/landmarks/{id}", R"(/v1/landmarks/([A-Za-z0-9_\-/]{1,80}))",
        [g, auth](const httplib::Request& req, httplib::Response& res) {
    v1::DeleteLandmarkRequest q;
    q.set_id(req.matches[1]);
    Answer(res, g->DeleteLandmark(auth(req), q));
  });
  route("GET", "/v1/findings", "/v1/findings", [g, auth](const httplib::Request& req, httplib::Response& res) {
    v1::ListFindingsRequest q;
    absl::Status s = absl::OkStatus();
    if (req.has_param("bbox")) s = ParseBbox(req.get_param_value("bbox"), q.mutable_box());
    if (s.ok() && req.has_param("kinds")) {
      for (const std::string& k : std::vector<std::string>(absl::StrSplit(req.get_param_value("kinds"), ','))) {
        v1::FindingKind kind;
        if (!v1::FindingKind_Parse(absl::AsciiStrToUpper(k), &kind) || kind == v1::FINDING_KIND_UNSPECIFIED) {
          s = absl::InvalidArgumentError(absl::StrCat(
              "kinds: '", k, "' is not one of likely_missing, likely_misplaced, likely_mislabeled, candidate_new"));
          break;
        }
        q.add_kinds(kind);
      }
    }
    if (s.ok() && req.has_param("include_resolved")) {
      const std::string v = req.get_param_value("include_resolved");
      if (v != "true" && v != "false") s = absl::InvalidArgumentError("include_resolved must be true or false");
      q.set_include_resolved(v == "true");
    }
    if (!s.ok()) return Error(res, s);
    Answer(res, g->ListFindings(auth(req), q));
  });
  using Decision = std::pair<const char*, v1::ResolveFindingRequest::Decision>;
  for (const Decision& d : {Decision{"accept", v1::ResolveFindingRequest::ACCEPT},
                            Decision{"reject", v1::ResolveFindingRequest::REJECT}}) {
    const auto [verb, decision] = d;
    route("POST", absl::StrCat("/v1/findings/{id}:", verb).c_str(),
          absl::StrCat(R"(/v1/findings/([A-Za-z0-9_\-:#/.]{1,200}):)", verb),
          [g, auth, decision](const httplib::Request& req, httplib::Response& res) {
            v1::ResolveFindingRequest q;
            q.set_id(req.matches[1]);
            q.set_decision(decision);
            Answer(res, g->ResolveFinding(auth(req), q));
          });
  }
  route("GET", "/v1/map", "/v1/map", [g, auth](const httplib::Request& req, httplib::Response& res) {
    Answer(res, g->GetMapInfo(auth(req), v1::GetMapInfoRequest()));
  });
  route("GET", "/v1/map/roads", "/v1/map/roads", [g, auth](const httplib::Request& req, httplib::Response& res) {
    Answer(res, g->GetRoads(auth(req), v1::GetRoadsRequest()));
  });
  route("GET", "/v1/vehicles", "/v1/vehicles", [g, auth](const httplib::Request& req, httplib::Response& res) {
    Answer(res, g->ListVehicles(auth(req), v1::ListVehiclesRequest()));
  });
  route("GET", "/v1/vehicles/{id}/history", R"(/v1/vehicles/([A-Za-z0-9_\-]{1,64})/history)",
        [g, auth](const httplib::Request& req, httplib::Response& res) {
          v1::GetVehicleHistoryRequest q;
          q.set_vehicle_id(req.matches[1]);
          q.set_mission_id(req.get_param_value("mission"));
          Answer(res, g->GetVehicleHistory(auth(req), q));
        });
  std::shared_ptr<std::atomic<bool>> stopping = stopping_;
  std::shared_ptr<StreamSlots> streams = streams_;
  route("GET", "/v1/vehicles/{id}/events", R"(/v1/vehicles/([A-Za-z0-9_\-]{1,64})/events)",
        [g, auth, stopping, streams](const httplib::Request& req,
                                                                                   httplib::Response& res) {
    std::string authorization = auth(req);
    if (authorization.empty() && req.has_param("access_token")) {
      authorization = "Bearer " + req.get_param_value("access_token");
    }
    auto latest = std::make_shared<LatestStatus>();
    auto watch = g->WatchVehicle(authorization, req.matches[1],
                                 [latest](const v1::MissionStatus& s) { latest->Offer(s); });
    if (!watch.ok()) return Error(res, watch.status());
    // Counted once the token is known to be good: a stream holds a thread for as long as it is open.
    const size_t token = absl::Hash<std::string>{}(authorization);
    if (auto slot = streams->Acquire(token); !slot.ok()) return Error(res, slot);
    std::shared_ptr<VehicleWatch> relay(std::move(*watch));
    res.set_header("Cache-Control", "no-cache");
    auto last_write = std::make_shared<std::chrono::steady_clock::time_point>(std::chrono::steady_clock::now());
    res.set_chunked_content_provider(
        "text/event-stream",
        [latest, stopping, last_write](size_t, httplib::DataSink& sink) {
          if (stopping->load()) return false;
          v1::MissionStatus status;
          std::string chunk;
          if (latest->Take(absl::Seconds(1), &status)) {
            auto body = ToJson(status);
            if (!body.ok()) return false;
            chunk = absl::StrCat("event: status\ndata: ", *body, "\n\n");
          } else if (std::chrono::steady_clock::now() - *last_write > std::chrono::seconds(10)) {
            chunk = ": ping\n\n";  // keeps proxies and the browser from timing the stream out
          } else {
            return true;
          }
          *last_write = std::chrono::steady_clock::now();
          return sink.write(chunk.data(), chunk.size());  // false once the client has gone
        },
        [relay, streams, token](bool) { streams->Release(token); });  // the relay lives until the stream ends
  });
  h.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty()) return;  // a handler already wrote the error
    if (res.status == 413) {
      Error(res, absl::InvalidArgumentError("the request body is too large"), 413);
    } else if (res.status == 404) {
      Error(res, absl::NotFoundError(absl::StrCat("no route ", req.method, " ", req.path, " (see docs/goal_gateway.md)")));
    }
  });
}

}  // namespace altpilot::goal_gateway::server
