#include "services/goal_gateway/goal_resolver.h"

#include <cmath>

#include <gtest/gtest.h>

#include "services/map/testing/osm_fixtures.h"
#include "services/map/testing/search_catalog.h"

namespace altpilot::goal_gateway {
namespace {

using map::testing::OsmFixture;

// A road map from a fixture, and landmark search answers set by each test (the ranking logic is
// what is tested here; the search itself is the map service's, tested there).
class FakeWorld final : public GoalWorld {
 public:
  explicit FakeWorld(std::shared_ptr<const map::RoadMap> m) : map_(std::move(m)) {}
  absl::StatusOr<std::shared_ptr<const map::RoadMap>> Map() override { return map_; }
  absl::StatusOr<std::vector<map::ScoredLandmark>> Search(std::string_view description, int) override {
    last_query = std::string(description);
    return hits;
  }
  absl::StatusOr<float> KindSimilarity(std::string_view a, std::string_view b, int) override {
    if (a == b) return 1.0f;
    for (const auto& [pair, sim] : kind_similarity) {
      if ((pair.first == a && pair.second == b) || (pair.first == b && pair.second == a)) return sim;
    }
    return 0.0f;
  }
  absl::StatusOr<map::Landmark> Get(const std::string& id) override {
    for (const auto& h : hits) {
      if (h.landmark.id == id) return h.landmark;
    }
    return absl::NotFoundError("unknown landmark " + id);
  }
  // A landmark `east`, `north` meters from the fixture's base point.
  void Add(const std::string& id, const std::string& tag, double east, double north, float score) {
    map::Landmark l;
    l.id = id;
    l.tag = tag;
    l.position = At(east, north);
    hits.push_back({l, score});
  }
  // As the fixture places its nodes (equirectangular from the base point).
  geo::LatLon At(double east, double north) const {
    return {base.lat + north / 111320.0, base.lon + east / (111320.0 * std::cos(base.lat * M_PI / 180.0))};
  }

  std::vector<map::ScoredLandmark> hits;
  std::vector<std::pair<std::pair<std::string, std::string>, float>> kind_similarity;
  std::string last_query;
  geo::LatLon base{48.2, 16.37};

 private:
  std::shared_ptr<const map::RoadMap> map_;
};

class ResolverTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // An L of two-way streets: (0,0)-(400,0) and (400,0)-(400,300).
    // Roads() makes new nodes per road: a short way joins them at the corner.
    const std::string path = map::testing::TempPath("resolver.osm");
    OsmFixture joined;
    auto a = joined.Road(0, 0, 400, 0, {{"highway", "residential"}});
    auto b = joined.Road(400, 20, 400, 300, {{"highway", "residential"}});
    joined.Way({a.back(), b.front()}, {{"highway", "residential"}});
    // South of the street, a park: its footway leaves the street at (300, 0) and runs to (110, -150).
    joined.Way({a[15], joined.Node(300, -150), joined.Node(110, -150)}, {{"highway", "footway"}});
    ASSERT_TRUE(joined.Write(path).ok());
    auto m = map::RoadMap::Load(path);
    ASSERT_TRUE(m.ok()) << m.status();
    world_ = std::make_unique<FakeWorld>(*m);
    world_->base = geo::LatLon{joined.base_lat(), joined.base_lon()};
    auto parser = GoalTextParser::Create({}, std::nullopt);
    ASSERT_TRUE(parser.ok()) << parser.status();
    parser_ = std::move(*parser);
    auto r = GoalResolver::Create(world_.get(), parser_.get(), {});
    ASSERT_TRUE(r.ok()) << r.status();
    resolver_ = std::move(*r);
  }
  GoalRequest Text(const std::string& t) {
    GoalRequest q;
    q.text = t;
    return q;
  }

  std::unique_ptr<FakeWorld> world_;
  std::unique_ptr<GoalTextParser> parser_;
  std::unique_ptr<GoalResolver> resolver_;
};

TEST_F(ResolverTest, NearTiesGoToTheNearestByRoute) {
  world_->Add("far", "bench", 400, 280, 0.90f);   // ~680 m of road from the rider
  world_->Add("near", "bench", 60, 4, 0.895f);    // ~40 m
  world_->Add("atm", "atm", 200, 4, 0.30f);
  GoalRequest q = Text("take me somewhere I can sit");
  q.from = world_->At(20, 0);
  auto r = resolver_->Resolve(q);
  ASSERT_TRUE(r.ok()) << r.status();
  ASSERT_TRUE(r->landmark);
  EXPECT_EQ(r->landmark->landmark.id, "near");
  EXPECT_NEAR(r->landmark->route_m, 40, 5);
  EXPECT_FALSE(r->ambiguous);
  ASSERT_GE(r->candidates.size(), 3u);
  EXPECT_EQ(r->candidates[0].landmark.id, "near");
  // One of each kind first: the atm is offered before the second bench.
  EXPECT_EQ(r->candidates[1].landmark.id, "atm");
  EXPECT_NEAR(r->goal_on_road.x(), r->landmark->xy.x(), 1.0);  // the road point beside the bench
  EXPECT_LT(r->goal_snap_m, 5);
  EXPECT_EQ(r->backend, "offline");
  EXPECT_FALSE(world_->last_query.empty());
}

