#ifndef ALTPILOT_SERVICES_PLANNER_INTERNAL_REFERENCE_LINE_H_
#define ALTPILOT_SERVICES_PLANNER_INTERNAL_REFERENCE_LINE_H_

#include <optional>
#include <vector>

#include <Eigen/Core>

// The smooth reference line of the Frenet planner, built from a window of the route polyline.
// Route polylines follow OSM centerlines and kink at every OSM node and intersection; a Frenet
// frame needs a continuous heading and a bounded curvature. So the window's corners are rounded by
// circular fillets (corner_fillets.h), resampled, and smoothed by short moving averages that blend
// the curvature steps where fillets meet straights.
namespace altpilot::planner::internal {

struct ReferenceLineOptions {
  double spacing_m = 0.5;               // resampling step (m, > 0)
  double corner_radius_m = 6.0;         // fillet radius at corners (less where segments are short)
  double max_corner_rad = 2.6;          // sharper corners (near-reversals) are left unrounded
  double smoothing_half_width_m = 2.0;  // half-width of each moving average (m, >= 0)
  int smoothing_passes = 2;             // box averages applied in turn (2 ≈ a triangle kernel)
};

struct ReferencePoint {
  Eigen::Vector2d point = Eigen::Vector2d::Zero();
  double heading = 0.0;
  double curvature = 0.0;   // dθ/ds (1/m)
  double dcurvature = 0.0;  // dκ/ds (1/m²)
};

struct FrenetPoint {
  double s = 0.0;
  double d = 0.0;  // + = left of the line
};

class ReferenceLine {
 public:
  // The route polyline (points, stations) between route stations s_begin and s_end, continued
  // straight along the first / last segment beyond the polyline's ends, with its corners filleted,
  // resampled every spacing, smoothed and re-parameterized by arc length. The averaging window
  // shrinks symmetrically at the window ends, so the end samples stay put and straight lines stay
  // straight. A polyline without two distinct points runs along `fallback_heading`.
  // Precondition: s_end > s_begin.
  static ReferenceLine Build(const std::vector<Eigen::Vector2d>& points, const std::vector<double>& stations,
                             double s_begin, double s_end, double fallback_heading,
                             const ReferenceLineOptions& options);

  // State at arc length s; beyond the ends the line continues straight (curvature 0).
  ReferencePoint At(double s) const;
  // Nearest point with station in [s_min, s_max]; nullopt when that range misses the line.
  std::optional<FrenetPoint> Project(const Eigen::Vector2d& p, double s_min, double s_max) const;
  Eigen::Vector2d ToCartesian(double s, double d) const;
  // The arc length on this line that corresponds to route station `route_s` (straight stretches
  // one to one, fillets proportionally; slope 1 beyond the window).
  double FromRouteStation(double route_s) const;

  double length() const { return stations_.back(); }

 private:
  std::vector<Eigen::Vector2d> points_;
  std::vector<double> stations_, headings_, curvatures_, dcurvatures_;
  std::vector<double> route_knots_, path_knots_;  // route station → filleted path arc length
  double spacing_ = 1.0;
};

}  // namespace altpilot::planner::internal

#endif  // ALTPILOT_SERVICES_PLANNER_INTERNAL_REFERENCE_LINE_H_
