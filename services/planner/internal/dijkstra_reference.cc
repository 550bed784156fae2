#include "services/planner/internal/dijkstra_reference.h"

#include <algorithm>
#include <functional>
#include <limits>
#include <queue>
#include <vector>

namespace altpilot::planner::internal {
namespace {

constexpr int kSource = 0;
constexpr int kSink = 1;

struct Arc {
  int to;
  double cost;
  DirectedEdge driven;  // the directed edge this arc drives (onto the goal edge for sink arcs)
};

int VertexOf(DirectedEdge d) { return 2 + 2 * d.edge + (d.forward ? 0 : 1); }

}  // namespace

std::optional<SearchResult> DijkstraSearch(const map::RoadGraph& graph, const RouteQuery& query) {
  const int edges = static_cast<int>(graph.edges.size());
  std::vector<std::vector<Arc>> arcs(2 + 2 * edges);
  const DirectedEdge start{query.start_edge, query.start_forward};
  const map::RoadEdge& start_edge = graph.edges[query.start_edge];
  arcs[kSource].push_back({VertexOf(start), DistanceToEnd(start_edge, start.forward, query.start_station_m), start});
  if (GoalAheadOnStartEdge(query)) {
    arcs[kSource].push_back({kSink, std::abs(query.goal_station_m - query.start_station_m), start});
  }
  for (int e = 0; e < edges; ++e) {
    for (bool forward : {true, false}) {
      const DirectedEdge arrived{e, forward};
      for (const auto& [next_edge, next_forward] : graph.out_edges[EndNode(graph, arrived)]) {
        const DirectedEdge next{next_edge, next_forward};
        if (!TurnAllowed(graph, arrived, next, query)) continue;
        const map::RoadEdge& ne = graph.edges[next_edge];
        arcs[VertexOf(arrived)].push_back({VertexOf(next), ne.length_m, next});
        if (next_edge == query.goal_edge) {
          arcs[VertexOf(arrived)].push_back({kSink, DistanceFromStart(ne, next_forward, query.goal_station_m), next});
        }
      }
    }
  }

  std::vector<double> dist(arcs.size(), std::numeric_limits<double>::infinity());
  std::vector<int> pred(arcs.size(), -1);
  std::vector<DirectedEdge> pred_edge(arcs.size());
  std::vector<bool> settled(arcs.size(), false);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
  dist[kSource] = 0.0;
  heap.push({0.0, kSource});
  SearchResult result;
  while (!heap.empty()) {
    const auto [d, v] = heap.top();
    heap.pop();
    if (settled[v]) continue;
    settled[v] = true;
    ++result.expansions;
    for (const Arc& a : arcs[v]) {
      if (d + a.cost < dist[a.to]) {
        dist[a.to] = d + a.cost;
        pred[a.to] = v;
        pred_edge[a.to] = a.driven;
        heap.push({dist[a.to], a.to});
      }
    }
  }
  if (!settled[kSink]) return std::nullopt;
  result.cost_m = dist[kSink];
  for (int v = kSink; v != kSource; v = pred[v]) result.path.push_back(pred_edge[v]);
  std::reverse(result.path.begin(), result.path.end());
  return result;
}

}  // namespace altpilot::planner::internal