TEST_F(ResolverTest, WithoutARiderPositionTheBestScoreWins) {
  world_->Add("far", "bench", 400, 280, 0.90f);
  world_->Add("near", "bench", 60, 4, 0.895f);
  auto r = resolver_->Resolve(Text("bench"));
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(r->landmark->landmark.id, "far");
  EXPECT_LT(r->landmark->route_m, 0);
}

TEST_F(ResolverTest, TwoKindsTooCloseToCallAreAmbiguous) {
  world_->Add("b", "bench", 60, 4, 0.62f);
  world_->Add("p", "picnic table", 100, 4, 0.60f);
  auto r = resolver_->Resolve(Text("somewhere to sit"));
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_TRUE(r->ambiguous);
  EXPECT_NE(r->note.find("picnic table"), std::string::npos) << r->note;
  ASSERT_EQ(r->candidates.size(), 2u);

  world_->hits.clear();
  world_->Add("b", "bench", 60, 4, 0.62f);
  world_->Add("p", "picnic table", 100, 4, 0.40f);
  r = resolver_->Resolve(Text("somewhere to sit"));
  ASSERT_TRUE(r.ok());
  EXPECT_FALSE(r->ambiguous);
}

TEST_F(ResolverTest, TwoNamesOfOneKindOfPlaceAreNoChoice) {
  world_->Add("a", "atm", 60, 4, 0.90f);
  world_->Add("c", "cash machine", 100, 4, 0.89f);
  world_->Add("r", "restaurant", 200, 4, 0.87f);
  world_->kind_similarity = {{{"atm", "cash machine"}, 0.97f}, {{"atm", "restaurant"}, 0.15f}};
  auto r = resolver_->Resolve(Text("I need cash"));
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_TRUE(r->ambiguous) << "past the synonym, the restaurant is within the margin: " << r->note;
  EXPECT_NE(r->note.find("'restaurant'"), std::string::npos) << r->note;
  world_->hits.pop_back();  // without the restaurant: the two names are one kind
  r = resolver_->Resolve(Text("I need cash"));
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_FALSE(r->ambiguous) << r->note;
  EXPECT_NE(r->note.find("same kind of place"), std::string::npos) << r->note;
  world_->kind_similarity.clear();  // not known to mean the same: a choice for the rider
  EXPECT_TRUE(resolver_->Resolve(Text("I need cash"))->ambiguous);
}

TEST_F(ResolverTest, NothingMatchingIsNotFoundWithTheClosest) {
  world_->Add("t", "tree", 60, 4, 0.12f);
  world_->Add("l", "street lamp", 80, 4, 0.10f);
  auto r = resolver_->Resolve(Text("take me to the moon"));
  ASSERT_EQ(r.status().code(), absl::StatusCode::kNotFound);
  EXPECT_NE(r.status().message().find("no landmark matches"), std::string::npos);
  EXPECT_NE(r.status().message().find("'tree' (0.12)"), std::string::npos) << r.status();
  world_->hits.clear();
  EXPECT_EQ(resolver_->Resolve(Text("bench")).status().code(), absl::StatusCode::kNotFound);
}

TEST_F(ResolverTest, ANearTieBesideARoadBeatsOneFarFromIt) {
  world_->Add("in-a-field", "bench", 200, 150, 0.95f);  // 150 m from the nearest road
  world_->Add("roadside", "bench", 60, 4, 0.93f);
  auto r = resolver_->Resolve(Text("bench"));
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(r->landmark->landmark.id, "roadside");
  EXPECT_NEAR(r->landmark->off_road_m, 4, 1);
  ASSERT_TRUE(r->dropoff);
  EXPECT_NEAR(r->dropoff->walk_m, 4, 1);
}

