#include "services/goal_gateway/server/goal_gateway_server.h"

#include <cstdlib>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "common/status_macros.h"

namespace altpilot::goal_gateway::server {
namespace {

absl::Status InRange(const char* key, double v, double lo, double hi) {
  if (!(v >= lo && v <= hi)) return absl::InvalidArgumentError(absl::StrCat(key, " must be in [", lo, ", ", hi, "]"));
  return absl::OkStatus();
}

absl::Status ReadResolver(const Config& c, ResolverOptions* r) {
  double v = 0;
  int64_t n = 0;
  ALTPILOT_ASSIGN_OR_RETURN(v, c.GetDouble("resolver.min_score", r->min_score));
  r->min_score = static_cast<float>(v);
  ALTPILOT_ASSIGN_OR_RETURN(v, c.GetDouble("resolver.intent_min_score", r->intent_min_score));
  r->intent_min_score = static_cast<float>(v);
  ALTPILOT_ASSIGN_OR_RETURN(v, c.GetDouble("resolver.fallback_min_score", r->fallback_min_score));
  r->fallback_min_score = static_cast<float>(v);
  ALTPILOT_ASSIGN_OR_RETURN(v, c.GetDouble("resolver.tie_margin", r->tie_margin));
  r->tie_margin = static_cast<float>(v);
  ALTPILOT_ASSIGN_OR_RETURN(v, c.GetDouble("resolver.ambiguity_margin", r->ambiguity_margin));
  r->ambiguity_margin = static_cast<float>(v);
  ALTPILOT_ASSIGN_OR_RETURN(v, c.GetDouble("resolver.same_kind_similarity", r->same_kind_similarity));
  r->same_kind_similarity = static_cast<float>(v);
  ALTPILOT_ASSIGN_OR_RETURN(n, c.GetInt("resolver.max_candidates", r->max_candidates));
  r->max_candidates = static_cast<int>(n);
  ALTPILOT_ASSIGN_OR_RETURN(r->max_snap_m, c.GetDouble("resolver.max_snap_m", r->max_snap_m));
  ALTPILOT_ASSIGN_OR_RETURN(r->max_walk_m, c.GetDouble("resolver.max_walk_m", r->max_walk_m));
  ALTPILOT_ASSIGN_OR_RETURN(n, c.GetInt("resolver.max_text_chars", static_cast<int64_t>(r->max_text_chars)));
  if (n <= 0 || n > 100000) return absl::InvalidArgumentError("resolver.max_text_chars must be in [1, 100000]");
  r->max_text_chars = static_cast<size_t>(n);
  return ValidateResolverOptions(*r);
}

absl::Status ReadMission(const Config& c, v1::MissionOptions* m) {
  std::string method;
  ALTPILOT_ASSIGN_OR_RETURN(method, c.GetString("mission.method", "altpilot"));
  m->set_method(method);
  bool b = false;
  ALTPILOT_ASSIGN_OR_RETURN(b, c.GetBool("mission.global_start", true));
  m->set_global_start(b);
  ALTPILOT_ASSIGN_OR_RETURN(b, c.GetBool("mission.report_truth", true));
  m->set_report_truth(b);
  double v = 0;
  ALTPILOT_ASSIGN_OR_RETURN(v, c.GetDouble("mission.max_sim_s", 600));
  if (auto s = InRange("mission.max_sim_s", v, 1, 86400); !s.ok()) return s;
  m->set_max_sim_s(v);
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<GoalGatewayServerConfig> GoalGatewayServerConfigFrom(const Config& c) {
  GoalGatewayServerConfig g;
  ALTPILOT_ASSIGN_OR_RETURN(g.server.address,
                            c.GetString("server.address", absl::StrCat("127.0.0.1:", kDefaultGoalGatewayPort)));
  ALTPILOT_ASSIGN_OR_RETURN(g.server.metrics_address, c.GetString("server.metrics_address",
                                                                  absl::StrCat("127.0.0.1:", kDefaultGoalGatewayMetricsPort)));
  g.server.max_message_bytes = 1 << 20;  // requests are sentences and points; answers a few KiB
  g.server.name = "goal gateway";
  int64_t n = 0;
  ALTPILOT_ASSIGN_OR_RETURN(n, c.GetInt("server.workers", g.workers));
  if (n < 1 || n > 64) return absl::InvalidArgumentError("server.workers must be in [1, 64]");
  g.workers = static_cast<int>(n);
  ALTPILOT_ASSIGN_OR_RETURN(g.rest.address, c.GetString("rest.address", absl::StrCat("127.0.0.1:", kDefaultRestPort)));
  ALTPILOT_ASSIGN_OR_RETURN(n, c.GetInt("rest.max_body_bytes", static_cast<int64_t>(g.rest.max_body_bytes)));
  if (n < 1024 || n > (16 << 20)) return absl::InvalidArgumentError("rest.max_body_bytes must be in [1 KiB, 16 MiB]");
  g.rest.max_body_bytes = static_cast<size_t>(n);
  ALTPILOT_ASSIGN_OR_RETURN(g.rest.dashboard_dir, c.GetString("rest.dashboard_dir", ALTPILOT_DEFAULT_DASHBOARD_DIR));
  ALTPILOT_ASSIGN_OR_RETURN(g.rest.tls_cert, c.GetString("rest.tls.cert", g.rest.tls_cert));
  ALTPILOT_ASSIGN_OR_RETURN(g.rest.tls_key, c.GetString("rest.tls.key", g.rest.tls_key));
  ALTPILOT_ASSIGN_OR_RETURN(n, c.GetInt("rest.threads", g.rest.threads));
  if (n < 8 || n > 4096) return absl::InvalidArgumentError("rest.threads must be in [8, 4096]");
  g.rest.threads = static_cast<int>(n);
  ALTPILOT_ASSIGN_OR_RETURN(n, c.GetInt("rest.max_streams", g.rest.max_streams));
  if (n < 1 || n >= g.rest.threads) {
    return absl::InvalidArgumentError("rest.max_streams must be in [1, rest.threads) (each stream holds a thread)");
  }
  g.rest.max_streams = static_cast<int>(n);
  ALTPILOT_ASSIGN_OR_RETURN(n, c.GetInt("rest.max_streams_per_token", g.rest.max_streams_per_token));
  if (n < 1 || n > g.rest.max_streams) {
    return absl::InvalidArgumentError("rest.max_streams_per_token must be in [1, rest.max_streams]");
  }
  g.rest.max_streams_per_token = static_cast<int>(n);

  GatewayOptions& o = g.gateway;
  ALTPILOT_ASSIGN_OR_RETURN(o.map_service, c.GetString("map_service", o.map_service));
  std::vector<std::string> vehicles;
  ALTPILOT_ASSIGN_OR_RETURN(vehicles, c.GetStringList("vehicles", {}));
  if (!vehicles.empty()) {
    o.vehicles.clear();
    for (const std::string& v : vehicles) {
      std::vector<std::string> kv = absl::StrSplit(v, absl::MaxSplits('=', 1));
      if (kv.size() != 2 || kv[0].empty() || !rpc::ParseHostPort(kv[1]).ok()) {
        return absl::InvalidArgumentError(absl::StrCat("vehicles entry '", v, "' must be id=host:port"));
      }
      o.vehicles[kv[0]] = kv[1];
    }
    o.default_vehicle = o.vehicles.begin()->first;
  }
  ALTPILOT_ASSIGN_OR_RETURN(o.default_vehicle, c.GetString("default_vehicle", o.default_vehicle));
  ALTPILOT_ASSIGN_OR_RETURN(o.tokens_file, c.GetString("auth.tokens_file", ""));
  ALTPILOT_ASSIGN_OR_RETURN(o.auth.rate_per_s, c.GetDouble("auth.rate_per_s", o.auth.rate_per_s));
  ALTPILOT_ASSIGN_OR_RETURN(o.auth.burst, c.GetDouble("auth.burst", o.auth.burst));
  if (auto s = auth::ValidateTokenAuthOptions(o.auth); !s.ok()) return s;
  ALTPILOT_ASSIGN_OR_RETURN(o.store_path, c.GetString("goals.store", o.store_path));
  if (auto s = ReadResolver(c, &o.resolver); !s.ok()) return s;
  o.offline.max_text_chars = o.resolver.max_text_chars;
  if (auto s = ReadMission(c, &o.mission); !s.ok()) return s;
  ALTPILOT_ASSIGN_OR_RETURN(n, c.GetInt("deadline_ms", o.deadline.count()));
  if (n < 10 || n > 600000) return absl::InvalidArgumentError("deadline_ms must be in [10, 600000]");
  o.deadline = std::chrono::milliseconds(n);

  std::string url;
  ALTPILOT_ASSIGN_OR_RETURN(url, c.GetString("llm.url", ""));
  if (!url.empty()) {
    LlmOptions l;
    l.base_url = url;
    ALTPILOT_ASSIGN_OR_RETURN(l.model, c.GetString("llm.model", l.model));
    std::string key_env;
    ALTPILOT_ASSIGN_OR_RETURN(key_env, c.GetString("llm.api_key_env", "ALTPILOT_LLM_API_KEY"));
    if (const char* key = std::getenv(key_env.c_str())) l.api_key = key;
    ALTPILOT_ASSIGN_OR_RETURN(n, c.GetInt("llm.deadline_ms", l.deadline.count()));
    l.deadline = std::chrono::milliseconds(n);
    if (auto s = ValidateLlmOptions(l); !s.ok()) return s;
    o.llm = l;
  }
  return g;
}

absl::StatusOr<std::unique_ptr<GoalGatewayServer>> GoalGatewayServer::Start(const GoalGatewayServerConfig& config) {
  std::unique_ptr<GoalGatewayServer> s(new GoalGatewayServer());
  auto gateway = GoalGateway::Create(config.gateway);
  if (!gateway.ok()) return gateway.status();
  s->gateway_ = std::move(*gateway);
  s->service_ = std::make_unique<GoalGrpcService>(s->gateway_.get(), config.workers, 64);
  rpc::ServerOptions named = config.server;
  named.health_names = {v1::GoalService::service_full_name()};
  auto runner = rpc::ServerRunner::Start(named, {s->service_.get()});
  if (!runner.ok()) return runner.status();
  s->runner_ = std::move(*runner);
  if (!config.rest.address.empty()) {
    auto rest = RestServer::Start(config.rest, s->gateway_.get(), &s->runner_->registry());
    if (!rest.ok()) return rest.status();
    s->rest_ = std::move(*rest);
  }
  return s;
}

void GoalGatewayServer::Shutdown() {
  if (rest_) rest_->Shutdown();
  if (runner_) runner_->Shutdown();
}

GoalGatewayServer::~GoalGatewayServer() {
  Shutdown();
  if (runner_) runner_->Wait();
}

}  // namespace altpilot::goal_gateway::server
