#ifndef ALTPILOT_SERVICES_PLANNER_INTERNAL_SPEED_PROFILE_H_
#define ALTPILOT_SERVICES_PLANNER_INTERNAL_SPEED_PROFILE_H_

#include <vector>

#include "services/planner/internal/reference_line.h"

namespace altpilot::planner::internal {

struct SpeedProfileOptions {
  double cruise_m_s = 8.0;
  double lateral_accel_m_s2 = 2.0;  // curve speed sqrt(a_lat / |κ|)
  double decel_m_s2 = 1.5;          // every limit is reachable braking at this
  double spacing_m = 0.5;
};

// The speed limit along a reference line from station s0 on: min(cruise, curve speeds), 0 from
// the goal on, then a backward pass v(s) ≤ sqrt(v(s + ds)² + 2·a·ds) so that each limit can be
// met by comfortable braking. Past the line's end the last limit holds.
class SpeedProfile {
 public:
  static SpeedProfile Build(const ReferenceLine& line, double s0, double s_goal, const SpeedProfileOptions& options);
  double At(double s) const;

 private:
  double s0_ = 0.0;
  double spacing_ = 1.0;
  std::vector<double> limit_;
};

}  // namespace altpilot::planner::internal

#endif  // ALTPILOT_SERVICES_PLANNER_INTERNAL_SPEED_PROFILE_H_
