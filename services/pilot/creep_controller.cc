#include "services/pilot/creep_controller.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace altpilot::pilot {
namespace {

// Along the free arc (planner/free_arcs.h) nearest the point (x, y) ahead: the pure-pursuit aim,
// kept clear of what the grid sees; none clear: a stop.
planner::Command Toward(const perception::Grid& esdf, double x, double y, double speed_now, double speed,
                        const CreepOptions& o) {
  planner::ArcOptions arcs = o.arcs;
  arcs.max_curvature_1_m = std::tan(o.max_steer_rad) / o.wheelbase_m;
  // Looked up cell by cell: a point that crosses into the next cell is not coming closer.
  arcs.start_tolerance_m = std::max(arcs.start_tolerance_m, 1.5 * esdf.resolution_m);
  const planner::ClearanceFn clearance = [&esdf](const Eigen::Vector2d& p) -> double {
    if (!esdf.Contains(p.x(), p.y())) return NAN;
    return esdf.at(esdf.Row(p.x()), esdf.Col(p.y()));
  };
  const auto arc = planner::ChooseArc(geo::Pose2(), clearance, {x, y}, arcs);
  planner::Command c;
  if (!arc) {
    c.brake = 0.6;
    return c;
  }
  c.steer = std::clamp(std::atan(arc->curvature_1_m * o.wheelbase_m), -o.max_steer_rad, o.max_steer_rad);
  const double target = planner::ArcSpeed(*arc, speed, o.decel_m_s2, o.stop_short_m, arcs);
  const double dv = target - speed_now;
  c.throttle = std::clamp(o.speed_gain * dv, 0.0, 1.0);
  c.brake = std::clamp(-o.speed_gain * dv, 0.0, 1.0);
  return c;
}

struct Ray {
  double angle = 0, free_m = 0;
  bool open = false;
};

// Walks from the car along `angle` until a cell is closer than clearance_m to the road's edge.
Ray Cast(const perception::Grid& esdf, double angle, const CreepOptions& o) {
  Ray ray{angle, 0.0, false};
  const double step = esdf.resolution_m;
  for (double d = 1.0; d <= o.fan_range_m; d += step) {
    const double x = d * std::cos(angle), y = d * std::sin(angle);
    if (!esdf.Contains(x, y)) {
      ray.open = ray.free_m > o.min_free_m;  // still on the road at the grid's edge
      return ray;
    }
    if (esdf.at(esdf.Row(x), esdf.Col(y)) < o.clearance_m) return ray;
    ray.free_m = d;
  }
  ray.open = true;
  return ray;
}

}  // namespace

planner::Command CreepCommand(const perception::Grid* esdf, double speed_m_s, const CreepOptions& o) {
  planner::Command stop;
  stop.brake = 0.6;
  if (esdf == nullptr || esdf->rows == 0 || esdf->cols == 0 || !esdf->Contains(o.lookahead_m, 0.0)) return stop;
  const int row = esdf->Row(o.lookahead_m);
  int best = -1;
  float best_value = 0.0f;
  double best_offset = 0.0;
  for (int c = 0; c < esdf->cols; ++c) {
    const float v = esdf->at(row, c);
    const double y = esdf->CellCenter(row, c).y();
    if (v > best_value + 1e-3f || (best >= 0 && std::abs(v - best_value) <= 1e-3f && std::abs(y) < std::abs(best_offset))) {
      best = c;
      best_value = std::max(best_value, v);
      best_offset = y;
    }
  }
  // The road must also go on past the aim, far enough to turn off it where it ends: a car that
  // drives up to a T-junction's far side cannot turn out of it any more.
  bool goes_on = !esdf->Contains(o.end_lookahead_m, 0.0);
  if (!goes_on) {
    const int far_row = esdf->Row(o.end_lookahead_m);
    for (int c = 0; c < esdf->cols && !goes_on; ++c) goes_on = esdf->at(far_row, c) >= o.clearance_m;
  }
  if (best >= 0 && best_value >= o.clearance_m && goes_on) {
    return Toward(*esdf, esdf->CellCenter(row, best).x(), best_offset, speed_m_s, o.speed_m_s, o);
  }
  // The road ends ahead: the open ray nearest straight ahead (left first on a tie), else the
  // longest one that is long enough.
  std::optional<Ray> chosen, longest;
  for (double a = 0.0; a <= o.fan_half_angle_rad + 1e-9; a += o.fan_step_rad) {
    for (double angle : {a, -a}) {
      const Ray r = Cast(*esdf, angle, o);
      if (r.open && !chosen) chosen = r;
      if (!longest || r.free_m > longest->free_m) longest = r;
      if (a == 0.0) break;
    }
    if (chosen) break;
  }
  if (!chosen && longest && longest->free_m >= o.min_free_m) chosen = longest;
  if (!chosen) return stop;
  const double ld = std::min(o.lookahead_m, chosen->free_m);
  const double speed = o.speed_m_s * std::max(0.4, std::cos(chosen->angle));
  return Toward(*esdf, ld * std::cos(chosen->angle), ld * std::sin(chosen->angle), speed_m_s, speed, o);
}

}  // namespace altpilot::pilot
