#include "services/planner/internal/reference_line.h"

#include <algorithm>
#include <cmath>

#include "common/geo/se2.h"
#include "services/planner/internal/corner_fillets.h"
#include "services/planner/internal/polyline.h"

namespace altpilot::planner::internal {
namespace {

Eigen::Vector2d Unit(double heading) { return {std::cos(heading), std::sin(heading)}; }

// The route point at station s, continued straight beyond the polyline's ends.
Eigen::Vector2d Extrapolated(const std::vector<Eigen::Vector2d>& points, const std::vector<double>& stations, double s,
                             double fallback_heading) {
  const double length = stations.back();
  if (points.size() < 2 || length <= 0.0) return points.front() + s * Unit(fallback_heading);
  const double clamped = std::clamp(s, 0.0, length);
  const PolylinePose p = PointAtStation(points, stations, clamped);
  return p.point + (s - clamped) * Unit(p.heading);
}

// One centred moving average; the half-width shrinks near the ends to stay symmetric.
std::vector<Eigen::Vector2d> BoxAverage(const std::vector<Eigen::Vector2d>& in, int half_width) {
  const int n = static_cast<int>(in.size());
  std::vector<Eigen::Vector2d> prefix(n + 1, Eigen::Vector2d::Zero());
  for (int i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + in[i];
  std::vector<Eigen::Vector2d> out(n);
  for (int i = 0; i < n; ++i) {
    const int k = std::min({half_width, i, n - 1 - i});
    out[i] = (prefix[i + k + 1] - prefix[i - k]) / (2.0 * k + 1.0);
  }
  return out;
}

// Central differences of `values` over `stations` (one-sided at the ends); `angles` wraps the
// differences.
std::vector<double> Derivative(const std::vector<double>& values, const std::vector<double>& stations, bool angles) {
  const int n = static_cast<int>(values.size());
  std::vector<double> out(n, 0.0);
  if (n < 2) return out;
  for (int i = 0; i < n; ++i) {
    const int a = std::max(0, i - 1), b = std::min(n - 1, i + 1);
    const double ds = stations[b] - stations[a];
    double dv = values[b] - values[a];
    if (angles) dv = geo::WrapAngle(dv);
    out[i] = ds > 0 ? dv / ds : 0.0;
  }
  return out;
}

}  // namespace

ReferenceLine ReferenceLine::Build(const std::vector<Eigen::Vector2d>& points, const std::vector<double>& stations,
                                   double s_begin, double s_end, double fallback_heading,
                                   const ReferenceLineOptions& options) {
  // The window of the route as vertices with their route stations.
  std::vector<Eigen::Vector2d> vertices{Extrapolated(points, stations, s_begin, fallback_heading)};
  std::vector<double> vertex_stations{s_begin};
  for (size_t i = 0; i < points.size(); ++i) {
    if (stations[i] <= s_begin || stations[i] >= s_end || (points[i] - vertices.back()).norm() < 1e-9) continue;
    vertices.push_back(points[i]);
    vertex_stations.push_back(stations[i]);
  }
  vertices.push_back(Extrapolated(points, stations, s_end, fallback_heading));
  vertex_stations.push_back(s_end);
  FilletedPath path =
      FilletAndSample(vertices, vertex_stations, options.corner_radius_m, options.max_corner_rad, options.spacing_m);

  ReferenceLine line;
  line.spacing_ = options.spacing_m;
  line.route_knots_ = std::move(path.route_knots);
  line.path_knots_ = std::move(path.path_knots);
  std::vector<Eigen::Vector2d> samples = std::move(path.samples);
  const int n = static_cast<int>(samples.size());
  const int half_width = static_cast<int>(std::lround(options.smoothing_half_width_m / options.spacing_m));
  for (int pass = 0; pass < options.smoothing_passes && half_width > 0; ++pass)
    samples = BoxAverage(samples, half_width);
  line.points_ = std::move(samples);
  line.stations_ = ArcLengths(line.points_);
  line.headings_.resize(n);
  for (int i = 0; i < n; ++i) {
    const int a = std::max(0, i - 1), b = std::min(n - 1, i + 1);
    const Eigen::Vector2d d = line.points_[b] - line.points_[a];
    line.headings_[i] = d.squaredNorm() > 0 ? std::atan2(d.y(), d.x()) : fallback_heading;
  }
  line.curvatures_ = Derivative(line.headings_, line.stations_, true);
  line.dcurvatures_ = Derivative(line.curvatures_, line.stations_, false);
  return line;
}

ReferencePoint ReferenceLine::At(double s) const {
  const int n = static_cast<int>(points_.size());
  if (s <= 0.0 || s >= length()) {
    const int i = s <= 0.0 ? 0 : n - 1;
    const double beyond = s - stations_[i];
    return {points_[i] + beyond * Unit(headings_[i]), headings_[i], 0.0, 0.0};
  }
  const int i = std::clamp(
      static_cast<int>(std::upper_bound(stations_.begin(), stations_.end(), s) - stations_.begin()), 1, n - 1);
  const double seg = stations_[i] - stations_[i - 1];
  const double t = seg > 0 ? (s - stations_[i - 1]) / seg : 0.0;
  ReferencePoint r;
  r.point = points_[i - 1] + t * (points_[i] - points_[i - 1]);
  r.heading = geo::WrapAngle(headings_[i - 1] + t * geo::WrapAngle(headings_[i] - headings_[i - 1]));
  r.curvature = curvatures_[i - 1] + t * (curvatures_[i] - curvatures_[i - 1]);
  r.dcurvature = dcurvatures_[i - 1] + t * (dcurvatures_[i] - dcurvatures_[i - 1]);
  return r;
}

std::optional<FrenetPoint> ReferenceLine::Project(const Eigen::Vector2d& p, double s_min, double s_max) const {
  const auto proj = ProjectOntoPolyline(points_, stations_, p, s_min, s_max);
  if (!proj) return std::nullopt;
  return FrenetPoint{proj->station_m, proj->lateral_m};
}

Eigen::Vector2d ReferenceLine::ToCartesian(double s, double d) const {
  const ReferencePoint r = At(s);
  return r.point + d * Eigen::Vector2d(-std::sin(r.heading), std::cos(r.heading));
}

double ReferenceLine::FromRouteStation(double route_s) const {
  // Route station → arc length on the filleted path → sample index → arc length after smoothing.
  // Samples sit every spacing along the filleted path, the last one at its end.
  const double path_s = InterpolateKnots(route_knots_, path_knots_, route_s);
  const double path_length = path_knots_.back();
  const int n = static_cast<int>(points_.size());
  if (path_s <= 0) return path_s;
  if (path_s >= path_length) return length() + (path_s - path_length);
  const int i = std::min(static_cast<int>(path_s / spacing_), n - 2);
  const double from = i * spacing_, to = std::min((i + 1) * spacing_, path_length);
  const double f = to > from ? (path_s - from) / (to - from) : 0.0;
  return stations_[i] + f * (stations_[i + 1] - stations_[i]);
}

}  // namespace altpilot::planner::internal
