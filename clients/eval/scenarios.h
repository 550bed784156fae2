#ifndef ALTPILOT_CLIENTS_EVAL_SCENARIOS_H_
#define ALTPILOT_CLIENTS_EVAL_SCENARIOS_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "absl/status/statusor.h"
#include "common/geo/se2.h"
#include "services/map/road_map.h"

// Start/goal pairs of an evaluation on one map, from a seed: routes of a few hundred meters through
// several intersections, goals classified near / not near an intersection (docs/evaluation.md).
namespace altpilot::eval {

struct ScenarioOptions {
  double min_route_m = 300;   // route length bounds (m)
  double max_route_m = 900;
  int min_intersections = 2;  // intersections the route passes through
  double near_intersection_m = 30;  // a goal this close to an intersection is "near"
  int candidates = 400;       // seeded road poses tried as starts and as goals
};

struct Scenario {
  geo::Pose2 start;                   // true map frame, on the centerline, legal heading
  Eigen::Vector2d goal = Eigen::Vector2d::Zero();  // on the road
  std::vector<Eigen::Vector2d> route; // the planned route (true map), start → goal
  double route_length_m = 0;
  int intersections = 0;              // passed through on the route
  double goal_to_intersection_m = 0;
  std::string goal_category;          // kNearIntersection | kNotNearIntersection
};

// `count` scenarios, alternating not-near and near goals where the map has both; the same map and
// seed give the same scenarios. INVALID_ARGUMENT for bad options; NOT_FOUND when the map has no
// route meeting the bounds (the message says what was found).
absl::StatusOr<std::vector<Scenario>> MakeScenarios(std::shared_ptr<const map::RoadMap> map, int count, uint64_t seed,
                                                    const ScenarioOptions& options = {});

// Distance from `p` to the nearest intersection (node of degree ≥ 3); infinity when there is none.
double DistanceToIntersection(const map::RoadGraph& graph, const Eigen::Vector2d& p);

}  // namespace altpilot::eval

#endif  // ALTPILOT_CLIENTS_EVAL_SCENARIOS_H_
