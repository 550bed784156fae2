#include "services/planner/internal/polyline.h"

#include <algorithm>
#include <cmath>

namespace altpilot::planner::internal {
namespace {

constexpr double kDuplicateM = 1e-9;

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

}  // namespace

std::vector<double> ArcLengths(const std::vector<Eigen::Vector2d>& points) {
  std::vector<double> stations;
  stations.reserve(points.size());
  double s = 0.0;
  for (size_t i = 0; i < points.size(); ++i) {
    if (i > 0) s += (points[i] - points[i - 1]).norm();
    stations.push_back(s);
  }
  return stations;
}

std::vector<Eigen::Vector2d> Densify(const std::vector<Eigen::Vector2d>& points, double max_spacing_m) {
  std::vector<Eigen::Vector2d> out;
  for (const Eigen::Vector2d& p : points) {
    if (out.empty()) {
      out.push_back(p);
      continue;
    }
    const Eigen::Vector2d a = out.back();
    const double len = (p - a).norm();
    if (len < kDuplicateM) continue;
    const int pieces = static_cast<int>(std::ceil(len / max_spacing_m - 1e-9));
    for (int k = 1; k < pieces; ++k) out.push_back(a + (p - a) * (static_cast<double>(k) / pieces));
    out.push_back(p);
  }
  return out;
}

PolylinePose PointAtStation(const std::vector<Eigen::Vector2d>& points, const std::vector<double>& stations, double s) {
  if (points.size() == 1) return {points.front(), 0.0};
  s = std::clamp(s, 0.0, stations.back());
  size_t i = std::upper_bound(stations.begin(), stations.end(), s) - stations.begin();
  i = std::clamp<size_t>(i, 1, points.size() - 1);
  // Skip back over zero-length segments so the heading is defined.
  while (i > 1 && stations[i] - stations[i - 1] <= 0.0) --i;
  const Eigen::Vector2d a = points[i - 1], b = points[i];
  const double seg = stations[i] - stations[i - 1];
  const double t = seg > 0 ? std::clamp((s - stations[i - 1]) / seg, 0.0, 1.0) : 0.0;
  return {a + t * (b - a), std::atan2(b.y() - a.y(), b.x() - a.x())};
}

std::optional<PolylineProjection> ProjectOntoPolyline(const std::vector<Eigen::Vector2d>& points,
                                                      const std::vector<double>& stations, const Eigen::Vector2d& query,
                                                      double s_min, double s_max, double heading,
                                                      double heading_weight_m) {
  if (points.empty() || s_min > s_max) return std::nullopt;
  if (points.size() == 1) {
    const double dist = (query - points.front()).norm();
    return PolylineProjection{0.0, points.front(), 0.0, dist, dist};
  }
  std::optional<PolylineProjection> best;
  double best_score = 0.0;
  const bool use_heading = std::isfinite(heading) && heading_weight_m > 0.0;
  for (size_t i = 0; i + 1 < points.size(); ++i) {
    const double a_s = stations[i], b_s = stations[i + 1];
    const double len = b_s - a_s;
    if (len <= 0.0 || b_s < s_min || a_s > s_max) continue;
    const double t_lo = std::max(0.0, (s_min - a_s) / len);
    const double t_hi = std::min(1.0, (s_max - a_s) / len);
    const Eigen::Vector2d a = points[i], ab = points[i + 1] - points[i];
    const double t = std::clamp((query - a).dot(ab) / ab.squaredNorm(), t_lo, t_hi);
    const Eigen::Vector2d q = a + t * ab;
    const double dist = (query - q).norm();
    const double seg_heading = std::atan2(ab.y(), ab.x());
    const double score = use_heading ? dist + heading_weight_m * (1.0 - std::cos(heading - seg_heading)) : dist;
    if (best && score >= best_score) continue;
    const double side = Cross(ab, query - a);
    best = PolylineProjection{a_s + t * len, q, seg_heading, side >= 0 ? dist : -dist, dist};
    best_score = score;
  }
  return best;
}

}  // namespace altpilot::planner::internal
