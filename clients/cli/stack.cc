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

absl::StatusOr<std::unique_ptr<Stack>> Stack::Configure(const StackOptions& options) {
  std::unique_ptr<Stack> s(new Stack());
  s->options_ = options;
  const Config& c = options.config;

  auto mc = map::server::MapServerConfigFrom(c.Section("map"));
  if (!mc.ok()) return mc.status();
  s->map_config_ = std::move(*mc);
  if (!options.map_osm.empty()) s->map_config_.osm_path = options.map_osm;
  s->map_config_.import_landmarks = options.import_landmarks;
  if (!options.store_path.empty()) s->map_config_.store_path = options.store_path;
  auto so = sim::server::SimServerOptionsFrom(c.Section("sim"));
  if (!so.ok()) return so.status();
  s->sim_config_ = std::move(*so);
  auto pc = perception::server::PerceptionServerConfigFrom(c.Section("perception"));
  if (!pc.ok()) return pc.status();
  s->perception_config_ = std::move(*pc);
  auto lc = localization::server::LocalizationServerConfigFrom(c.Section("localization"));
  if (!lc.ok()) return lc.status();
  s->localization_config_ = std::move(*lc);
  auto plc = planner::server::PlannerServerConfigFrom(c.Section("planner"));
  if (!plc.ok()) return plc.status();
  s->planner_config_ = std::move(*plc);
  auto pic = pilot::server::PilotServerConfigFrom(c.Section("pilot"));
  if (!pic.ok()) return pic.status();
  s->pilot_config_ = std::move(*pic);
  auto gc = goal_gateway::server::GoalGatewayServerConfigFrom(c.Section("goal_gateway"));
  if (!gc.ok()) return gc.status();
  s->gateway_config_ = std::move(*gc);
  if (options.free_ports) {
    for (rpc::ServerOptions* o : {&s->map_config_.server, &s->sim_config_, &s->perception_config_.server,
                                  &s->localization_config_.server, &s->planner_config_.server,
                                  &s->pilot_config_.server, &s->gateway_config_.server}) {
      Free(o);
    }
    s->gateway_config_.rest.address = "127.0.0.1:0";
    s->gateway_config_.gateway.store_path = ":memory:";
  }
  if (!options.goals_store_path.empty()) s->gateway_config_.gateway.store_path = options.goals_store_path;
  return s;
}

namespace {

constexpr const char* kStartOrder[] = {"map", "sim", "perception", "localization", "planner", "pilot", "goal_gateway"};

}  // namespace

absl::StatusOr<ConfiguredEndpoints> EndpointsOf(const StackOptions& options) {
  auto configured = Stack::Configure(options);
  if (!configured.ok()) return configured.status();
  const Stack& s = **configured;
  ConfiguredEndpoints out;
  for (const char* name : kStartOrder) {
    if (options.services.count(name) == 0) continue;
    const std::string service = name;
    const std::string address = s.ConfiguredAddress(service);
    out.services.push_back({service, address});
    if (service == "goal_gateway" && !s.gateway_config_.rest.address.empty()) {
      const bool https = !s.gateway_config_.rest.tls_cert.empty();
      out.rest_url = absl::StrCat(https ? "https://" : "http://", s.gateway_config_.rest.address, "/v1/");
    }
  }
  return out;
}

