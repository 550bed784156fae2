#include "services/planner/free_arcs.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "absl/strings/str_cat.h"

namespace altpilot::planner {
namespace {

// The pose `s` along the arc of curvature `k` from `pose`.
geo::Pose2 Along(const geo::Pose2& pose, double k, double s) {
  if (std::abs(k) < 1e-9) return pose * geo::Pose2(s, 0.0, 0.0);
  return pose * geo::Pose2(std::sin(k * s) / k, (1.0 - std::cos(k * s)) / k, k * s);
}

// Points on the body's outline (rear-axle frame), at most step_m apart.
std::vector<Eigen::Vector2d> Outline(const ArcOptions& o) {
  std::vector<Eigen::Vector2d> points;
  const double half = 0.5 * o.width_m, length = o.front_m + o.rear_m;
  const int along = std::max(1, static_cast<int>(std::ceil(length / o.outline_step_m)));
  const int across = std::max(1, static_cast<int>(std::ceil(o.width_m / o.outline_step_m)));
  for (int i = 0; i <= along; ++i) {
    const double x = -o.rear_m + length * i / along;
    points.emplace_back(x, half);
    points.emplace_back(x, -half);
  }
  for (int j = 1; j < across; ++j) {
    const double y = -half + o.width_m * j / across;
    points.emplace_back(o.front_m, y);
    points.emplace_back(-o.rear_m, y);
  }
  return points;
}

}  // namespace

absl::Status ValidateArcOptions(const ArcOptions& o) {
  const auto positive = [](const char* name, double v) {
    return std::isfinite(v) && v > 0 ? absl::OkStatus()
                                     : absl::InvalidArgumentError(absl::StrCat("arc option ", name, " = ", v, " must be > 0"));
  };
  for (const auto& [name, v] : {std::pair{"front_m", o.front_m}, {"width_m", o.width_m},
                                {"max_curvature_1_m", o.max_curvature_1_m}, {"length_m", o.length_m},
                                {"step_m", o.step_m}, {"lookahead_m", o.lookahead_m},
                                {"outline_step_m", o.outline_step_m}}) {
    if (auto s = positive(name, v); !s.ok()) return s;
  }
  for (const auto& [name, v] : {std::pair{"rear_m", o.rear_m}, {"margin_m", o.margin_m},
                                {"min_free_m", o.min_free_m}, {"w_free", o.w_free},
                                {"w_clearance", o.w_clearance}, {"comfort_m", o.comfort_m},
                                {"start_tolerance_m", o.start_tolerance_m}}) {
    if (!(std::isfinite(v) && v >= 0)) {
      return absl::InvalidArgumentError(absl::StrCat("arc option ", name, " = ", v, " must be >= 0"));
    }
  }
  if (o.arcs < 1 || o.arcs > 201) return absl::InvalidArgumentError("arc option arcs must be in [1, 201]");
  if (o.step_m > o.length_m) return absl::InvalidArgumentError("arc option step_m must not exceed length_m");
  return absl::OkStatus();
}

std::optional<Arc> ChooseArc(const geo::Pose2& pose, const ClearanceFn& clearance, const Eigen::Vector2d& target,
                             const ArcOptions& o) {
  const std::vector<Eigen::Vector2d> outline = Outline(o);
  // Each outline point's clearance where the car stands now.
  std::vector<double> start(outline.size(), std::numeric_limits<double>::infinity());
  if (clearance) {
    for (size_t i = 0; i < outline.size(); ++i) {
      const double c = clearance(pose * outline[i]);
      if (std::isfinite(c)) start[i] = c;
    }
  }
  std::optional<Arc> best;
  for (int a = 0; a < o.arcs; ++a) {
    Arc arc;
    arc.curvature_1_m = o.arcs == 1 ? 0.0 : o.max_curvature_1_m * (-1.0 + 2.0 * a / (o.arcs - 1));
    arc.free_m = o.length_m;
    arc.min_clearance_m = std::numeric_limits<double>::infinity();
    if (clearance) {
      for (double s = o.step_m; s <= o.length_m + 1e-9; s += o.step_m) {
        const geo::Pose2 p = Along(pose, arc.curvature_1_m, s);
        bool blocked = false;
        for (size_t i = 0; i < outline.size() && !blocked; ++i) {
          const double c = clearance(p * outline[i]);
          if (std::isnan(c)) continue;
          if (c < o.margin_m && c < start[i] - o.start_tolerance_m) {
            blocked = true;
          } else {
            arc.min_clearance_m = std::min(arc.min_clearance_m, c);
          }
        }
        if (blocked) {
          arc.free_m = s - o.step_m;
          break;
        }
      }
    }
    if (arc.free_m < o.min_free_m) continue;
    // Judged where the arc can take the car: a blocked arc is no nearer the target than its end.
    arc.miss_m = (Along(pose, arc.curvature_1_m, std::min(o.lookahead_m, arc.free_m)).translation() - target).norm();
    const double shortfall =
        std::isfinite(arc.min_clearance_m) ? std::max(0.0, o.margin_m + o.comfort_m - arc.min_clearance_m) : 0.0;
    arc.cost = arc.miss_m + o.w_free * (o.length_m - arc.free_m) / o.length_m + o.w_clearance * shortfall;
    if (!best || arc.cost < best->cost) best = arc;
  }
  return best;
}

double ArcSpeed(const Arc& arc, double speed_m_s, double decel_m_s2, double stop_short_m, const ArcOptions& o) {
  if (arc.free_m >= o.length_m) return speed_m_s;
  const double room = std::max(0.0, arc.free_m - stop_short_m);
  return std::min(speed_m_s, std::sqrt(2.0 * decel_m_s2 * room));
}

}  // namespace altpilot::planner