TEST_F(ResolverTest, APlaceInAParkIsDroppedOffWhereItsFootwayMeetsTheRoad) {
  world_->Add("statue", "statue", 100, -150, 0.95f);  // 150 m from the street in a straight line
  auto r = resolver_->Resolve(Text("the statue"));
  ASSERT_TRUE(r.ok()) << r.status();
  ASSERT_TRUE(r->dropoff);
  EXPECT_EQ(r->dropoff->via, "footway");
  // Onto the footway's end 10 m away, 190 m along it, 150 m to the street.
  EXPECT_NEAR(r->dropoff->walk_m, 10 + 190 + 150, 8);
  const Eigen::Vector2d gate = r->map->projection().ToMap(world_->At(300, 0));
  EXPECT_NEAR((r->dropoff->xy - gate).norm(), 0, 6);
  EXPECT_NEAR((r->goal_xy - r->dropoff->xy).norm(), 0, 1e-9) << "the car goes to the drop-off";
  EXPECT_NEAR(r->goal_latlon.lat, world_->At(100, -150).lat, 1e-7) << "the goal is the place";
  EXPECT_NE(r->note.find("footway"), std::string::npos) << r->note;
}

TEST_F(ResolverTest, APlaceOffTheRoadIsDroppedOffAtTheNearestRoadPointNotSwappedForAnotherKind) {
  world_->Add("memorial", "memorial", 200, 120, 0.90f);  // in a park, 120 m from the road
  world_->Add("pub", "pub", 100, 4, 0.26f);              // beside the road, barely a match
  auto r = resolver_->Resolve(Text("the war memorial"));
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(r->landmark->landmark.id, "memorial");
  EXPECT_NEAR(r->landmark->off_road_m, 120, 2);
  ASSERT_TRUE(r->dropoff);
  EXPECT_NEAR(r->dropoff->walk_m, 120, 2);
  EXPECT_EQ(r->dropoff->via, "straight line");  // no footway near it
  EXPECT_NEAR(r->dropoff->xy.x(), r->landmark->xy.x(), 3);  // the road point beside it (a sample of the road)
  EXPECT_NEAR(r->dropoff->xy.y(), r->landmark->xy.y() - 120, 2);
  EXPECT_NEAR((r->goal_on_road - r->dropoff->xy).norm(), 0, 1e-9);
  EXPECT_NEAR(r->goal_latlon.lat, world_->At(200, 120).lat, 1e-7) << "the goal is the place, not the road";
  EXPECT_NE(r->note.find("120 m walk"), std::string::npos) << r->note;

  // Only far beyond walking distance: said so, and not answered with the pub.
  world_->hits.clear();
  world_->Add("memorial", "memorial", 200, -900, 0.90f);
  world_->Add("pub", "pub", 100, 4, 0.26f);
  r = resolver_->Resolve(Text("the war memorial"));
  ASSERT_EQ(r.status().code(), absl::StatusCode::kNotFound) << r.status();
  EXPECT_NE(r.status().message().find("'memorial'"), std::string::npos) << r.status();
  EXPECT_NE(r.status().message().find("m from any road (at most 500 m"), std::string::npos) << r.status();
  EXPECT_NE(r.status().message().find("within reach is 'pub'"), std::string::npos) << r.status();
}

