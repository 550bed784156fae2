#ifndef ALTPILOT_SERVICES_PLANNER_INTERNAL_DIJKSTRA_REFERENCE_H_
#define ALTPILOT_SERVICES_PLANNER_INTERNAL_DIJKSTRA_REFERENCE_H_

#include <optional>

#include "services/map/road_graph.h"
#include "services/planner/internal/route_search.h"

namespace altpilot::planner::internal {

// Textbook Dijkstra (1959) on the explicit state graph of a query (a source, a sink and one vertex
// per directed edge; every arc built up front, the whole graph settled, no heuristic, no early
// exit). Slow and plain on purpose: the reference the A* search is checked against.
std::optional<SearchResult> DijkstraSearch(const map::RoadGraph& graph, const RouteQuery& query);

}  // namespace altpilot::planner::internal

#endif  // ALTPILOT_SERVICES_PLANNER_INTERNAL_DIJKSTRA_REFERENCE_H_
