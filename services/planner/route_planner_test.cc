// Route search: A* against a plain Dijkstra, legal directions, U-turn rules, errors, OSM fixtures.
#include "services/planner/route_planner.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "services/planner/internal/dijkstra_reference.h"
#include "services/planner/internal/route_search.h"
#include "services/planner/testing/planner_fixtures.h"

namespace altpilot::planner {
namespace {

using internal::DirectedEdge;
using internal::RouteQuery;
using testing::EdgeSpec;
using testing::MakeGraph;

// Random planar graph: each node joined to its nearest neighbours, a few random chords (which may
// cross without connecting), bent polylines, a quarter of the edges oneway.
map::RoadGraph RandomGraph(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> coord(0.0, 300.0), unit(0.0, 1.0);
  const int n = 12 + static_cast<int>(unit(rng) * 14);
  std::vector<Eigen::Vector2d> nodes;
  for (int i = 0; i < n; ++i) nodes.emplace_back(coord(rng), coord(rng));
  std::vector<std::pair<int, int>> pairs;
  auto add = [&](int a, int b) {
    if (a == b) return;
    for (const auto& [x, y] : pairs) {
      if ((x == a && y == b) || (x == b && y == a)) return;
    }
    pairs.push_back({a, b});
  };
  for (int i = 0; i < n; ++i) {
    std::vector<int> order;
    for (int j = 0; j < n; ++j) order.push_back(j);
    std::sort(order.begin(), order.end(),
              [&](int a, int b) { return (nodes[a] - nodes[i]).norm() < (nodes[b] - nodes[i]).norm(); });
    const int k = 1 + static_cast<int>(unit(rng) * 2);
    for (int j = 1; j <= k && j < n; ++j) add(i, order[j]);
  }
  for (int extra = 0; extra < n / 4; ++extra) add(static_cast<int>(unit(rng) * n), static_cast<int>(unit(rng) * n));
  std::vector<EdgeSpec> specs;
  for (const auto& [a, b] : pairs) {
    EdgeSpec s{a, b};
    const Eigen::Vector2d mid = 0.5 * (nodes[a] + nodes[b]), dir = nodes[b] - nodes[a];
    s.interior.push_back(mid + (unit(rng) - 0.5) * 0.4 * Eigen::Vector2d(-dir.y(), dir.x()));
    if (unit(rng) < 0.25) (unit(rng) < 0.5 ? s.backward : s.forward) = false;
    specs.push_back(s);
  }
  return MakeGraph(nodes, specs);
}

// Every step of the path continues from the node the previous one reached, in a legal direction,
// and turns around only at dead ends (when allowed).
void ExpectLegal(const map::RoadGraph& g, const std::vector<DirectedEdge>& path, bool uturns) {
  for (size_t i = 0; i < path.size(); ++i) {
    const map::RoadEdge& e = g.edges[path[i].edge];
    EXPECT_TRUE(path[i].forward ? e.forward : e.backward)
        << "step " << i << " drives edge " << path[i].edge << " against its oneway";
    if (i == 0) continue;
    const int at = internal::EndNode(g, path[i - 1]);
    EXPECT_EQ(path[i].forward ? e.from : e.to, at) << "step " << i << " does not start where step " << i - 1 << " ends";
    if (path[i].edge == path[i - 1].edge && path[i].forward != path[i - 1].forward) {
      EXPECT_TRUE(uturns && g.nodes[at].degree == 1) << "U-turn at node " << at << " of degree " << g.nodes[at].degree;
    }
  }
}

TEST(PlannerRoute, AStarMatchesDijkstraOnRandomGraphs) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int found = 0, unreachable = 0, oneway_edges = 0;
  for (int graph_index = 0; graph_index < 60; ++graph_index) {
    const map::RoadGraph g = RandomGraph(rng);
    for (const auto& e : g.edges) oneway_edges += !(e.forward && e.backward);
    const bool uturns = graph_index % 3 != 0;
    for (int q = 0; q < 8; ++q) {
      RouteQuery query;
      query.start_edge = static_cast<int>(unit(rng) * g.edges.size());
      const map::RoadEdge& se = g.edges[query.start_edge];
      query.start_forward = se.forward && se.backward ? unit(rng) < 0.5 : se.forward;
      query.start_station_m = unit(rng) * se.length_m;
      query.goal_edge = static_cast<int>(unit(rng) * g.edges.size());
      query.goal_station_m = unit(rng) * g.edges[query.goal_edge].length_m;
      query.goal_point = map::PointAtStation(g.edges[query.goal_edge], query.goal_station_m);
      query.uturn_at_dead_ends = uturns;
      const auto astar = internal::AStarSearch(g, query);
      const auto dijkstra = internal::DijkstraSearch(g, query);
      ASSERT_EQ(astar.has_value(), dijkstra.has_value()) << "graph " << graph_index << " query " << q;
      if (!astar) {
        ++unreachable;
        continue;
      }
      ++found;
      EXPECT_NEAR(astar->cost_m, dijkstra->cost_m, 1e-6) << "graph " << graph_index << " query " << q;
      EXPECT_LE(astar->expansions, dijkstra->expansions);
      ASSERT_FALSE(astar->path.empty());
      EXPECT_EQ(astar->path.front(), (DirectedEdge{query.start_edge, query.start_forward}));
      EXPECT_EQ(astar->path.back().edge, query.goal_edge);
      ExpectLegal(g, astar->path, uturns);
    }
    // The public planner on the same graph: its route length is Dijkstra's cost for its endpoints.
    RoutePlannerOptions options;
    options.uturn_at_dead_ends = uturns;
    options.max_turn_rad = M_PI;  // the reference search has no turn limit
    auto planner = RoutePlanner::FromGraph(g, options);
    ASSERT_TRUE(planner.ok()) << planner.status();
    for (int q = 0; q < 3; ++q) {
      const Eigen::Vector2d a(unit(rng) * 300, unit(rng) * 300), b(unit(rng) * 300, unit(rng) * 300);
      auto route = planner->PlanRoute(geo::Pose2(a, unit(rng) * 2 * M_PI), b);
      if (!route.ok()) {
        EXPECT_TRUE(absl::IsNotFound(route.status()) || absl::IsInvalidArgument(route.status())) << route.status();
        continue;
      }
      RouteQuery check{route->edges.front().edge,
                       route->edges.front().forward,
                       route->start_station_m,
                       route->edges.back().edge,
                       route->goal_station_m,
                       route->goal_on_road,
                       uturns};
      const auto ref = internal::DijkstraSearch(g, check);
      ASSERT_TRUE(ref.has_value());
      EXPECT_NEAR(route->length_m, ref->cost_m, 1e-6);
    }
  }
  // The random graphs exercise both outcomes and contain oneways.
  EXPECT_GT(found, 200);
  EXPECT_GT(unreachable, 10);
  EXPECT_GT(oneway_edges, 100);
}

// F —— A ⇐ B —— G, plus A — C — B: the direct A→B edge may only be driven from B to A.
map::RoadGraph OnewayDetourGraph() {
  return MakeGraph({{-50, 0}, {0, 0}, {100, 0}, {50, 80}, {150, 0}},
                   {{0, 1}, {1, 2, {}, /*forward=*/false, /*backward=*/true}, {1, 3}, {3, 2}, {2, 4}});
}

TEST(PlannerRoute, OnewayForcesTheLongerLegalRoute) {
  auto planner = RoutePlanner::FromGraph(OnewayDetourGraph());
  ASSERT_TRUE(planner.ok()) << planner.status();
  const double detour = 2.0 * std::hypot(50.0, 80.0);
  auto east = planner->PlanRoute(geo::Pose2(-30, 0, 0.0), {130, 0});
  ASSERT_TRUE(east.ok()) << east.status();
  EXPECT_NEAR(east->length_m, 30 + detour + 30, 1e-6);  // not the illegal 160 m
  for (const RouteEdge& e : east->edges) EXPECT_NE(e.edge, 1) << "drove the oneway against its direction";
  // The other way round the oneway is legal and shortest.
  auto west = planner->PlanRoute(geo::Pose2(130, 0, M_PI), {-30, 0});
  ASSERT_TRUE(west.ok()) << west.status();
  EXPECT_NEAR(west->length_m, 160.0, 1e-6);
  ASSERT_EQ(west->edges.size(), 3u);
  EXPECT_EQ(west->edges[1].edge, 1);
  EXPECT_FALSE(west->edges[1].forward);
}

TEST(PlannerRoute, StartDirectionFollowsHeadingOrTheOnlyLegalWay) {
  auto planner = RoutePlanner::FromGraph(OnewayDetourGraph());
  ASSERT_TRUE(planner.ok());
  // On the oneway, facing east (illegal): the car is routed west, the legal direction.
  auto route = planner->PlanRoute(geo::Pose2(50, 1, 0.0), {-30, 0});
  ASSERT_TRUE(route.ok()) << route.status();
  EXPECT_EQ(route->edges.front().edge, 1);
  EXPECT_FALSE(route->edges.front().forward);
  EXPECT_NEAR(route->length_m, 50 + 30, 1e-6);
  EXPECT_NEAR(route->start_snap_m, 1.0, 1e-9);
  // On a two-way edge the heading decides: facing A from F goes on to A; facing away turns at F
  // (a dead end) and comes back.
  auto toward = planner->PlanRoute(geo::Pose2(-30, 0, 0.1), {-10, 0});
  auto away = planner->PlanRoute(geo::Pose2(-30, 0, M_PI - 0.1), {-10, 0});
  ASSERT_TRUE(toward.ok() && away.ok());
  EXPECT_NEAR(toward->length_m, 20.0, 1e-6);
  EXPECT_NEAR(away->length_m, 20.0 + 20.0 + 20.0, 1e-6);
}

TEST(PlannerRoute, GoalTooFarFromTheRoadIsInvalidArgument) {
  auto planner = RoutePlanner::FromGraph(OnewayDetourGraph());
  ASSERT_TRUE(planner.ok());
  auto r = planner->PlanRoute(geo::Pose2(-30, 0, 0), {0, -45});
  ASSERT_TRUE(absl::IsInvalidArgument(r.status())) << r.status();
  EXPECT_NE(r.status().message().find("45.0 m"), std::string::npos) << r.status();
  EXPECT_NE(r.status().message().find("max_goal_snap_m"), std::string::npos) << r.status();
  auto near = planner->PlanRoute(geo::Pose2(-30, 0, 0), {0, -25});
  ASSERT_TRUE(near.ok()) << near.status();
  EXPECT_NEAR(near->goal_snap_m, 25.0, 1e-9);
  EXPECT_TRUE(near->goal_on_road.isApprox(Eigen::Vector2d(0, 0)));
}

TEST(PlannerRoute, NonFiniteInputsAreInvalidArgument) {
  auto planner = RoutePlanner::FromGraph(OnewayDetourGraph());
  ASSERT_TRUE(planner.ok());
  EXPECT_TRUE(absl::IsInvalidArgument(planner->PlanRoute(geo::Pose2(NAN, 0, 0), {0, 0}).status()));
  EXPECT_TRUE(absl::IsInvalidArgument(planner->PlanRoute(geo::Pose2(0, 0, INFINITY), {0, 0}).status()));
  EXPECT_TRUE(absl::IsInvalidArgument(planner->PlanRoute(geo::Pose2(0, 0, 0), {0, NAN}).status()));
  EXPECT_TRUE(absl::IsInvalidArgument(RoutePlanner::FromGraph(map::RoadGraph{}).status()));
  EXPECT_TRUE(absl::IsInvalidArgument(RoutePlanner::Create(nullptr).status()));
  EXPECT_TRUE(absl::IsInvalidArgument(RoutePlanner::FromGraph(OnewayDetourGraph(), {.max_goal_snap_m = -1}).status()));
}

TEST(PlannerRoute, UnreachableGoalIsNotFound) {
  // Two separate roads, and a oneway whose far end is a dead end one cannot leave.
  auto planner = RoutePlanner::FromGraph(
      MakeGraph({{0, 0}, {100, 0}, {0, 50}, {100, 50}, {200, 50}}, {{0, 1}, {2, 3}, {3, 4, {}, true, false}}));
  ASSERT_TRUE(planner.ok());
  auto r = planner->PlanRoute(geo::Pose2(10, 0, 0), {50, 50});
  ASSERT_TRUE(absl::IsNotFound(r.status())) << r.status();
  EXPECT_NE(r.status().message().find("no legal route"), std::string::npos) << r.status();
  // Past the oneway's end there is no way back.
  EXPECT_TRUE(absl::IsNotFound(planner->PlanRoute(geo::Pose2(150, 50, 0), {50, 50}).status()));
  EXPECT_TRUE(planner->PlanRoute(geo::Pose2(50, 50, 0), {150, 50}).ok());
}

// A square ring of two-way edges, 100 m a side.
map::RoadGraph Ring() { return MakeGraph({{0, 0}, {100, 0}, {100, 100}, {0, 100}}, {{0, 1}, {1, 2}, {2, 3}, {3, 0}}); }

TEST(PlannerRoute, SameEdgeGoalAheadIsDirectAndBehindGoesAround) {
  auto planner = RoutePlanner::FromGraph(Ring());
  ASSERT_TRUE(planner.ok());
  auto ahead = planner->PlanRoute(geo::Pose2(20, 0, 0), {70, 0});
  ASSERT_TRUE(ahead.ok());
  EXPECT_NEAR(ahead->length_m, 50.0, 1e-9);
  EXPECT_EQ(ahead->edges.size(), 1u);
  // Behind the car on the same edge: no U-turn mid-road, so all the way round the ring.
  auto behind = planner->PlanRoute(geo::Pose2(70, 0, 0), {20, 0});
  ASSERT_TRUE(behind.ok());
  EXPECT_NEAR(behind->length_m, 400.0 - 50.0, 1e-9);
  ASSERT_EQ(behind->edges.size(), 5u);
  EXPECT_EQ(behind->edges.front().edge, 0);
  EXPECT_EQ(behind->edges.back().edge, 0);
  // The polyline is dense, continuous, and runs from the start to the goal.
  EXPECT_TRUE(behind->polyline.front().isApprox(Eigen::Vector2d(70, 0)));
  EXPECT_TRUE(behind->polyline.back().isApprox(Eigen::Vector2d(20, 0)));
  for (size_t i = 1; i < behind->polyline.size(); ++i) {
    EXPECT_LE((behind->polyline[i] - behind->polyline[i - 1]).norm(), 1.0 + 1e-9);
    EXPECT_GT(behind->stations[i], behind->stations[i - 1]);
  }
  EXPECT_NEAR(behind->stations.back(), behind->length_m, 1e-9);
}

TEST(PlannerRoute, UTurnsOnlyAtDeadEndsAndOnlyWhenAllowed) {
  const map::RoadGraph road = MakeGraph({{0, 0}, {100, 0}}, {{0, 1}});
  auto with = RoutePlanner::FromGraph(road);
  ASSERT_TRUE(with.ok());
  auto r = with->PlanRoute(geo::Pose2(20, 0, 0), {10, 0});
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_NEAR(r->length_m, 80.0 + 90.0, 1e-9);  // to the dead end at x = 100 and back
  auto without = RoutePlanner::FromGraph(road, {.uturn_at_dead_ends = false});
  ASSERT_TRUE(without.ok());
  auto none = without->PlanRoute(geo::Pose2(20, 0, 0), {10, 0});
  EXPECT_TRUE(absl::IsNotFound(none.status())) << none.status();
  EXPECT_NE(none.status().message().find("U-turns at dead ends are disabled"), std::string::npos);
}

TEST(PlannerRoute, CurvedOsmRoad) {
  map::testing::OsmFixture f;
  std::vector<int64_t> arc;
  for (int deg = 0; deg <= 90; deg += 5) {
    arc.push_back(f.Node(60 * std::cos(deg * M_PI / 180), 60 * std::sin(deg * M_PI / 180)));
  }
  f.Way(arc, {{"highway", "residential"}, {"name", "Arc Lane"}});
  const int64_t west = f.Node(-100, 60);
  f.Way({arc.back(), west}, {{"highway", "residential"}});
  auto m = testing::LoadFixture(f, "planner_curved_route.osm");
  ASSERT_TRUE(m);
  auto planner = RoutePlanner::Create(m);
  ASSERT_TRUE(planner.ok()) << planner.status();
  const Eigen::Vector2d start = testing::FixtureToMap(*m, f, 60, 5);
  const Eigen::Vector2d goal = testing::FixtureToMap(*m, f, -50, 62);
  auto route = planner->PlanRoute(geo::Pose2(start, M_PI / 2), goal);
  ASSERT_TRUE(route.ok()) << route.status();
  EXPECT_EQ(route->edges.size(), 2u);
  EXPECT_NEAR(route->goal_snap_m, 2.0, 0.05);
  const double arc_length = 60 * (M_PI / 2 - std::asin(5.0 / 60));
  EXPECT_NEAR(route->length_m, arc_length + 50.0, 0.5);
  for (size_t i = 0; i < route->polyline.size(); ++i) {
    EXPECT_LT(m->index().Nearest(route->polyline[i])->distance_m, 1e-6) << "point " << i << " leaves the road";
    if (i > 0) {
      EXPECT_LE(route->stations[i] - route->stations[i - 1], 1.0 + 1e-9);
    }
  }
  // Heading south, the car first drives to the dead end at the arc's start and turns there.
  auto reverse = planner->PlanRoute(geo::Pose2(start, -M_PI / 2), goal);
  ASSERT_TRUE(reverse.ok()) << reverse.status();
  EXPECT_NEAR(reverse->length_m, 2 * 60 * std::asin(5.0 / 60) + arc_length + 50.0, 0.5);
}

}  // namespace
}  // namespace altpilot::planner
