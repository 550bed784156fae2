// `altpilot bench goals --map FILE... [--table FILE] [--json]`: a table of riders' requests
// (default: services/goal_gateway/testdata/frozen_requests.tsv) resolved offline on real maps, as
// the gateway would; top-1 / top-3 over the requests the map can answer (one of the right kinds
// is among its landmarks), per request class, the resolve time, and how much of the map's place
// nodes the tag table imports.
#include <algorithm>
#include <chrono>
#include <iomanip>
#include <iostream>

#include <nlohmann/json.hpp>

#include "clients/cli/commands.h"
#include "clients/cli/map_catalog.h"
#include "services/goal_gateway/goal_resolver.h"
#include "services/goal_gateway/request_table.h"

#ifndef ALTPILOT_SOURCE_DIR
#define ALTPILOT_SOURCE_DIR "."
#endif

namespace altpilot::cli {
namespace {

using nlohmann::json;

struct GoalBenchFlags {
  std::vector<std::string> maps;
  std::string table = std::string(ALTPILOT_SOURCE_DIR) + "/services/goal_gateway/testdata/frozen_requests.tsv";
  bool json = false;
  int misses = 10;
};

json CountJson(const goal_gateway::AccuracyCount& c) {
  const auto share = [&](int k) { return c.n > 0 ? static_cast<double>(k) / c.n : 0.0; };
  return {{"n", c.n},           {"top1", share(c.top1)},         {"top3", share(c.top3)},
          {"not_found", c.not_found}, {"ambiguous", c.ambiguous}};
}

// A map's tag values and a table's requests may hold invalid UTF-8: replaced, never a throw.
std::string Dump(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(p * (v.size() - 1) + 0.5))];
}

absl::StatusOr<json> BenchMap(const std::string& path, const std::vector<goal_gateway::TableRequest>& table,
                              int max_misses) {
  auto m = map::RoadMap::Load(path);
  if (!m.ok()) return m.status();
  auto catalog = OpenSearchCatalog(**m, "", "wordnet");
  if (!catalog.ok()) return catalog.status();
  auto parser = goal_gateway::GoalTextParser::Create({}, std::nullopt);
  if (!parser.ok()) return parser.status();
  goal_gateway::InProcessGoalWorld world(*m, catalog->get());
  auto resolver = goal_gateway::GoalResolver::Create(&world, parser->get(), {});
  if (!resolver.ok()) return resolver.status();
  std::set<std::string> present;
  for (const auto& l : (*m)->osm_landmarks()) present.insert(l.tag);

  goal_gateway::AccuracyReport report;
  std::vector<double> ms;
  json misses = json::array();
  int unanswerable = 0;
  for (const auto& r : table) {
    if (std::none_of(r.accepted_tags.begin(), r.accepted_tags.end(), [&](const auto& t) { return present.count(t); })) {
      ++unanswerable;
      continue;
    }
    goal_gateway::GoalRequest q;
    q.text = r.text;
    const auto t0 = std::chrono::steady_clock::now();
    auto resolution = (*resolver)->Resolve(q);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    const auto j = goal_gateway::Judge(r, resolution);
    report.Add(r, j);
    if (!j.top1 && static_cast<int>(misses.size()) < max_misses) {
      misses.push_back({{"request", r.text}, {"class", r.request_class},
                        {"chosen", j.not_found ? json(nullptr) : json(j.chosen_tag)}, {"description", j.description}});
    }
  }
  json by_class = json::object();
  for (const auto& [cls, c] : report.by_class) by_class[cls] = CountJson(c);
  json unmapped = json::array();
  std::vector<std::pair<int64_t, std::string>> gaps;
  const map::MapStats& stats = (*m)->stats();
  for (const auto& [kind, n] : stats.unmapped_place_kinds) gaps.emplace_back(n, kind);
  std::sort(gaps.rbegin(), gaps.rend());
  for (size_t i = 0; i < gaps.size() && i < 15; ++i) unmapped.push_back({{"kind", gaps[i].second}, {"nodes", gaps[i].first}});
  return json{{"map", path},
              {"landmarks", (*m)->osm_landmarks().size()},
              {"answerable", report.all.n},
              {"unanswerable", unanswerable},
              {"all", CountJson(report.all)},
              {"by_class", by_class},
              {"resolve_ms", {{"p50", Percentile(ms, 0.5)}, {"p90", Percentile(ms, 0.9)}, {"max", Percentile(ms, 1.0)}}},
              {"coverage",
               {{"place_nodes", stats.place_nodes},
                {"imported", stats.place_nodes_imported},
                {"share", stats.place_nodes > 0 ? static_cast<double>(stats.place_nodes_imported) / stats.place_nodes
                                                : 0.0},
                {"top_unmapped", unmapped}}},
              {"misses", misses}};
}

