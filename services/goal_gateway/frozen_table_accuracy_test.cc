// The frozen table of riders' requests (testdata/frozen_requests.tsv: written apart from the
// parser's lexicon, never edited to fit it) through the whole resolver — the offline parser,
// the WordNet search, the drop-off rule, the ambiguity check — over an OSM fixture with one node
// of every kind the table names, the kinds of the "offroad" requests 120 m from the road. Prints
// every row and top-1 / top-3 per class; fails only when an accuracy drops below its frozen floor.
#include <cstdio>
#include <memory>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "absl/strings/str_join.h"
#include "services/goal_gateway/goal_resolver.h"
#include "services/goal_gateway/goal_text_parser.h"
#include "services/goal_gateway/request_table.h"
#include "services/map/osm_tag_mapping.h"
#include "services/map/road_map.h"
#include "services/map/testing/osm_fixtures.h"
#include "services/map/testing/search_catalog.h"

namespace altpilot::goal_gateway {
namespace {

// Measured at the commit that froze them; a change that lowers either fails.
constexpr double kTop1Floor = 0.96;
constexpr double kTop3Floor = 0.97;

TEST(FrozenRequestTable, AccuracyThroughTheResolver) {
  auto table = LoadRequestTable(std::string(ALTPILOT_SOURCE_DIR) + "/services/goal_gateway/testdata/frozen_requests.tsv");
  ASSERT_TRUE(table.ok()) << table.status();
  ASSERT_GE(table->size(), 120u);

  // One node per landmark tag the table's kinds import as; off the road for "offroad" requests.
  std::set<std::string> off_road_tags, placed;
  for (const TableRequest& r : *table) {
    if (r.request_class == "offroad") off_road_tags.insert(r.accepted_tags.begin(), r.accepted_tags.end());
  }
  map::testing::OsmFixture f;
  double east = 10;
  int on_road = 0;
  for (const TableRequest& r : *table) {
    for (const auto& [key, value] : r.kinds) {
      const map::OsmTag tag{key, value};
      const auto t = map::LandmarkTagForOsm({&tag, 1});
      if (!t || !placed.insert(*t).second) continue;
      const bool off = off_road_tags.count(*t) > 0;
      f.Node(east, off ? 120 : (on_road++ % 2 ? 12 : -12), {{key, value}});
      east += 15;
    }
  }
  f.Road(0, 0, east + 10, 0, {{"highway", "residential"}, {"name", "Main Street"}});
  const std::string path = map::testing::TempPath("frozen_table.osm");
  ASSERT_TRUE(f.Write(path).ok());
  auto road_map = map::RoadMap::Load(path);
  std::remove(path.c_str());
  ASSERT_TRUE(road_map.ok()) << road_map.status();
  auto catalog = map::testing::InMemoryCatalog((*road_map)->osm_landmarks());
  ASSERT_TRUE(catalog.ok()) << catalog.status();
  auto parser = GoalTextParser::Create({}, std::nullopt);
  ASSERT_TRUE(parser.ok()) << parser.status();
  InProcessGoalWorld world(*road_map, catalog->get());
  auto resolver = GoalResolver::Create(&world, parser->get(), {});
  ASSERT_TRUE(resolver.ok()) << resolver.status();

  std::printf("%zu landmark kinds (%zu off the road)\n%-52s %-10s %-22s %-24s %-5s %s\n", placed.size(),
              off_road_tags.size(), "request", "class", "description", "chosen", "", "right");
  AccuracyReport report;
  std::vector<std::string> unmapped;
  for (const TableRequest& r : *table) {
    GoalRequest q;
    q.text = r.text;
    const Judgement j = Judge(r, (*resolver)->Resolve(q));
    report.Add(r, j);
    for (const auto& k : r.unmapped_kinds) unmapped.push_back(k);
    std::printf("%-52s %-10s %-22s %-24s %-5s %s%s\n", r.text.substr(0, 52).c_str(), r.request_class.c_str(),
                j.description.substr(0, 22).c_str(), (j.not_found ? "NOT_FOUND" : j.chosen_tag).c_str(),
                j.top1 ? "ok" : (j.top3 ? "top3" : "MISS"),
                absl::StrJoin(r.accepted_tags, " / ").c_str(), j.ambiguous ? " (ambiguous)" : "");
    if (!j.rule.empty()) std::printf("    rule: %s\n", j.rule.substr(0, 160).c_str());
    if (!j.error.empty()) std::printf("    %s\n", j.error.substr(0, 160).c_str());
  }
  std::printf("\n%-12s %4s %14s %14s %9s %9s\n", "class", "n", "top-1", "top-3", "not found", "ambiguous");
  for (const auto& [cls, c] : report.by_class) {
    std::printf("%-12s %4d %6d (%3.0f %%) %6d (%3.0f %%) %9d %9d\n", cls.c_str(), c.n, c.top1, 100.0 * c.top1 / c.n,
                c.top3, 100.0 * c.top3 / c.n, c.not_found, c.ambiguous);
  }
  const AccuracyCount& a = report.all;
  const double top1 = static_cast<double>(a.top1) / a.n, top3 = static_cast<double>(a.top3) / a.n;
  std::printf("%-12s %4d %6d (%3.0f %%) %6d (%3.0f %%) %9d %9d\n", "all", a.n, a.top1, 100 * top1, a.top3, 100 * top3,
              a.not_found, a.ambiguous);
  std::printf("kinds the import has no tag for (%zu): %s\n", unmapped.size(), absl::StrJoin(unmapped, ", ").c_str());
  // Requests that name no place stay NOT_FOUND, the fallback word groups included.
  for (const char* nothing : {"take me to the moon", "I want a unicorn", "asdfgh", "the meaning of life",
                              "I want to fly to Mars", "a purple elephant", "xyzzy", "hello there"}) {
    GoalRequest q;
    q.text = nothing;
    auto r = (*resolver)->Resolve(q);
    EXPECT_TRUE(absl::IsNotFound(r.status()) || absl::IsInvalidArgument(r.status()))
        << nothing << " -> " << (r.ok() && r->landmark ? r->landmark->landmark.tag : r.status().ToString());
  }
  EXPECT_GE(top1, kTop1Floor);
  EXPECT_GE(top3, kTop3Floor);
}

}  // namespace
}  // namespace altpilot::goal_gateway
