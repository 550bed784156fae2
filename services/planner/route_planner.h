#ifndef ALTPILOT_SERVICES_PLANNER_ROUTE_PLANNER_H_
#define ALTPILOT_SERVICES_PLANNER_ROUTE_PLANNER_H_

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "common/geo/se2.h"
#include "services/map/road_graph.h"
#include "services/map/road_index.h"
#include "services/map/road_map.h"

// Global route planning on the OSM road graph: from the car's pose to a goal point, along
// centerlines, in legal directions only.
namespace altpilot::planner {

struct RoutePlannerOptions {
  // The goal is snapped to the nearest centerline point; farther than this is an error (m, > 0).
  double max_goal_snap_m = 30.0;
  // Same for the start pose (m, > 0).
  double max_start_snap_m = 30.0;
  // Allow turning around at dead ends (nodes of degree 1); U-turns elsewhere are never planned.
  bool uturn_at_dead_ends = true;
  // Turns at a node sharper than this are not planned (rad, (0, π]): a car with a 4 m turning
  // radius cannot take a 140° hairpin between two streets in one go, and the local planner does not
  // reverse. π allows every turn.
  double max_turn_rad = 2.3;
  // Largest gap between consecutive route polyline points (m, > 0).
  double point_spacing_m = 1.0;
};

// OK, or INVALID_ARGUMENT naming the first bad field.
absl::Status ValidateRoutePlannerOptions(const RoutePlannerOptions& options);

struct RouteEdge {
  int edge = -1;
  bool forward = true;  // driven along the edge's polyline
};

// A route in the map frame, from the start pose's projection onto the road to the goal's.
struct Route {
  std::vector<Eigen::Vector2d> polyline;  // consecutive points at most point_spacing_m apart
  std::vector<double> stations;           // arc length at each point; stations.back() = length_m
  double length_m = 0.0;
  std::vector<RouteEdge> edges;  // in driving order; first = start edge, last = goal edge
  double start_station_m = 0.0;  // on edges.front(), from its from-node
  double start_snap_m = 0.0;     // start pose → road
  double goal_station_m = 0.0;   // on edges.back(), from its from-node
  Eigen::Vector2d goal_on_road = Eigen::Vector2d::Zero();
  double goal_snap_m = 0.0;  // requested goal → goal_on_road
};

// Immutable after creation; PlanRoute is const and thread-safe.
class RoutePlanner {
 public:
  // INVALID_ARGUMENT for a null map or invalid options.
  static absl::StatusOr<RoutePlanner> Create(std::shared_ptr<const map::RoadMap> map,
                                             const RoutePlannerOptions& options = {});
  // Plans on a copy of a bare graph (indexed here), for graphs not loaded from OSM.
  // INVALID_ARGUMENT when the graph is empty or inconsistent (edge node ids out of range,
  // polylines and stations of different sizes, out_edges not one list per node).
  static absl::StatusOr<RoutePlanner> FromGraph(const map::RoadGraph& graph, const RoutePlannerOptions& options = {});

  // The shortest legal route from `start` (rear-axle pose, map frame) to `goal` (map frame).
  // The start is projected onto its nearest edge and driven in the legal direction that agrees
  // with its heading (or the only legal one). INVALID_ARGUMENT for non-finite input or a start /
  // goal farther from the road than the snap limits; NOT_FOUND when no legal route exists.
  absl::StatusOr<Route> PlanRoute(const geo::Pose2& start, const Eigen::Vector2d& goal) const;

  const map::RoadGraph& graph() const { return *graph_; }
  const RoutePlannerOptions& options() const { return options_; }

 private:
  RoutePlanner(std::shared_ptr<const void> owner, const map::RoadGraph* graph, const map::RoadIndex* index,
               const RoutePlannerOptions& options)
      : owner_(std::move(owner)), graph_(graph), index_(index), options_(options) {}

  std::shared_ptr<const void> owner_;  // keeps graph_ and index_ alive
  const map::RoadGraph* graph_;
  const map::RoadIndex* index_;
  RoutePlannerOptions options_;
};

}  // namespace altpilot::planner

#endif  // ALTPILOT_SERVICES_PLANNER_ROUTE_PLANNER_H_
