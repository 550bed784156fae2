#ifndef ALTPILOT_SERVICES_PLANNER_INTERNAL_POLYLINE_H_
#define ALTPILOT_SERVICES_PLANNER_INTERNAL_POLYLINE_H_

#include <cmath>
#include <optional>
#include <vector>

#include <Eigen/Core>

// Pure geometry on polylines parameterized by arc length (stations[i] = length up to point i).
namespace altpilot::planner::internal {

// Cumulative arc length of `points` (first entry 0).
std::vector<double> ArcLengths(const std::vector<Eigen::Vector2d>& points);

// `points` with consecutive duplicates (closer than 1e-9 m) removed and extra points inserted so
// that no gap exceeds `max_spacing_m` (> 0).
std::vector<Eigen::Vector2d> Densify(const std::vector<Eigen::Vector2d>& points, double max_spacing_m);

struct PolylinePose {
  Eigen::Vector2d point = Eigen::Vector2d::Zero();
  double heading = 0.0;  // direction of the segment containing the point
};

// The point at station `s`, clamped to [0, length]. Precondition: points non-empty, stations of
// the same size and non-decreasing.
PolylinePose PointAtStation(const std::vector<Eigen::Vector2d>& points, const std::vector<double>& stations, double s);

struct PolylineProjection {
  double station_m = 0.0;
  Eigen::Vector2d point = Eigen::Vector2d::Zero();
  double heading = 0.0;
  double lateral_m = 0.0;  // signed: + when the query is left of the polyline
  double distance_m = 0.0;
};

// Closest point of the part of the polyline with station in [s_min, s_max]; nullopt when that part
// is empty. A single-point polyline projects onto its point (heading 0). With a finite `heading`,
// segments are ranked by distance + heading_weight_m·(1 − cos(heading − segment heading)), so where
// the polyline runs over itself in opposite directions the leg driven in `heading` wins.
std::optional<PolylineProjection> ProjectOntoPolyline(const std::vector<Eigen::Vector2d>& points,
                                                      const std::vector<double>& stations, const Eigen::Vector2d& query,
                                                      double s_min, double s_max, double heading = NAN,
                                                      double heading_weight_m = 0.0);

}  // namespace altpilot::planner::internal

#endif  // ALTPILOT_SERVICES_PLANNER_INTERNAL_POLYLINE_H_