absl::StatusOr<std::unique_ptr<Stack>> Stack::Start(const StackOptions& options) {
  auto configured = Configure(options);
  if (!configured.ok()) return configured.status();
  std::unique_ptr<Stack> s = std::move(*configured);
  const Config& c = options.config;

  // In dependency order: each service learns the addresses of those it calls (the ports they got).
  for (const char* name : kStartOrder) {
    const std::string service = name;
    if (service == "localization") s->localization_config_.source.map_service = s->map_config_.server.address;
    if (service == "planner") s->planner_config_.source.map_service = s->map_config_.server.address;
    if (service == "pilot") {
      pilot::server::PilotConfig& p = s->pilot_config_.pilot;
      p.sim = s->sim_config_.address;
      p.perception = s->perception_config_.server.address;
      p.localization = s->localization_config_.server.address;
      p.planner = s->planner_config_.server.address;
      // pilot.audit.map: auto — the landmark audit's evidence goes to this stack's map service.
      if (s->pilot_config_.evidence.map_address == "auto") {
        s->pilot_config_.evidence.map_address = s->map_config_.server.address;
      }
    }
    if (service == "goal_gateway") {
      s->gateway_config_.gateway.map_service = s->map_config_.server.address;
      if (!c.Has("goal_gateway.vehicles")) {
        s->gateway_config_.gateway.vehicles = {
            {s->gateway_config_.gateway.default_vehicle, s->pilot_config_.server.address}};
      }
    }
    if (options.services.count(service) > 0) {
      if (auto st = s->Launch(service); !st.ok()) return st;
      s->describe_.push_back(s->DescribeService(service));
    }
  }
  s->map_address_ = s->map_config_.server.address;
  s->sim_address_ = s->sim_config_.address;
  s->perception_address_ = s->perception_config_.server.address;
  s->localization_address_ = s->localization_config_.server.address;
  s->planner_address_ = s->planner_config_.server.address;
  s->pilot_address_ = s->pilot_config_.server.address;
  s->goal_gateway_address_ = s->gateway_config_.server.address;
  if (s->goal_gateway_) {
    s->rest_url_ = s->goal_gateway_->rest_url();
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

namespace {

// "host:port" with the port replaced.
std::string WithPort(const std::string& address, int port) {
  return absl::StrCat(address.substr(0, address.rfind(':')), ":", port);
}

// Starts a server and pins its options to the ports it got (port 0 resolved), so a restart binds
// the same ones and its callers find it again.
template <typename Server, typename ConfigT>
absl::Status StartInto(const ConfigT& config, rpc::ServerOptions* options, std::unique_ptr<Server>* out) {
  auto m = Server::Start(config);
  if (!m.ok()) return m.status();
  *out = std::move(*m);
  options->address = (*out)->address();
  if (!options->metrics_address.empty() && (*out)->metrics_port() != 0) {
    options->metrics_address = WithPort(options->metrics_address, (*out)->metrics_port());
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status Stack::Launch(const std::string& service) {
  if (service == "map") return StartInto(map_config_, &map_config_.server, &map_);
  if (service == "sim") return StartInto(sim_config_, &sim_config_, &sim_);
  if (service == "perception") return StartInto(perception_config_, &perception_config_.server, &perception_);
  if (service == "localization") {
    return StartInto(localization_config_, &localization_config_.server, &localization_);
  }
  if (service == "planner") return StartInto(planner_config_, &planner_config_.server, &planner_);
  if (service == "pilot") return StartInto(pilot_config_, &pilot_config_.server, &pilot_);
  if (service == "goal_gateway") {
    auto st = StartInto(gateway_config_, &gateway_config_.server, &goal_gateway_);
    if (st.ok() && goal_gateway_->rest_port() != 0) {
      gateway_config_.rest.address = WithPort(gateway_config_.rest.address, goal_gateway_->rest_port());
    }
    return st;
  }
  return absl::InvalidArgumentError(absl::StrCat("unknown service '", service, "'"));
}

const std::string& Stack::ConfiguredAddress(const std::string& service) const {
  if (service == "map") return map_config_.server.address;
  if (service == "sim") return sim_config_.address;
  if (service == "perception") return perception_config_.server.address;
  if (service == "localization") return localization_config_.server.address;
  if (service == "planner") return planner_config_.server.address;
  if (service == "pilot") return pilot_config_.server.address;
  return gateway_config_.server.address;
}

std::string Stack::DescribeService(const std::string& service) const {
  if (service == "map") return Line("map", *map_);
  if (service == "sim") return Line("sim", *sim_);
  if (service == "perception") return Line("perception", *perception_);
  if (service == "localization") return Line("localization", *localization_);
  if (service == "planner") return Line("planner", *planner_);
  if (service == "pilot") return Line("pilot", *pilot_);
  return Line("goal_gateway", *goal_gateway_);
}

bool Stack::Running(const std::string& service) const {
  if (service == "map") return map_ != nullptr;
  if (service == "sim") return sim_ != nullptr;
  if (service == "perception") return perception_ != nullptr;
  if (service == "localization") return localization_ != nullptr;
  if (service == "planner") return planner_ != nullptr;
  if (service == "pilot") return pilot_ != nullptr;
  return goal_gateway_ != nullptr;
}

absl::Status Stack::Stop(const std::string& service) {
  if (options_.services.count(service) == 0) {
    return absl::InvalidArgumentError(absl::StrCat("service '", service, "' does not run in this stack"));
  }
  if (service == "map") map_.reset();
  if (service == "sim") sim_.reset();
  if (service == "perception") perception_.reset();
  if (service == "localization") localization_.reset();
  if (service == "planner") planner_.reset();
  if (service == "pilot") pilot_.reset();
  if (service == "goal_gateway") goal_gateway_.reset();
  return absl::OkStatus();
}

absl::Status Stack::Restart(const std::string& service) {
  if (options_.services.count(service) == 0) {
    return absl::InvalidArgumentError(absl::StrCat("service '", service, "' does not run in this stack"));
  }
  if (Running(service)) return absl::OkStatus();
  return Launch(service);
}

std::vector<std::string> Stack::Describe() const { return describe_; }

std::vector<ServiceEndpoint> Stack::Serving() const {
  std::vector<ServiceEndpoint> out;
  for (const char* name : kStartOrder) {
    const std::string service = name;
    if (options_.services.count(service) == 0 || !Running(service)) continue;
    out.push_back({service, ConfiguredAddress(service)});
  }
  return out;
}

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
