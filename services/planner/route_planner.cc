#include "services/planner/route_planner.h"

#include <cmath>
#include <string>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "services/planner/internal/polyline.h"
#include "services/planner/internal/route_search.h"

namespace altpilot::planner {
namespace {

using internal::DirectedEdge;

// Sample spacing of the index built for bare graphs (only Nearest is used, which ignores it).
constexpr double kIndexSampleSpacingM = 1.0;

struct OwnedGraph {
  map::RoadGraph graph;
  std::unique_ptr<map::RoadIndex> index;
};

absl::Status ValidateGraph(const map::RoadGraph& graph) {
  const int nodes = static_cast<int>(graph.nodes.size());
  const int edges = static_cast<int>(graph.edges.size());
  if (edges == 0) return absl::InvalidArgumentError("road graph has no edges to plan on");
  if (static_cast<int>(graph.out_edges.size()) != nodes) {
    return absl::InvalidArgumentError(
        absl::StrCat("road graph has ", graph.out_edges.size(), " out_edges lists for ", nodes, " nodes"));
  }
  for (int i = 0; i < edges; ++i) {
    const map::RoadEdge& e = graph.edges[i];
    if (e.from < 0 || e.from >= nodes || e.to < 0 || e.to >= nodes) {
      return absl::InvalidArgumentError(
          absl::StrCat("edge ", i, " joins nodes ", e.from, " and ", e.to, ", not in [0, ", nodes, ")"));
    }
    if (e.polyline.size() < 2 || e.stations.size() != e.polyline.size()) {
      return absl::InvalidArgumentError(absl::StrCat("edge ", i, " has ", e.polyline.size(), " polyline points and ",
                                                     e.stations.size(), " stations (need >= 2, equal)"));
    }
    if (!std::isfinite(e.length_m) || e.length_m < 0) {
      return absl::InvalidArgumentError(absl::StrCat("edge ", i, " has length ", e.length_m));
    }
  }
  for (const auto& outs : graph.out_edges) {
    for (const auto& [edge, forward] : outs) {
      if (edge < 0 || edge >= edges) {
        return absl::InvalidArgumentError(absl::StrCat("out_edges refers to edge ", edge, ", not in [0, ", edges, ")"));
      }
    }
  }
  return absl::OkStatus();
}

// "OSM way 12 'Main Street'" or "edge 3" for graphs without OSM ids.
std::string DescribeEdge(const map::RoadGraph& graph, int edge) {
  const map::RoadEdge& e = graph.edges[edge];
  if (e.osm_way_id == 0) return absl::StrCat("edge ", edge);
  std::string s = absl::StrCat("OSM way ", e.osm_way_id);
  if (!e.name.empty()) absl::StrAppend(&s, " '", e.name, "'");
  return s;
}

std::string Xy(const Eigen::Vector2d& p) { return absl::StrFormat("(%.1f, %.1f)", p.x(), p.y()); }

// The points of `edge` driven from station a to station b (a > b when driving against it).
void AppendSlice(const map::RoadEdge& edge, double a, double b, std::vector<Eigen::Vector2d>& out) {
  out.push_back(map::PointAtStation(edge, a));
  const int n = static_cast<int>(edge.polyline.size());
  if (a <= b) {
    for (int i = 0; i < n; ++i) {
      if (edge.stations[i] > a && edge.stations[i] < b) out.push_back(edge.polyline[i]);
    }
  } else {
    for (int i = n - 1; i >= 0; --i) {
      if (edge.stations[i] < a && edge.stations[i] > b) out.push_back(edge.polyline[i]);
    }
  }
  out.push_back(map::PointAtStation(edge, b));
}

double EntryStation(const map::RoadEdge& e, bool forward) { return forward ? 0.0 : e.length_m; }
double ExitStation(const map::RoadEdge& e, bool forward) { return forward ? e.length_m : 0.0; }

}  // namespace

absl::Status ValidateRoutePlannerOptions(const RoutePlannerOptions& options) {
  auto positive = [](const char* field, double v) {
    return std::isfinite(v) && v > 0
               ? absl::OkStatus()
               : absl::InvalidArgumentError(absl::StrCat("route planner option ", field, " = ", v, " must be > 0"));
  };
  if (auto s = positive("max_goal_snap_m", options.max_goal_snap_m); !s.ok()) return s;
  if (auto s = positive("max_start_snap_m", options.max_start_snap_m); !s.ok()) return s;
  if (!(options.max_turn_rad > 0 && options.max_turn_rad <= M_PI)) {
    return absl::InvalidArgumentError(
        absl::StrCat("route planner option max_turn_rad = ", options.max_turn_rad, " must be in (0, π]"));
  }
  return positive("point_spacing_m", options.point_spacing_m);
}

absl::StatusOr<RoutePlanner> RoutePlanner::Create(std::shared_ptr<const map::RoadMap> map,
                                                  const RoutePlannerOptions& options) {
  if (!map) return absl::InvalidArgumentError("route planner needs a map, got null");
  if (auto s = ValidateRoutePlannerOptions(options); !s.ok()) return s;
  if (map->graph().edges.empty()) return absl::InvalidArgumentError("map has no drivable edges to plan on");
  const map::RoadGraph* graph = &map->graph();
  const map::RoadIndex* index = &map->index();
  return RoutePlanner(std::move(map), graph, index, options);
}

absl::StatusOr<RoutePlanner> RoutePlanner::FromGraph(const map::RoadGraph& graph, const RoutePlannerOptions& options) {
  if (auto s = ValidateRoutePlannerOptions(options); !s.ok()) return s;
  if (auto s = ValidateGraph(graph); !s.ok()) return s;
  auto owned = std::make_shared<OwnedGraph>();
  owned->graph = graph;
  owned->index = std::make_unique<map::RoadIndex>(owned->graph, kIndexSampleSpacingM);
  const map::RoadGraph* g = &owned->graph;
  const map::RoadIndex* index = owned->index.get();
  return RoutePlanner(std::move(owned), g, index, options);
}

absl::StatusOr<Route> RoutePlanner::PlanRoute(const geo::Pose2& start, const Eigen::Vector2d& goal) const {
  if (!start.IsFinite()) return absl::InvalidArgumentError("start pose has NaN/Inf");
  if (!goal.allFinite()) return absl::InvalidArgumentError("goal point has NaN/Inf");
  const auto start_rp = index_->Nearest(start.translation());
  const auto goal_rp = index_->Nearest(goal);
  if (!start_rp || !goal_rp) return absl::FailedPreconditionError("road index returned no road point");
  if (start_rp->distance_m > options_.max_start_snap_m) {
    return absl::InvalidArgumentError(
        absl::StrFormat("start %s is %.1f m from the nearest road (limit max_start_snap_m = %.1f m); start on a road",
                        Xy(start.translation()), start_rp->distance_m, options_.max_start_snap_m));
  }
  if (goal_rp->distance_m > options_.max_goal_snap_m) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "goal %s is %.1f m from the nearest road (limit max_goal_snap_m = %.1f m); pick a goal nearer a road", Xy(goal),
        goal_rp->distance_m, options_.max_goal_snap_m));
  }
  const map::RoadEdge& se = graph_->edges[start_rp->edge];
  if (!se.forward && !se.backward) {
    return absl::NotFoundError(absl::StrCat("start is on ", DescribeEdge(*graph_, start_rp->edge),
                                            ", which allows travel in neither direction"));
  }
  const bool heading_forward = std::cos(start.theta() - start_rp->heading) >= 0.0;
  internal::RouteQuery query;
  query.start_edge = start_rp->edge;
  query.start_forward = se.forward && se.backward ? heading_forward : se.forward;
  query.start_station_m = start_rp->station_m;
  query.goal_edge = goal_rp->edge;
  query.goal_station_m = goal_rp->station_m;
  query.goal_point = goal_rp->point;
  query.uturn_at_dead_ends = options_.uturn_at_dead_ends;
  query.max_turn_rad = options_.max_turn_rad;

  const auto found = internal::AStarSearch(*graph_, query);
  if (!found) {
    return absl::NotFoundError(absl::StrCat(
        "no legal route from ", Xy(start_rp->point), " on ", DescribeEdge(*graph_, query.start_edge), " (driving ",
        query.start_forward ? "along" : "against", " its direction) to goal ", Xy(goal_rp->point), " on ",
        DescribeEdge(*graph_, query.goal_edge), ": oneways or missing connections block it",
        options_.uturn_at_dead_ends ? "" : " (U-turns at dead ends are disabled)"));
  }

  std::vector<Eigen::Vector2d> raw;
  const auto& path = found->path;
  for (size_t i = 0; i < path.size(); ++i) {
    const map::RoadEdge& e = graph_->edges[path[i].edge];
    const double from = i == 0 ? query.start_station_m : EntryStation(e, path[i].forward);
    const double to = i + 1 == path.size() ? query.goal_station_m : ExitStation(e, path[i].forward);
    AppendSlice(e, from, to, raw);
  }
  Route route;
  route.polyline = internal::Densify(raw, options_.point_spacing_m);
  route.stations = internal::ArcLengths(route.polyline);
  route.length_m = route.stations.back();
  for (const DirectedEdge& d : path) route.edges.push_back({d.edge, d.forward});
  route.start_station_m = query.start_station_m;
  route.start_snap_m = start_rp->distance_m;
  route.goal_station_m = query.goal_station_m;
  route.goal_on_road = goal_rp->point;
  route.goal_snap_m = goal_rp->distance_m;
  return route;
}

}  // namespace altpilot::planner
