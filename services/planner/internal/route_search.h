#ifndef ALTPILOT_SERVICES_PLANNER_INTERNAL_ROUTE_SEARCH_H_
#define ALTPILOT_SERVICES_PLANNER_INTERNAL_ROUTE_SEARCH_H_

#include <cmath>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "services/map/road_graph.h"

// Shortest legal routes on a RoadGraph between two points on edges. The search state is a directed
// edge (edge, direction) whose end node has been reached, so turn rules can look at the edge the
// car arrives on: a U-turn (leaving on the edge just arrived on, reversed) is only legal at a dead
// end (node degree 1), and only when allowed.
namespace altpilot::planner::internal {

struct DirectedEdge {
  int edge = -1;
  bool forward = true;  // travel along the edge's polyline
  bool operator==(const DirectedEdge&) const = default;
};

// Endpoints already projected onto edges. Stations are arc lengths from the edge's from-node.
struct RouteQuery {
  int start_edge = -1;
  bool start_forward = true;
  double start_station_m = 0.0;
  int goal_edge = -1;
  double goal_station_m = 0.0;
  Eigen::Vector2d goal_point = Eigen::Vector2d::Zero();  // for the A* heuristic
  bool uturn_at_dead_ends = true;
  // Turns at a node sharper than this (heading change between the arriving edge's last segment and
  // the next edge's first, rad) are not driven; π allows all.
  double max_turn_rad = M_PI;
};

struct SearchResult {
  double cost_m = 0.0;
  // The edges driven, in order: the first is the start edge in the start direction, the last the
  // goal edge in the direction it is entered (one element when the goal lies ahead on the start
  // edge and is reached directly).
  std::vector<DirectedEdge> path;
  int expansions = 0;
};

// The node a directed edge ends at.
int EndNode(const map::RoadGraph& graph, DirectedEdge d);
// Distance driven on `edge` from `station` to its end in direction `forward`.
double DistanceToEnd(const map::RoadEdge& edge, bool forward, double station);
// Distance driven on `edge`, entered at its start in direction `forward`, up to `station`.
double DistanceFromStart(const map::RoadEdge& edge, bool forward, double station);
// Whether the goal is reached directly on the start edge (it lies ahead or at the start).
bool GoalAheadOnStartEdge(const RouteQuery& query);
// Whether leaving `next` after arriving on `arrived` respects the U-turn rule.
bool TurnAllowed(const map::RoadGraph& graph, DirectedEdge arrived, DirectedEdge next, const RouteQuery& query);

// A* (Hart, Nilsson, Raphael 1968) over directed edges: cost = driven length, heuristic = straight
// distance from the state's end node to the goal point. Edge polylines are at least as long as the
// chord between their nodes, so the heuristic is consistent and the first goal popped is optimal.
// nullopt when the goal cannot be reached legally. Precondition: the query's edges exist.
std::optional<SearchResult> AStarSearch(const map::RoadGraph& graph, const RouteQuery& query);

}  // namespace altpilot::planner::internal

#endif  // ALTPILOT_SERVICES_PLANNER_INTERNAL_ROUTE_SEARCH_H_
