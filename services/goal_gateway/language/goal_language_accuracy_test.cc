// How often a rider's request finds the right landmark offline: OfflineGoalParser -> description
// -> LandmarkCatalog::Search (WordNet encoder) over the landmarks of an OSM fixture with one node
// per kind, distractors included. Prints each table; asserts floors on the accuracies.
#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "services/goal_gateway/language/offline_goal_parser.h"
#include "services/goal_gateway/language/testing/accuracy_tables.h"
#include "services/map/landmark_catalog.h"
#include "services/map/road_map.h"
#include "services/map/testing/osm_fixtures.h"
#include "services/map/testing/search_catalog.h"

namespace altpilot::goal_gateway {
namespace {

using map::testing::Tags;
using testing::FixtureKinds;
using testing::HeldOutTable;
using testing::MainTable;
using testing::NothingRequests;
using testing::OtherWordsTable;
using testing::Request;

class GoalLanguageAccuracy : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    map::testing::OsmFixture f;
    f.Road(0, 0, 1200, 0, {{"highway", "residential"}, {"name", "Main Street"}});
    double east = 10;
    for (const Tags& tags : FixtureKinds()) {
      f.Node(east, 12, tags);
      east += 18;
    }
    const std::string path = map::testing::TempPath("goal_language_accuracy.osm");
    ASSERT_TRUE(f.Write(path).ok());
    auto road_map = map::RoadMap::Load(path);
    std::remove(path.c_str());
    ASSERT_TRUE(road_map.ok()) << road_map.status();
    std::vector<map::Landmark> landmarks = (*road_map)->osm_landmarks();
    for (map::Landmark& l : landmarks) l.id = l.osm_ref;
    auto catalog = map::testing::InMemoryCatalog(landmarks);
    ASSERT_TRUE(catalog.ok()) << catalog.status();
    catalog_ = std::move(*catalog).release();
    auto parser = OfflineGoalParser::Create();
    ASSERT_TRUE(parser.ok()) << parser.status();
    parser_ = std::move(*parser).release();
  }
  static void TearDownTestSuite() {
    delete catalog_;
    delete parser_;
  }

  struct Outcome {
    ParsedGoal goal;
    std::string top_tag;
    float score = 0.0f;
  };

  // The top-1 tag when the raw request is searched, without the parser (the baseline).
  static std::string RawTopTag(const std::string& text) {
    auto results = catalog_->Search(text, 1);
    return results.ok() && !results->empty() ? (*results)[0].landmark.tag : "";
  }

  static Outcome Run(const std::string& text) {
    Outcome o;
    auto goal = parser_->Parse(text);
    EXPECT_TRUE(goal.ok()) << text << ": " << goal.status();
    if (!goal.ok()) return o;
    o.goal = *goal;
    auto results = catalog_->Search(goal->description, 1);
    EXPECT_TRUE(results.ok()) << results.status();
    if (results.ok() && !results->empty()) {
      o.top_tag = (*results)[0].landmark.tag;
      o.score = (*results)[0].score;
    }
    return o;
  }

  struct TableResult {
    double accuracy = 0.0;
    double raw_accuracy = 0.0;  // searching the request itself
    float min_hit_score = 1.0f;
    std::vector<std::string> misses;
  };

  static TableResult RunTable(const std::string& name, const std::vector<Request>& table) {
    TableResult r;
    int hits = 0, raw_hits = 0;
    std::printf("\n%s (%zu requests)\n%-40s %-22s %-20s %-22s %6s %-5s %s\n", name.c_str(), table.size(),
                "request", "description", "rule", "top-1 tag", "score", "", "raw request's top-1");
    for (const Request& req : table) {
      const Outcome o = Run(req.text);
      const bool hit = req.accept.count(o.top_tag) > 0;
      const std::string raw = RawTopTag(req.text);
      hits += hit;
      raw_hits += req.accept.count(raw) > 0;
      if (hit) r.min_hit_score = std::min(r.min_hit_score, o.score);
      if (!hit) {
        r.misses.push_back(absl::StrFormat("\"%s\" -> \"%s\" (%s) -> %s, wanted %s", req.text,
                                           o.goal.description, o.goal.rule, o.top_tag,
                                           absl::StrJoin(req.accept, " / ")));
      }
      std::printf("%-40s %-22s %-20s %-22s %6.3f %-5s %s\n", req.text.c_str(), o.goal.description.c_str(),
                  o.goal.rule.c_str(), o.top_tag.c_str(), o.score, hit ? "hit" : "MISS", raw.c_str());
    }
    r.accuracy = table.empty() ? 0.0 : static_cast<double>(hits) / table.size();
    r.raw_accuracy = table.empty() ? 0.0 : static_cast<double>(raw_hits) / table.size();
    std::printf("%s accuracy: %d/%zu = %.3f (raw request searched: %d/%zu = %.3f), min top-1 score over "
                "hits %.3f\n",
                name.c_str(), hits, table.size(), r.accuracy, raw_hits, table.size(), r.raw_accuracy,
                r.min_hit_score);
    for (const std::string& m : r.misses) std::printf("  miss: %s\n", m.c_str());
    return r;
  }

  static map::LandmarkCatalog* catalog_;
  static OfflineGoalParser* parser_;
};

map::LandmarkCatalog* GoalLanguageAccuracy::catalog_ = nullptr;
OfflineGoalParser* GoalLanguageAccuracy::parser_ = nullptr;

TEST_F(GoalLanguageAccuracy, FixtureHasOneLandmarkPerKind) {
  EXPECT_EQ(catalog_->size(), FixtureKinds().size());
}

TEST_F(GoalLanguageAccuracy, MainTable) {
  ASSERT_GE(MainTable().size(), 45u);
  const TableResult r = RunTable("main table", MainTable());
  EXPECT_GE(r.accuracy, 0.9);
  EXPECT_GT(r.accuracy, r.raw_accuracy);
}

TEST_F(GoalLanguageAccuracy, HeldOutTable) {
  ASSERT_GE(HeldOutTable().size(), 15u);
  const TableResult r = RunTable("held-out table", HeldOutTable());
  EXPECT_GE(r.accuracy, 0.6);
  EXPECT_GT(r.accuracy, r.raw_accuracy);
}

// The top score of requests that name nothing, against the lowest score of a correct hit: the
// room for a no-match threshold.
TEST_F(GoalLanguageAccuracy, NothingRequestsScoreBelowHits) {
  float max_nothing = -1.0f;
  std::printf("\nrequests that name nothing\n");
  for (const std::string& text : NothingRequests()) {
    const Outcome o = Run(text);
    std::printf("%-40s %-22s %-20s %-22s %6.3f\n", text.c_str(), o.goal.description.c_str(),
                o.goal.rule.c_str(), o.top_tag.c_str(), o.score);
    max_nothing = std::max(max_nothing, o.score);
  }
  float min_table_hit = 1.0f;
  for (const auto* table : {&MainTable(), &HeldOutTable()}) {
    for (const Request& req : *table) {
      const Outcome o = Run(req.text);
      if (req.accept.count(o.top_tag)) min_table_hit = std::min(min_table_hit, o.score);
    }
  }
  const TableResult other = RunTable("places in other words", OtherWordsTable());
  std::printf("\nmax top-1 score over nothing-requests %.3f; min top-1 score over correct hits: "
              "main + held-out tables %.3f, places in other words %.3f\n",
              max_nothing, min_table_hit, other.min_hit_score);
  EXPECT_LT(max_nothing, min_table_hit);
}

}  // namespace
}  // namespace altpilot::goal_gateway
