#include "clients/eval/scenarios.h"

#include <cmath>
#include <limits>

#include "absl/strings/str_cat.h"
#include "clients/eval/eval_types.h"
#include "services/planner/route_planner.h"

namespace altpilot::eval {
namespace {

// The centerline point nearest to `p`, heading the legal way closest to p's heading.
std::optional<geo::Pose2> OnCenterline(const map::RoadMap& m, const geo::Pose2& p) {
  auto rp = m.index().Nearest(p.translation());
  if (!rp) return std::nullopt;
  const map::RoadEdge& e = m.graph().edges[rp->edge];
  const bool along = std::cos(rp->heading - p.theta()) >= 0;
  if (along ? e.forward : !e.backward) return geo::Pose2(rp->point, rp->heading);
  return geo::Pose2(rp->point, rp->heading + M_PI);
}

int IntersectionsPassed(const map::RoadGraph& g, const planner::Route& route) {
  int n = 0;
  for (size_t i = 0; i + 1 < route.edges.size(); ++i) {
    const map::RoadEdge& e = g.edges[route.edges[i].edge];
    n += g.nodes[route.edges[i].forward ? e.to : e.from].degree >= 3;
  }
  return n;
}

}  // namespace

double DistanceToIntersection(const map::RoadGraph& graph, const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const map::RoadNode& n : graph.nodes) {
    if (n.degree >= 3) best = std::min(best, (n.position - p).norm());
  }
  return best;
}

absl::StatusOr<std::vector<Scenario>> MakeScenarios(std::shared_ptr<const map::RoadMap> map, int count, uint64_t seed,
                                                    const ScenarioOptions& options) {
  if (map == nullptr) return absl::InvalidArgumentError("no map");
  if (count < 1) return absl::InvalidArgumentError(absl::StrCat("scenario count ", count, " must be at least 1"));
  if (!(options.min_route_m > 0) || !(options.max_route_m >= options.min_route_m)) {
    return absl::InvalidArgumentError("route bounds must satisfy 0 < min_route_m <= max_route_m");
  }
  if (options.candidates < 1) return absl::InvalidArgumentError("candidates must be at least 1");
  planner::RoutePlannerOptions ro;
  ro.uturn_at_dead_ends = false;  // as the planner service drives: forward only
  auto routes = planner::RoutePlanner::Create(map, ro);
  if (!routes.ok()) return routes.status();
  const map::RoadMap& m = *map;
  const auto starts = m.SamplePoses(options.candidates, seed, false);
  const auto goals = m.SamplePoses(options.candidates, seed ^ 0x9e3779b97f4a7c15ULL, false);

  std::vector<Scenario> out;
  double longest = 0;
  int most_intersections = 0;
  // Two passes: first insist on the wanted goal category (alternating), then take either.
  for (int pass = 0; pass < 2 && static_cast<int>(out.size()) < count; ++pass) {
    for (size_t i = 0; i < starts.size() && static_cast<int>(out.size()) < count; ++i) {
      auto start = OnCenterline(m, starts[i]);
      auto goal = OnCenterline(m, goals[(i * 7 + out.size()) % goals.size()]);
      if (!start || !goal) continue;
      auto route = routes->PlanRoute(*start, goal->translation());
      if (!route.ok()) continue;
      const int crossings = IntersectionsPassed(m.graph(), *route);
      longest = std::max(longest, route->length_m);
      most_intersections = std::max(most_intersections, crossings);
      if (route->length_m < options.min_route_m || route->length_m > options.max_route_m) continue;
      if (crossings < options.min_intersections) continue;
      Scenario s;
      s.start = *start;
      s.goal = route->goal_on_road;
      s.route = route->polyline;
      s.route_length_m = route->length_m;
      s.intersections = crossings;
      s.goal_to_intersection_m = DistanceToIntersection(m.graph(), s.goal);
      s.goal_category = s.goal_to_intersection_m <= options.near_intersection_m ? kNearIntersection
                                                                                 : kNotNearIntersection;
      const char* wanted = out.size() % 2 == 0 ? kNotNearIntersection : kNearIntersection;
      if (pass == 0 && s.goal_category != wanted) continue;
      bool repeat = false;
      for (const Scenario& o : out) repeat |= (o.start.translation() - s.start.translation()).norm() < 1.0;
      if (!repeat) out.push_back(std::move(s));
    }
  }
  if (out.empty()) {
    return absl::NotFoundError(absl::StrCat(m.path(), ": no route of ", options.min_route_m, "–", options.max_route_m,
                                            " m through ", options.min_intersections,
                                            " intersections found (longest route tried ", longest,
                                            " m, most intersections ", most_intersections, ")"));
  }
  return out;
}

}  // namespace altpilot::eval
