#include "services/planner/internal/corner_fillets.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "common/geo/se2.h"

namespace altpilot::planner::internal {
namespace {

// Turning angles below this (rad) count as straight.
constexpr double kCollinearRad = 1e-6;
// Points closer than this (m) are the same point.
constexpr double kSamePointM = 1e-6;

// One piece of the rounded path: a straight from `from` to `to`, or an arc about `center`
// starting at `from` and sweeping `sweep` (signed, + = left) with radius `radius`.
struct Piece {
  Eigen::Vector2d from, to, center;
  double radius = 0.0;
  double sweep = 0.0;
  double length = 0.0;
  bool arc = false;

  Eigen::Vector2d At(double s) const {
    if (!arc) return length > 0 ? from + (to - from) * (s / length) : from;
    const double angle = (sweep >= 0 ? 1.0 : -1.0) * s / radius;
    return center + Eigen::Rotation2Dd(angle) * (from - center);
  }
};

double Heading(const Eigen::Vector2d& d) { return std::atan2(d.y(), d.x()); }

}  // namespace

double InterpolateKnots(const std::vector<double>& knots_x, const std::vector<double>& knots_y, double x) {
  if (x <= knots_x.front()) return knots_y.front() + (x - knots_x.front());
  if (x >= knots_x.back()) return knots_y.back() + (x - knots_x.back());
  const size_t i = std::upper_bound(knots_x.begin(), knots_x.end(), x) - knots_x.begin();
  const double span = knots_x[i] - knots_x[i - 1];
  const double f = span > 0 ? (x - knots_x[i - 1]) / span : 0.0;
  return knots_y[i - 1] + f * (knots_y[i] - knots_y[i - 1]);
}

FilletedPath FilletAndSample(const std::vector<Eigen::Vector2d>& vertices, const std::vector<double>& route_stations,
                             double corner_radius_m, double max_corner_rad, double spacing_m) {
  // Drop repeated points, then collinear vertices: densified route points carry no shape.
  std::vector<Eigen::Vector2d> distinct;
  std::vector<double> distinct_s;
  for (size_t i = 0; i < vertices.size(); ++i) {
    if (!distinct.empty() && (vertices[i] - distinct.back()).norm() < kSamePointM) continue;
    distinct.push_back(vertices[i]);
    distinct_s.push_back(route_stations[i]);
  }
  if (distinct.size() < 2) {
    distinct.push_back(distinct.back() + Eigen::Vector2d(spacing_m, 0.0));
    distinct_s.push_back(distinct_s.back() + spacing_m);
  }
  std::vector<Eigen::Vector2d> v{distinct.front()};
  std::vector<double> vs{distinct_s.front()};
  for (size_t i = 1; i + 1 < distinct.size(); ++i) {
    const double turn = geo::WrapAngle(Heading(distinct[i + 1] - distinct[i]) - Heading(distinct[i] - v.back()));
    if (std::abs(turn) < kCollinearRad) continue;
    v.push_back(distinct[i]);
    vs.push_back(distinct_s[i]);
  }
  v.push_back(distinct.back());
  vs.push_back(distinct_s.back());

  // Tangent length of each corner, limited to half of each adjacent segment it shares with
  // another corner (the first and last segments end at the window's cut, not at a corner, so
  // they may be used whole: the fillet must not change as the window slides).
  const int n = static_cast<int>(v.size());
  std::vector<double> tangent(n, 0.0), turn(n, 0.0);
  for (int i = 1; i + 1 < n; ++i) {
    turn[i] = geo::WrapAngle(Heading(v[i + 1] - v[i]) - Heading(v[i] - v[i - 1]));
    if (std::abs(turn[i]) > max_corner_rad) continue;
    const double before = (v[i] - v[i - 1]).norm() * (i == 1 ? 1.0 : 0.5);
    const double after = (v[i + 1] - v[i]).norm() * (i + 2 == n ? 1.0 : 0.5);
    const double limit = std::min(before, after);
    tangent[i] = std::min(corner_radius_m * std::tan(0.5 * std::abs(turn[i])), limit);
  }

  FilletedPath out;
  std::vector<Piece> pieces;
  double path_s = 0.0;
  out.route_knots.push_back(vs.front());
  out.path_knots.push_back(0.0);
  Eigen::Vector2d cursor = v.front();
  for (int i = 1; i < n; ++i) {
    const Eigen::Vector2d u_in = (v[i] - v[i - 1]).normalized();
    const Eigen::Vector2d arc_start = v[i] - tangent[i] * u_in;
    pieces.push_back({cursor, arc_start, Eigen::Vector2d::Zero(), 0.0, 0.0, (arc_start - cursor).norm(), false});
    path_s += pieces.back().length;
    if (tangent[i] <= 0.0) {
      cursor = arc_start;
      continue;
    }
    const Eigen::Vector2d u_out = (v[i + 1] - v[i]).normalized();
    const double radius = tangent[i] / std::tan(0.5 * std::abs(turn[i]));
    const Eigen::Vector2d left(-u_in.y(), u_in.x());
    const Eigen::Vector2d center = arc_start + (turn[i] > 0 ? radius : -radius) * left;
    out.route_knots.push_back(vs[i] - tangent[i]);
    out.path_knots.push_back(path_s);
    pieces.push_back({arc_start, v[i] + tangent[i] * u_out, center, radius, turn[i], radius * std::abs(turn[i]), true});
    path_s += pieces.back().length;
    out.route_knots.push_back(vs[i] + tangent[i]);
    out.path_knots.push_back(path_s);
    cursor = pieces.back().to;
  }
  out.route_knots.push_back(vs.back());
  out.path_knots.push_back(path_s);

  const int count = std::max(2, static_cast<int>(std::ceil(path_s / spacing_m - 1e-9)) + 1);
  out.samples.reserve(count);
  size_t piece = 0;
  double piece_start = 0.0;
  for (int k = 0; k < count; ++k) {
    const double s = std::min(k * spacing_m, path_s);
    while (piece + 1 < pieces.size() && s > piece_start + pieces[piece].length) piece_start += pieces[piece++].length;
    out.samples.push_back(pieces[piece].At(std::clamp(s - piece_start, 0.0, pieces[piece].length)));
  }
  return out;
}

}  // namespace altpilot::planner::internal
