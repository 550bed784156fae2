#ifndef ALTPILOT_SERVICES_PLANNER_ROUTE_WINDOW_H_
#define ALTPILOT_SERVICES_PLANNER_ROUTE_WINDOW_H_

#include <vector>

#include <Eigen/Core>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "common/geo/se2.h"
#include "services/planner/route_planner.h"

// Progress of the car along its route and the window of the route just ahead of it.
namespace altpilot::planner {

struct RouteTrackerOptions {
  // Each update projects the pose only onto the route stations within
  // [last s − search_behind_m, last s + search_ahead_m], so where a route passes the same place
  // twice (loops, out-and-back at dead ends) progress does not jump. The ahead window must cover
  // the distance driven between updates (m, >= 0 / > 0).
  double search_behind_m = 5.0;
  double search_ahead_m = 25.0;
  // Inside the window a route point whose direction disagrees with the pose heading counts as this
  // much farther per unit of (1 − cos Δheading), so on an out-and-back stretch the leg being driven
  // wins (m, >= 0).
  double heading_weight_m = 2.0;
  // Default window returned by Waypoints(s) (m, > 0).
  double lookahead_m = 15.0;
  double waypoint_spacing_m = 1.0;
};

absl::Status ValidateRouteTrackerOptions(const RouteTrackerOptions& options);

struct RouteProgress {
  double station_m = 0.0;          // arc length along the route polyline
  double cross_track_m = 0.0;      // signed distance of the pose from the route, + = left of it
  double heading_error_rad = 0.0;  // pose heading − route heading there, wrapped to [-pi, pi)
  double remaining_m = 0.0;        // route length − station
  Eigen::Vector2d closest_point = Eigen::Vector2d::Zero();
};

// Not thread-safe: one tracker per car. The route is copied in and never changes.
class RouteTracker {
 public:
  // INVALID_ARGUMENT for invalid options or a route without points or with stations that do not
  // match its polyline.
  static absl::StatusOr<RouteTracker> Create(Route route, const RouteTrackerOptions& options = {});

  // Projects `pose` (map frame) onto the route near the last station (the route start before the
  // first update) and remembers the result. INVALID_ARGUMENT for a non-finite pose (state kept).
  absl::StatusOr<RouteProgress> Update(const geo::Pose2& pose);

  // Route points from station s (clamped to the route) every spacing up to min(s + lookahead,
  // route end), that last point included. Uses the options' lookahead and spacing.
  std::vector<Eigen::Vector2d> Waypoints(double s) const;
  // Same with an explicit window; lookahead <= 0 or spacing <= 0 (or NaN) give only the point at s.
  std::vector<Eigen::Vector2d> Waypoints(double s, double lookahead_m, double spacing_m) const;

  const Route& route() const { return route_; }
  double station() const { return station_; }

 private:
  RouteTracker(Route route, const RouteTrackerOptions& options) : route_(std::move(route)), options_(options) {}

  Route route_;
  RouteTrackerOptions options_;
  double station_ = 0.0;
};

}  // namespace altpilot::planner

#endif  // ALTPILOT_SERVICES_PLANNER_ROUTE_WINDOW_H_