absl::Status Run(const GoalBenchFlags& f) {
  auto table = goal_gateway::LoadRequestTable(f.table);
  if (!table.ok()) return table.status();
  json out = {{"table", f.table}, {"requests", table->size()}, {"maps", json::array()}};
  goal_gateway::AccuracyCount total;
  for (const std::string& path : f.maps) {
    auto j = BenchMap(path, *table, f.misses);
    if (!j.ok()) return j.status();
    const json& a = (*j)["all"];
    total.n += a["n"].get<int>();
    total.top1 += static_cast<int>(a["top1"].get<double>() * a["n"].get<int>() + 0.5);
    total.top3 += static_cast<int>(a["top3"].get<double>() * a["n"].get<int>() + 0.5);
    total.not_found += a["not_found"].get<int>();
    total.ambiguous += a["ambiguous"].get<int>();
    if (!f.json) {
      const json& c = (*j)["coverage"];
      std::cout << std::fixed << std::setprecision(1) << path << ": " << (*j)["landmarks"] << " landmarks; "
                << a["n"] << " of " << table->size() << " requests answerable; top-1 " << 100 * a["top1"].get<double>()
                << " %, top-3 " << 100 * a["top3"].get<double>() << " %, not found " << a["not_found"]
                << "; resolve p50 " << std::setprecision(2) << (*j)["resolve_ms"]["p50"].get<double>() << " ms; "
                << "place nodes imported " << c["imported"] << " / " << c["place_nodes"] << "\n";
      for (const auto& m : (*j)["misses"]) std::cout << "  miss: " << Dump(m) << "\n";
    }
    out["maps"].push_back(std::move(*j));
  }
  out["all"] = CountJson(total);
  if (f.json) {
    std::cout << Dump(out) << std::endl;
  } else {
    std::cout << std::fixed << std::setprecision(1) << "all maps: " << total.n << " answerable requests, top-1 "
              << 100.0 * total.top1 / std::max(1, total.n) << " %, top-3 " << 100.0 * total.top3 / std::max(1, total.n)
              << " %\n";
  }
  return absl::OkStatus();
}

}  // namespace

void AddGoalsBench(CLI::App& bench) {
  auto f = std::make_shared<GoalBenchFlags>();
  auto* cmd = bench.add_subcommand(
      "goals", "A table of riders' requests resolved offline on maps: top-1 / top-3 per class, resolve time, "
               "how many of the map's place nodes become landmarks");
  cmd->add_option("--map", f->maps, "OSM file (repeat for several)")->required();
  cmd->add_option("--table", f->table, "Request table (TSV: request, class, key=value;...)");
  cmd->add_option("--misses", f->misses, "Misses listed per map")->check(CLI::Range(0, 1000));
  cmd->add_flag("--json", f->json,
                "One JSON object: maps [{map, answerable, all {n, top1, top3, not_found, ambiguous}, by_class, "
                "resolve_ms, coverage}], all");
  cmd->callback([f] { Exit(Run(*f)); });
}

}  // namespace altpilot::cli
