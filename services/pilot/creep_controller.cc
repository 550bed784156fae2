#include "services/pilot/creep_controller.h"

#include <algorithm>
#include <cmath>

namespace altpilot::pilot {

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
  if (best < 0) return stop;
  const double x = esdf->CellCenter(row, best).x();
  const double ld2 = x * x + best_offset * best_offset;
  planner::Command c;
  c.steer = std::clamp(std::atan(2.0 * o.wheelbase_m * best_offset / std::max(ld2, 1.0)), -o.max_steer_rad,
                       o.max_steer_rad);
  const double dv = o.speed_m_s - speed_m_s;
  c.throttle = std::clamp(o.speed_gain * dv, 0.0, 1.0);
  c.brake = std::clamp(-o.speed_gain * dv, 0.0, 1.0);
  return c;
}

}  // namespace altpilot::pilot
