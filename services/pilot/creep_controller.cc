#include "services/pilot/creep_controller.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace altpilot::pilot {
namespace {

planner::Command Toward(double x, double y, double speed_now, double speed, const CreepOptions& o) {
  const double ld2 = x * x + y * y;
  planner::Command c;
  c.steer = std::clamp(std::atan(2.0 * o.wheelbase_m * y / std::max(ld2, 1.0)), -o.max_steer_rad, o.max_steer_rad);
  const double dv = speed - speed_now;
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
  if (best >= 0 && best_value >= o.clearance_m) {
    return Toward(esdf->CellCenter(row, best).x(), best_offset, speed_m_s, o.speed_m_s, o);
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
  return Toward(ld * std::cos(chosen->angle), ld * std::sin(chosen->angle), speed_m_s, speed, o);
}

}  // namespace altpilot::pilot
