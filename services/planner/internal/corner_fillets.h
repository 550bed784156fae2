#ifndef ALTPILOT_SERVICES_PLANNER_INTERNAL_CORNER_FILLETS_H_
#define ALTPILOT_SERVICES_PLANNER_INTERNAL_CORNER_FILLETS_H_

#include <vector>

#include <Eigen/Core>

// Corner rounding for route centerlines. OSM centerlines meet at intersections at sharp angles; a
// circular fillet of the largest radius the neighbouring segments allow is the tightest-cutting
// drivable replacement (it cuts a 90° corner by R·(√2 − 1), against ~1.5× that for a moving
// average of the same peak curvature).
namespace altpilot::planner::internal {

struct FilletedPath {
  std::vector<Eigen::Vector2d> samples;  // equally spaced along the rounded path, both ends included
  // Knots of the monotone map from route station to arc length along the rounded path (straight
  // stretches map one to one, each fillet maps its two tangent lengths onto its arc).
  std::vector<double> route_knots;
  std::vector<double> path_knots;
};

// `vertices` (with their route stations) with repeated and collinear vertices dropped and every
// remaining corner replaced by a circular arc of radius corner_radius_m, or smaller where a
// tangent length would exceed half of a segment between two corners (or the whole first / last
// segment, which end at the window's cut); corners of more than max_corner_rad stay sharp
// (turning back on the road is not drivable either way). Sampled every spacing_m.
// Preconditions: at least one vertex (a single point is continued along +x), spacing > 0.
FilletedPath FilletAndSample(const std::vector<Eigen::Vector2d>& vertices, const std::vector<double>& route_stations,
                             double corner_radius_m, double max_corner_rad, double spacing_m);

// Piecewise-linear interpolation in (knots_x, knots_y), extended with slope 1 beyond the ends.
double InterpolateKnots(const std::vector<double>& knots_x, const std::vector<double>& knots_y, double x);

}  // namespace altpilot::planner::internal

#endif  // ALTPILOT_SERVICES_PLANNER_INTERNAL_CORNER_FILLETS_H_
