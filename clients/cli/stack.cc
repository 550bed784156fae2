#include "clients/cli/stack.h"

#include "absl/strings/str_cat.h"
#include "common/rpc/tls.h"

namespace altpilot::cli {
namespace {

void Free(rpc::ServerOptions* o) {
  o->address = "127.0.0.1:0";
  o->metrics_address = "";
}

template <typename Server>
std::string Line(const char* name, const Server& s) {
  std::string line = absl::StrCat(name, ": ", s.address());
  if (s.metrics_port() != 0) absl::StrAppend(&line, " (metrics :", s.metrics_port(), ")");
  return line;
}

}  // namespace

absl::StatusOr<Config> LoadDeploymentConfig(const std::string& path, const std::vector<std::string>& overrides) {
  auto c = Config::Load(path);
  if (!c.ok()) return c.status();
  if (auto s = c->ApplyOverrides(overrides); !s.ok()) return s;
  auto tls = rpc::TlsConfigFrom(*c);
  if (!tls.ok()) return tls.status();
  rpc::SetProcessTls(*tls);
  return c;
}

absl::StatusOr<StackOptions> ConfiguredStack(const Config& config) {
  StackOptions o;
  o.config = config;
  o.free_ports = false;
  auto services = config.GetStringList("services", {});
  if (!services.ok()) return services.status();
  if (!services->empty()) o.services = std::set<std::string>(services->begin(), services->end());
  return o;
}

absl::StatusOr<std::unique_ptr<Stack>> Stack::Start(const StackOptions& options) {
  std::unique_ptr<Stack> s(new Stack());
  s->options_ = options;
  const Config& c = options.config;
  const auto runs = [&options](const char* name) { return options.services.count(name) > 0; };

  auto mc = map::server::MapServerConfigFrom(c.Section("map"));
  if (!mc.ok()) return mc.status();
  if (!options.map_osm.empty()) mc->osm_path = options.map_osm;
  mc->import_landmarks = options.import_landmarks;
  if (!options.store_path.empty()) mc->store_path = options.store_path;
  if (options.free_ports) Free(&mc->server);
  s->map_address_ = mc->server.address;
  if (runs("map")) {
    auto m = map::server::MapServer::Start(*mc);
    if (!m.ok()) return m.status();
    s->map_ = std::move(*m);
    s->map_address_ = s->map_->address();
    s->describe_.push_back(Line("map", *s->map_));
  }

  auto so = sim::server::SimServerOptionsFrom(c.Section("sim"));
  if (!so.ok()) return so.status();
  if (options.free_ports) Free(&*so);
  s->sim_address_ = so->address;
  if (runs("sim")) {
    auto m = sim::server::SimServer::Start(*so);
    if (!m.ok()) return m.status();
    s->sim_ = std::move(*m);
    s->sim_address_ = s->sim_->address();
    s->describe_.push_back(Line("sim", *s->sim_));
  }

  auto pc = perception::server::PerceptionServerConfigFrom(c.Section("perception"));
  if (!pc.ok()) return pc.status();
  if (options.free_ports) Free(&pc->server);
  s->perception_address_ = pc->server.address;
  if (runs("perception")) {
    if (auto st = s->StartPerceptionOn(pc->server.address); !st.ok()) return st;
    s->describe_.push_back(Line("perception", *s->perception_));
  }

  auto lc = localization::server::LocalizationServerConfigFrom(c.Section("localization"));
  if (!lc.ok()) return lc.status();
  if (options.free_ports) Free(&lc->server);
  lc->source.map_service = s->map_address_;
  s->localization_address_ = lc->server.address;
  if (runs("localization")) {
    auto m = localization::server::LocalizationServer::Start(*lc);
    if (!m.ok()) return m.status();
    s->localization_ = std::move(*m);
    s->localization_address_ = s->localization_->address();
    s->describe_.push_back(Line("localization", *s->localization_));
  }

  auto plc = planner::server::PlannerServerConfigFrom(c.Section("planner"));
  if (!plc.ok()) return plc.status();
  if (options.free_ports) Free(&plc->server);
  plc->source.map_service = s->map_address_;
  s->planner_address_ = plc->server.address;
  if (runs("planner")) {
    auto m = planner::server::PlannerServer::Start(*plc);
    if (!m.ok()) return m.status();
    s->planner_ = std::move(*m);
    s->planner_address_ = s->planner_->address();
    s->describe_.push_back(Line("planner", *s->planner_));
  }

  auto pic = pilot::server::PilotServerConfigFrom(c.Section("pilot"));
  if (!pic.ok()) return pic.status();
  if (options.free_ports) Free(&pic->server);
  pic->pilot.sim = s->sim_address_;
  pic->pilot.perception = s->perception_address_;
  pic->pilot.localization = s->localization_address_;
  pic->pilot.planner = s->planner_address_;
  s->pilot_address_ = pic->server.address;
  if (runs("pilot")) {
    auto m = pilot::server::PilotServer::Start(*pic);
    if (!m.ok()) return m.status();
    s->pilot_ = std::move(*m);
    s->pilot_address_ = s->pilot_->address();
    s->describe_.push_back(Line("pilot", *s->pilot_));
  }

  auto gc = goal_gateway::server::GoalGatewayServerConfigFrom(c.Section("goal_gateway"));
  if (!gc.ok()) return gc.status();
  if (options.free_ports) {
    Free(&gc->server);
    gc->rest.address = "127.0.0.1:0";
    gc->gateway.store_path = ":memory:";
  }
  if (!options.goals_store_path.empty()) gc->gateway.store_path = options.goals_store_path;
  gc->gateway.map_service = s->map_address_;
  if (!c.Has("goal_gateway.vehicles")) {
    gc->gateway.vehicles = {{gc->gateway.default_vehicle, s->pilot_address_}};
  }
  s->goal_gateway_address_ = gc->server.address;
  if (runs("goal_gateway")) {
    auto m = goal_gateway::server::GoalGatewayServer::Start(*gc);
    if (!m.ok()) return m.status();
    s->goal_gateway_ = std::move(*m);
    s->goal_gateway_address_ = s->goal_gateway_->address();
    s->rest_url_ = s->goal_gateway_->rest_url();
    s->describe_.push_back(Line("goal_gateway", *s->goal_gateway_));
    if (!s->rest_url_.empty()) s->describe_.push_back("rest: " + s->rest_url_);
    s->dashboard_url_ = s->goal_gateway_->dashboard_url();
    if (!s->dashboard_url_.empty()) s->describe_.push_back("dashboard: " + s->dashboard_url_);
    if (!s->rider_token().empty()) {
      s->describe_.push_back("token rider: " + s->rider_token());
      s->describe_.push_back("token operator: " + s->operator_token());
    }
  }
  return s;
}

absl::Status Stack::StartPerceptionOn(const std::string& address) {
  auto pc = perception::server::PerceptionServerConfigFrom(options_.config.Section("perception"));
  if (!pc.ok()) return pc.status();
  pc->server.address = address;
  if (options_.free_ports) pc->server.metrics_address = "";
  auto m = perception::server::PerceptionServer::Start(*pc);
  if (!m.ok()) return m.status();
  perception_ = std::move(*m);
  perception_address_ = perception_->address();
  return absl::OkStatus();
}

void Stack::StopPerception() { perception_.reset(); }

absl::Status Stack::RestartPerception() {
  if (perception_) return absl::OkStatus();
  return StartPerceptionOn(perception_address_);
}

std::vector<std::string> Stack::Describe() const { return describe_; }

std::string Stack::rider_token() const { return goal_gateway_ ? goal_gateway_->gateway().run_rider_token() : ""; }
std::string Stack::operator_token() const {
  return goal_gateway_ ? goal_gateway_->gateway().run_operator_token() : "";
}

void Stack::Shutdown() {
  // The gateway and the pilot first (they call the others), the map service last (the others
  // mirror it).
  goal_gateway_.reset();
  pilot_.reset();
  planner_.reset();
  localization_.reset();
  perception_.reset();
  sim_.reset();
  map_.reset();
}

Stack::~Stack() { Shutdown(); }

}  // namespace altpilot::cli
