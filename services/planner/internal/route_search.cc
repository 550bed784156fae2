#include "services/planner/internal/route_search.h"

#include <algorithm>
#include <functional>
#include <limits>
#include <queue>

namespace altpilot::planner::internal {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

int StateOf(DirectedEdge d) { return 2 * d.edge + (d.forward ? 0 : 1); }
DirectedEdge EdgeOf(int state) { return {state / 2, state % 2 == 0}; }

// A queue entry is either a directed-edge state or a way of reaching the goal (terminal >= 0).
struct Entry {
  double f;
  double g;
  int state;
  int terminal;
  bool operator>(const Entry& o) const { return f > o.f || (f == o.f && g > o.g); }
};

// How the goal was reached: from `parent` (-1: directly on the start edge) entering the goal edge.
struct Terminal {
  int parent;
  DirectedEdge goal;
};

}  // namespace

int EndNode(const map::RoadGraph& graph, DirectedEdge d) {
  const map::RoadEdge& e = graph.edges[d.edge];
  return d.forward ? e.to : e.from;
}

double DistanceToEnd(const map::RoadEdge& edge, bool forward, double station) {
  const double s = std::clamp(station, 0.0, edge.length_m);
  return forward ? edge.length_m - s : s;
}

double DistanceFromStart(const map::RoadEdge& edge, bool forward, double station) {
  const double s = std::clamp(station, 0.0, edge.length_m);
  return forward ? s : edge.length_m - s;
}

bool GoalAheadOnStartEdge(const RouteQuery& query) {
  if (query.start_edge != query.goal_edge) return false;
  return query.start_forward ? query.goal_station_m >= query.start_station_m
                             : query.goal_station_m <= query.start_station_m;
}

bool TurnAllowed(const map::RoadGraph& graph, DirectedEdge arrived, DirectedEdge next, const RouteQuery& query) {
  if (next.edge == arrived.edge && next.forward != arrived.forward) {
    return query.uturn_at_dead_ends && graph.nodes[EndNode(graph, arrived)].degree == 1;
  }
  if (query.max_turn_rad >= M_PI) return true;
  // Travel direction leaving `arrived` and entering `next`.
  const auto& a = graph.edges[arrived.edge].polyline;
  const auto& b = graph.edges[next.edge].polyline;
  if (a.size() < 2 || b.size() < 2) return true;
  const Eigen::Vector2d out = arrived.forward ? a[a.size() - 1] - a[a.size() - 2] : a[0] - a[1];
  const Eigen::Vector2d in = next.forward ? b[1] - b[0] : b[b.size() - 2] - b[b.size() - 1];
  const double turn = std::atan2(out.x() * in.y() - out.y() * in.x(), out.dot(in));
  return std::abs(turn) <= query.max_turn_rad;
}

std::optional<SearchResult> AStarSearch(const map::RoadGraph& graph, const RouteQuery& query) {
  const int states = 2 * static_cast<int>(graph.edges.size());
  std::vector<double> g_best(states, kInf);
  std::vector<int> parent(states, -1);
  std::vector<Terminal> terminals;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  auto heuristic = [&](int state) {
    return (graph.nodes[EndNode(graph, EdgeOf(state))].position - query.goal_point).norm();
  };

  const map::RoadEdge& start_edge = graph.edges[query.start_edge];
  const DirectedEdge start{query.start_edge, query.start_forward};
  if (GoalAheadOnStartEdge(query)) {
    terminals.push_back({-1, start});
    const double direct = std::abs(query.goal_station_m - query.start_station_m);
    open.push({direct, direct, -1, 0});
  }
  const int s0 = StateOf(start);
  g_best[s0] = DistanceToEnd(start_edge, query.start_forward, query.start_station_m);
  open.push({g_best[s0] + heuristic(s0), g_best[s0], s0, -1});

  SearchResult result;
  while (!open.empty()) {
    const Entry top = open.top();
    open.pop();
    if (top.terminal >= 0) {
      const Terminal& t = terminals[top.terminal];
      result.cost_m = top.g;
      result.path.push_back(t.goal);
      for (int s = t.parent; s >= 0; s = parent[s]) result.path.push_back(EdgeOf(s));
      std::reverse(result.path.begin(), result.path.end());
      return result;
    }
    if (top.g > g_best[top.state]) continue;  // stale entry
    ++result.expansions;
    const DirectedEdge arrived = EdgeOf(top.state);
    for (const auto& [edge, forward] : graph.out_edges[EndNode(graph, arrived)]) {
      const DirectedEdge next{edge, forward};
      if (!TurnAllowed(graph, arrived, next, query)) continue;
      const map::RoadEdge& e = graph.edges[edge];
      if (edge == query.goal_edge) {
        const double g_goal = top.g + DistanceFromStart(e, forward, query.goal_station_m);
        terminals.push_back({top.state, next});
        open.push({g_goal, g_goal, -1, static_cast<int>(terminals.size()) - 1});
      }
      const int ns = StateOf(next);
      const double g = top.g + e.length_m;
      if (g < g_best[ns]) {
        g_best[ns] = g;
        parent[ns] = top.state;
        open.push({g + heuristic(ns), g, ns, -1});
      }
    }
  }
  return std::nullopt;
}

}  // namespace altpilot::planner::internal
