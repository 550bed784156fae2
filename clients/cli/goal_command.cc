// `altpilot goal "TEXT" --map FILE`: resolves a rider's request offline (or through an LLM) to a
// landmark of the map, as the goal gateway would, and prints it as JSON (the last line).
#include <iostream>

#include <nlohmann/json.hpp>

#include "clients/cli/commands.h"
#include "clients/cli/flag_parsing.h"
#include "clients/cli/map_catalog.h"
#include "services/goal_gateway/goal_resolver.h"
#include "services/goal_gateway/server/openapi.h"

namespace altpilot::cli {
namespace {

using nlohmann::json;

struct GoalFlags {
  std::string text, map, store, from, encoder = "wordnet";
  std::string llm_url, llm_model = "gpt-4o-mini";
  int llm_deadline_ms = 4000;
  int candidates = 5;
};

json CandidateJson(const goal_gateway::Candidate& c) {
  json j = {{"id", c.landmark.id},        {"tag", c.landmark.tag}, {"lat", c.landmark.position.lat},
            {"lon", c.landmark.position.lon}, {"score", c.score},      {"x", c.xy.x()},
            {"y", c.xy.y()}};
  j["route_m"] = c.route_m < 0 ? json(nullptr) : json(c.route_m);
  j["off_road_m"] = c.off_road_m < 0 ? json(nullptr) : json(c.off_road_m);
  return j;
}

absl::Status Run(const GoalFlags& f) {
  std::optional<goal_gateway::LlmOptions> llm;
  if (!f.llm_url.empty()) {
    goal_gateway::LlmOptions l;
    l.base_url = f.llm_url;
    l.model = f.llm_model;
    l.deadline = std::chrono::milliseconds(f.llm_deadline_ms);
    if (const char* key = std::getenv("ALTPILOT_LLM_API_KEY")) l.api_key = key;
    llm = l;
  }
  goal_gateway::GoalRequest q;
  q.text = f.text;
  if (!f.from.empty()) {
    auto from = ParseLatLon(f.from, "--from");
    if (!from.ok()) return from.status();
    q.from = *from;
  }
  auto m = map::RoadMap::Load(f.map);
  if (!m.ok()) return m.status();
  auto catalog = OpenSearchCatalog(**m, f.store, f.encoder);
  if (!catalog.ok()) return catalog.status();
  auto parser = goal_gateway::GoalTextParser::Create({}, llm);
  if (!parser.ok()) return parser.status();
  goal_gateway::InProcessGoalWorld world(*m, catalog->get());
  goal_gateway::ResolverOptions ro;
  ro.max_candidates = f.candidates;
  auto resolver = goal_gateway::GoalResolver::Create(&world, parser->get(), ro);
  if (!resolver.ok()) return resolver.status();
  auto r = (*resolver)->Resolve(q);
  if (!r.ok()) return r.status();
  json out = {{"request", f.text}, {"description", r->description}, {"backend", r->backend}, {"rule", r->rule},
              {"ambiguous", r->ambiguous}, {"note", r->note}};
  out["landmark"] = r->landmark ? CandidateJson(*r->landmark) : json(nullptr);
  out["candidates"] = json::array();
  for (const auto& c : r->candidates) out["candidates"].push_back(CandidateJson(c));
  out["goal"] = {{"lat", r->goal_latlon.lat},
                 {"lon", r->goal_latlon.lon},
                 {"on_road", {r->goal_on_road.x(), r->goal_on_road.y()}},
                 {"snap_m", r->goal_snap_m}};
  out["dropoff"] = r->dropoff ? json{{"lat", r->dropoff->latlon.lat},
                                     {"lon", r->dropoff->latlon.lon},
                                     {"walk_m", r->dropoff->walk_m},
                                     {"via", r->dropoff->via}}
                              : json(nullptr);
  std::cout << out.dump() << std::endl;
  return absl::OkStatus();
}

}  // namespace

void RegisterGoalCommand(CLI::App& app) {
  auto f = std::make_shared<GoalFlags>();
  auto* cmd = app.add_subcommand(
      "goal", "Resolve a rider's request (\"take me somewhere I can sit\") to a landmark of a map; prints JSON");
  cmd->add_option("text", f->text, "What the rider asked for")->required();
  cmd->add_option("--map", f->map, "OSM file whose landmarks (and roads) are used")->required();
  cmd->add_option("--store", f->store, "Also search this SQLite landmark store (user / fleet landmarks)");
  cmd->add_option("--from", f->from, "LAT,LON of the rider: near-ties go to the nearest by route");
  cmd->add_option("--llm-url", f->llm_url,
                  "OpenAI-compatible base URL (e.g. http://127.0.0.1:8000/v1); key from ALTPILOT_LLM_API_KEY. "
                  "Default: the offline parser");
  cmd->add_option("--llm-model", f->llm_model, "Model name for --llm-url");
  cmd->add_option("--llm-deadline-ms", f->llm_deadline_ms, "Fall back to the offline parser after this")
      ->check(CLI::Range(1, 120000));
  cmd->add_option("--candidates", f->candidates, "How many candidates to print")->check(CLI::Range(1, 50));
  cmd->add_option("--encoder", f->encoder, "Text encoder: wordnet (default) or hashing");
  cmd->callback([f] { Exit(Run(*f)); });

  auto json_out = std::make_shared<bool>(false);
  auto* api = app.add_subcommand(
      "openapi", "Print the goal gateway's REST API as an OpenAPI 3.1 document (YAML; docs/openapi.yaml is this)");
  api->add_flag("--json", *json_out, "JSON instead (as GET /v1/openapi.json serves it)");
  api->callback([json_out] {
    if (*json_out) {
      std::cout << goal_gateway::server::OpenApiDocument().dump(1) << std::endl;
    } else {
      std::cout << goal_gateway::server::OpenApiYaml();
    }
  });
}

}  // namespace altpilot::cli
