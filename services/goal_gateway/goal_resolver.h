#ifndef ALTPILOT_SERVICES_GOAL_GATEWAY_GOAL_RESOLVER_H_
#define ALTPILOT_SERVICES_GOAL_GATEWAY_GOAL_RESOLVER_H_

#include <memory>

#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "services/goal_gateway/goal_text_parser.h"
#include "services/goal_gateway/goal_types.h"
#include "services/goal_gateway/goal_world.h"
#include "services/planner/route_planner.h"

namespace altpilot::goal_gateway {

struct ResolverOptions {
  // How many landmarks the semantic search returns before ranking (> 0).
  int search_k = 64;
  // Below this cosine similarity nothing matches: NOT_FOUND with the closest candidates, never a
  // goal the rider did not ask for. In [0, 1].
  float min_score = 0.2f;
  // When the parser recognized a need ("intent:…" rules: the description is the kind of place
  // that meets it), another kind must score at least this to stand in for it; below, the answer
  // is NOT_FOUND naming the kind that is missing from the map ("my kid has a fever" on a map
  // without a doctor must not drive to a post office). In [min_score, 1].
  float intent_min_score = 0.45f;
  // A word group tried because the description matched nothing (ParsedGoal::alternatives) must
  // score at least this: it is a guess at what the request names. In [min_score, 1].
  float fallback_min_score = 0.3f;
  // Landmarks within this much of the best score are near-ties, decided by route distance from the
  // rider when `from` is given (in [0, 1]).
  float tie_margin = 0.02f;
  // The best landmark of another kind of place within this much of the chosen one: ambiguous —
  // unless the two kinds mean the same (KindSimilarity at least same_kind_similarity: "atm" and
  // "cash machine"), which is no choice to put to the rider.
  float ambiguity_margin = 0.05f;
  float same_kind_similarity = 0.8f;
  // Candidates returned (> 0), and routes planned at most per request (> 0).
  int max_candidates = 5;
  int max_route_checks = 16;
  // A goal point farther than this from any road cannot be driven to (m, > 0). A landmark farther
  // than this is still a goal (a memorial in a park): the car stops at the road point nearest to
  // it and the answer gives the walk; among near-ties, one this far loses to one closer to a road.
  double max_snap_m = 30.0;
  // A landmark farther than this from any road is not a goal (m, >= max_snap_m): when the best
  // kind of place is only that far away, the answer is NOT_FOUND saying so, never another kind.
  double max_walk_m = 500.0;
  // Text longer than this is refused before parsing (characters, > 0).
  size_t max_text_chars = 500;
};

absl::Status ValidateResolverOptions(const ResolverOptions& options);

// A request → the place the car will go. Text: parser → description → semantic search → near-ties
// by route distance → ambiguity check. Points: projected, checked against the map, snapped to the
// road. Thread-safe (routes are planned on a planner cached per loaded map).
class GoalResolver {
 public:
  static absl::StatusOr<std::unique_ptr<GoalResolver>> Create(GoalWorld* world, const GoalTextParser* parser,
                                                              const ResolverOptions& options);

  // INVALID_ARGUMENT for a request that is not exactly one goal, empty or oversized text, NaN or
  // out-of-range coordinates, a point off the map or too far from a road; NOT_FOUND when no
  // landmark matches the text (the message names the closest ones) or for an unknown landmark_id.
  absl::StatusOr<Resolution> Resolve(const GoalRequest& request) const;

 private:
  GoalResolver(GoalWorld* world, const GoalTextParser* parser, const ResolverOptions& options)
      : world_(world), parser_(parser), options_(options) {}
  absl::StatusOr<std::shared_ptr<const planner::RoutePlanner>> Planner(const std::shared_ptr<const map::RoadMap>& m) const;
  absl::StatusOr<Resolution> ResolveText(const GoalRequest& request, const std::shared_ptr<const map::RoadMap>& m) const;
  absl::StatusOr<Resolution> ResolvePoint(const Eigen::Vector2d& xy, const map::RoadMap& m, Resolution r) const;
  // Route length from `from` (any direction the road allows) to `to`, or -1 when there is none.
  double RouteLength(const planner::RoutePlanner& planner, const map::RoadMap& m, const Eigen::Vector2d& from,
                     const Eigen::Vector2d& to) const;

  GoalWorld* world_;
  const GoalTextParser* parser_;
  const ResolverOptions options_;
  mutable absl::Mutex mu_;
  mutable std::shared_ptr<const map::RoadMap> planned_map_ ABSL_GUARDED_BY(mu_);
  mutable std::shared_ptr<const planner::RoutePlanner> planner_ ABSL_GUARDED_BY(mu_);
};

}  // namespace altpilot::goal_gateway

#endif  // ALTPILOT_SERVICES_GOAL_GATEWAY_GOAL_RESOLVER_H_