TEST_F(ResolverTest, PointsAreSnappedAndCheckedAgainstTheMap) {
  GoalRequest q;
  q.latlon = world_->At(150, 6);
  auto r = resolver_->Resolve(q);
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(r->kind, GoalKind::kLatLon);
  EXPECT_NEAR(r->goal_on_road.y() - r->goal_xy.y(), -6, 0.5);
  EXPECT_NEAR(r->goal_snap_m, 6, 0.5);

  q.latlon = geo::LatLon{10.0, 10.0};
  auto off = resolver_->Resolve(q);
  ASSERT_EQ(off.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(off.status().message().find("off the loaded map"), std::string::npos) << off.status();

  q.latlon = world_->At(150, 200);
  auto far = resolver_->Resolve(q);
  ASSERT_EQ(far.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(far.status().message().find("from the nearest road"), std::string::npos) << far.status();

  q.latlon = geo::LatLon{std::nan(""), 16.0};
  EXPECT_EQ(resolver_->Resolve(q).status().code(), absl::StatusCode::kInvalidArgument);

  GoalRequest click;
  auto m = world_->Map();
  click.xy = (*m)->projection().ToMap(world_->At(300, -3));
  r = resolver_->Resolve(click);
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(r->kind, GoalKind::kXy);
  EXPECT_NEAR(r->goal_snap_m, 3, 0.5);
}

TEST_F(ResolverTest, RequestsMustBeExactlyOneGoal) {
  EXPECT_EQ(resolver_->Resolve(GoalRequest{}).status().code(), absl::StatusCode::kInvalidArgument);
  GoalRequest two = Text("bench");
  two.latlon = world_->At(10, 0);
  EXPECT_EQ(resolver_->Resolve(two).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(resolver_->Resolve(Text(std::string(5000, 'a'))).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(resolver_->Resolve(Text("   ")).status().code(), absl::StatusCode::kInvalidArgument);
  GoalRequest bad_from = Text("bench");
  bad_from.from = geo::LatLon{95, 0};
  EXPECT_EQ(resolver_->Resolve(bad_from).status().code(), absl::StatusCode::kInvalidArgument);
}

TEST_F(ResolverTest, AChosenLandmarkIdIsTheGoal) {
  world_->Add("b", "bench", 60, 4, 0.62f);
  world_->Add("p", "picnic table", 100, 4, 0.60f);
  GoalRequest q;
  q.landmark_id = "p";
  q.text = "somewhere to sit";
  auto r = resolver_->Resolve(q);
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(r->landmark->landmark.id, "p");
  EXPECT_FALSE(r->ambiguous);
  q.landmark_id = "nope";
  EXPECT_EQ(resolver_->Resolve(q).status().code(), absl::StatusCode::kNotFound);
}

// `text` resolved offline on a straight road with `places` (OSM tags) 8 m beside it, 100 m apart.
absl::StatusOr<Resolution> ResolveBesideARoad(const std::vector<map::testing::Tags>& places,
                                              const std::string& text) {
  OsmFixture f;
  f.Road(0, 0, 400, 0, {{"highway", "residential"}});
  for (size_t i = 0; i < places.size(); ++i) f.Node(100.0 * (i + 1), 8, places[i]);
  const std::string path = map::testing::TempPath("beside_a_road.osm");
  if (absl::Status s = f.Write(path); !s.ok()) return s;
  auto m = map::RoadMap::Load(path);
  std::remove(path.c_str());
  if (!m.ok()) return m.status();
  auto catalog = map::testing::InMemoryCatalog((*m)->osm_landmarks());
  if (!catalog.ok()) return catalog.status();
  auto parser = GoalTextParser::Create({}, std::nullopt);
  if (!parser.ok()) return parser.status();
  InProcessGoalWorld world(*m, catalog->get());
  auto resolver = GoalResolver::Create(&world, parser->get(), {});
  if (!resolver.ok()) return resolver.status();
  GoalRequest q;
  q.text = text;
  return (*resolver)->Resolve(q);
}

// A need whose own kind the map lacks goes to a kind that also meets it (a clinic for a fever
// without a doctor), never to whatever scores best (the post office shares "office"), and is
// NOT_FOUND naming them when none is there either.
TEST(StandInKinds, ANeedWithoutItsOwnKindGoesToOneThatAlsoMeetsIt) {
  for (const bool with_clinic : {true, false}) {
    SCOPED_TRACE(with_clinic ? "a clinic on the map" : "no clinic");
    std::vector<map::testing::Tags> places = {{{"amenity", "post_office"}},
                                                                            {{"amenity", "bench"}}};
    if (with_clinic) places.push_back({{"amenity", "clinic"}});
    auto r = ResolveBesideARoad(places, "I have a fever and need to see a doctor");
    if (with_clinic) {
      ASSERT_TRUE(r.ok()) << r.status();
      EXPECT_EQ(r->landmark->landmark.tag, "clinic");
      EXPECT_NE(r->rule.find("no 'doctors office' on the map, 'clinic' stands in"), std::string::npos) << r->rule;
    } else {
      ASSERT_EQ(r.status().code(), absl::StatusCode::kNotFound) << (r.ok() ? r->landmark->landmark.tag : "");
      EXPECT_NE(r.status().message().find("doctors office"), std::string::npos) << r.status();
      EXPECT_NE(r.status().message().find("clinic"), std::string::npos) << r.status();
    }
  }
}

// A kind named outright is resolved as a need: that kind, else one meeting the same need, never
// another kind that scores just above the match threshold (before: "a B&B" on a map without a
// guest house answered with a place of worship).
TEST(StandInKinds, AKindNamedOutrightIsNeverAnsweredWithAnotherKind) {
  for (const bool with_hotel : {true, false}) {
    SCOPED_TRACE(with_hotel ? "a hotel on the map" : "no hotel");
    std::vector<map::testing::Tags> places = {{{"amenity", "place_of_worship"}},
                                                                            {{"amenity", "bench"}}};
    if (with_hotel) places.push_back({{"tourism", "hotel"}});
    auto r = ResolveBesideARoad(places, "a B&B");
    if (with_hotel) {
      ASSERT_TRUE(r.ok()) << r.status();
      EXPECT_EQ(r->landmark->landmark.tag, "hotel");
      EXPECT_NE(r->rule.find("no 'guest house' on the map, 'hotel' stands in"), std::string::npos) << r->rule;
    } else {
      ASSERT_EQ(r.status().code(), absl::StatusCode::kNotFound) << (r.ok() ? r->landmark->landmark.tag : "");
      EXPECT_NE(r.status().message().find("guest house"), std::string::npos) << r.status();
    }
  }
}

}  // namespace
}  // namespace altpilot::goal_gateway
