#ifndef ALTPILOT_SERVICES_PLANNER_FREE_ARCS_H_
#define ALTPILOT_SERVICES_PLANNER_FREE_ARCS_H_

#include <optional>

#include "absl/status/status.h"
#include "common/geo/se2.h"
#include "services/planner/planner_types.h"

// The slow way on when there is no plan to follow: arcs of constant curvature from the car,
// each swept with the body's footprint through the clearance map (perception's ESDF), the one
// that stays clear and comes nearest a target point is driven. The creep while localizing uses it
// (the target is the road's middle ahead, from perception alone): it does not drive into what
// perception sees, whatever the target says. The planner's fallback, when no Frenet candidate is
// feasible, keeps to the route's centerline instead (planner/server/route_session.cc): perception
// sees any flat open ground as road, and arcs aimed at the route took a car that entered a corner
// wide into an open area beside the road, where the estimate followed the perceived road off the map.
namespace altpilot::planner {

struct ArcOptions {
  // The body, from the rear axle: its length ahead of the axle and behind it, and its width. Its
  // outline is sampled every outline_step_m (at most), each point needing clearance margin_m
  // (at least half the step, so nothing slips between two points).
  double front_m = 3.65;
  double rear_m = 0.95;
  double width_m = 1.85;
  double outline_step_m = 0.25;
  double margin_m = 0.2;
  // An outline point already closer than margin_m where the car stands is blocked only where it
  // comes closer than that by more than this (the grid's cells make a straight run jitter).
  double start_tolerance_m = 0.15;
  double max_curvature_1_m = 0.2;  // the tightest arc: tan(max steer) / wheelbase
  int arcs = 41;                   // curvatures sampled evenly over [−max, max] (odd: straight is one)
  double length_m = 10.0;          // each arc is swept this far (m)
  double step_m = 0.25;
  double lookahead_m = 6.0;  // the arc's point this far along (or at its free end) is compared with the target
  double min_free_m = 1.5;   // an arc clear for less than this is not driven
  // Cost: the target's miss (m) + w_free·(length − free)/length + w_clearance·(shortfall of the
  // arc's least clearance below margin + comfort_m).
  double w_free = 2.0;
  double w_clearance = 2.0;
  double comfort_m = 0.5;
};

absl::Status ValidateArcOptions(const ArcOptions& options);

struct Arc {
  double curvature_1_m = 0.0;
  double free_m = 0.0;           // swept clear this far (length_m when clear all the way)
  double min_clearance_m = 0.0;  // least clearance of an outline point over the free part
  double miss_m = 0.0;           // distance of its look-ahead point (at most its free end) from the target
  double cost = 0.0;
};

// The cheapest arc from `pose` that is clear for at least min_free_m, or none. An outline point is
// blocked where its clearance is below margin_m and below its clearance at the start (a car that
// already stands too close may still drive away: see start_tolerance_m). Unknown (NaN) clearance counts as clear: the
// grid ends there. A null `clearance` blocks nothing. Precondition: valid options.
std::optional<Arc> ChooseArc(const geo::Pose2& pose, const ClearanceFn& clearance, const Eigen::Vector2d& target,
                             const ArcOptions& options);

// The speed the arc allows: `speed_m_s`, braked at decel_m_s2 to stop stop_short_m before its
// free end (an arc clear all the way: no braking).
double ArcSpeed(const Arc& arc, double speed_m_s, double decel_m_s2, double stop_short_m, const ArcOptions& options);

}  // namespace altpilot::planner

#endif  // ALTPILOT_SERVICES_PLANNER_FREE_ARCS_H_
