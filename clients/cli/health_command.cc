// `altpilot health`: is a deployment up? The gRPC health (grpc.health.v1) of every service it
// runs, and the REST API's /v1/healthz when the goal gateway serves one. The image's HEALTHCHECK
// runs it with no arguments: `altpilot up` wrote what it serves to $ALTPILOT_SERVING_FILE.
#include <cstdlib>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "clients/cli/commands.h"
#include "clients/cli/serving_file.h"
#include "clients/cli/stack.h"
#include "common/rpc/health_probe.h"
// After the headers above: httplib's macros break Eigen's, which stack.h brings in.
#include <httplib.h>

namespace altpilot::cli {
namespace {

struct HealthFlags {
  std::string config, serving_file;
  std::vector<std::string> overrides;
  double timeout_s = 5;
  bool json = false;
};

struct Check {
  std::string name, address, status, error;
  double ms = 0;
  bool ok() const { return status == "SERVING"; }
};

// The deployment to check: from --config/--set, else from the serving file `up` wrote.
absl::StatusOr<ConfiguredEndpoints> Deployment(const HealthFlags& f) {
  std::string config = f.config;
  std::vector<std::string> overrides = f.overrides;
  std::optional<ServingFile> serving;
  if (config.empty() && overrides.empty()) {
    std::string path = f.serving_file;
    if (path.empty() && std::getenv("ALTPILOT_SERVING_FILE") != nullptr) path = std::getenv("ALTPILOT_SERVING_FILE");
    if (path.empty()) {
      return absl::InvalidArgumentError(
          "which deployment? give --config FILE [--set …] as `altpilot up` was given, or --serving-file "
          "(ALTPILOT_SERVING_FILE) where `altpilot up` wrote what it serves");
    }
    auto read = ReadServingFile(path);
    if (!read.ok()) return read.status();
    serving = std::move(*read);
    config = serving->config;
    overrides = serving->overrides;
  }
  // The deployment's own TLS settings: the checks speak to its servers as its clients do.
  auto c = LoadDeploymentConfig(config, overrides);
  if (!c.ok()) return c.status();
  if (serving) return serving->endpoints;
  auto o = ConfiguredStack(*c);
  if (!o.ok()) return o.status();
  return EndpointsOf(*o);
}

Check CheckService(const ServiceEndpoint& e, std::chrono::milliseconds timeout) {
  Check c{e.name, rpc::LoopbackFor(e.address), "", "", 0};
  const absl::Time start = absl::Now();
  auto status = rpc::CheckLocalHealth(e.address, "", timeout);
  c.ms = absl::ToDoubleMilliseconds(absl::Now() - start);
  if (status.ok()) {
    c.status = rpc::ServingStatusName(*status);
  } else {
    c.status = "UNREACHABLE";
    c.error = std::string(status.status().message());
  }
  return c;
}

// GET <rest_url>healthz on loopback; 200 is SERVING.
Check CheckRest(const std::string& rest_url, std::chrono::milliseconds timeout) {
  const bool https = rest_url.rfind("https://", 0) == 0;
  std::string hostport = rest_url.substr(https ? 8 : 7);
  hostport = hostport.substr(0, hostport.find('/'));
  const std::string target = rpc::LoopbackFor(hostport);
  Check c{"rest", absl::StrCat(https ? "https://" : "http://", target, "/v1/healthz"), "", "", 0};
  httplib::Client client(absl::StrCat(https ? "https://" : "http://", target));
  // The gateway's own certificate may name another host; this only asks whether it answers.
  if (https) client.enable_server_certificate_verification(false);
  const auto seconds = std::chrono::duration_cast<std::chrono::seconds>(timeout).count();
  client.set_connection_timeout(seconds, 0);
  client.set_read_timeout(seconds, 0);
  const absl::Time start = absl::Now();
  auto r = client.Get("/v1/healthz");
  c.ms = absl::ToDoubleMilliseconds(absl::Now() - start);
  if (!r) {
    c.status = "UNREACHABLE";
    c.error = httplib::to_string(r.error());
  } else {
    c.status = r->status == 200 ? "SERVING" : "NOT_SERVING";
    if (r->status != 200) c.error = absl::StrCat("HTTP ", r->status);
  }
  return c;
}

}  // namespace

void RegisterHealthCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "health", "Check a deployment's services: gRPC health of each, and the REST API (exit 0 when all serve)");
  auto f = std::make_shared<HealthFlags>();
  cmd->add_option("--config", f->config, "The deployment's config, as given to `altpilot up`");
  cmd->add_option("--set", f->overrides, "Config override key.path=value (repeatable), as given to `altpilot up`");
  cmd->add_option("--serving-file", f->serving_file,
                  "What a running `altpilot up` serves (default $ALTPILOT_SERVING_FILE; used without --config)");
  cmd->add_option("--timeout", f->timeout_s, "Seconds each check may take (default 5)")->check(CLI::Range(0.1, 300.0));
  cmd->add_flag("--json", f->json, "One JSON object: healthy and a check per service");
  cmd->callback([f] {
    auto deployment = Deployment(*f);
    Exit(deployment.status());
    const auto timeout = std::chrono::milliseconds(static_cast<int64_t>(f->timeout_s * 1000));
    std::vector<Check> checks;
    for (const ServiceEndpoint& e : deployment->services) checks.push_back(CheckService(e, timeout));
    if (!deployment->rest_url.empty()) checks.push_back(CheckRest(deployment->rest_url, timeout));
    bool healthy = !checks.empty();
    for (const Check& c : checks) healthy = healthy && c.ok();
    if (f->json) {
      nlohmann::json out = {{"healthy", healthy}, {"checks", nlohmann::json::array()}};
      for (const Check& c : checks) {
        nlohmann::json j = {{"name", c.name}, {"address", c.address}, {"status", c.status}, {"ms", c.ms}};
        if (!c.error.empty()) j["error"] = c.error;
        out["checks"].push_back(std::move(j));
      }
      std::cout << out.dump(2) << "\n";
    } else {
      for (const Check& c : checks) {
        std::cout << c.name << " " << c.address << " " << c.status << (c.error.empty() ? "" : " (" + c.error + ")")
                  << "\n";
      }
      if (checks.empty()) std::cout << "the deployment runs no service here\n";
    }
    if (!healthy) throw CLI::RuntimeError(1);
  });
}

}  // namespace altpilot::cli
