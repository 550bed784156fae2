#include "services/planner/internal/speed_profile.h"

#include <algorithm>
#include <cmath>

namespace altpilot::planner::internal {

SpeedProfile SpeedProfile::Build(const ReferenceLine& line, double s0, double s_goal,
                                 const SpeedProfileOptions& options) {
  SpeedProfile p;
  p.s0_ = s0;
  p.spacing_ = options.spacing_m;
  const int n = std::max(2, static_cast<int>(std::ceil((line.length() - s0) / options.spacing_m)) + 1);
  p.limit_.resize(n);
  for (int i = 0; i < n; ++i) {
    const double s = s0 + i * options.spacing_m;
    const double kappa = std::abs(line.At(s).curvature);
    double v = options.cruise_m_s;
    if (kappa > 1e-9) v = std::min(v, std::sqrt(options.lateral_accel_m_s2 / kappa));
    if (s >= s_goal) v = 0.0;
    p.limit_[i] = v;
  }
  for (int i = n - 2; i >= 0; --i) {
    // Between samples the goal may fall: brake to it, not to the next sample.
    const double ahead =
        s0 + (i + 1) * options.spacing_m > s_goal && s0 + i * options.spacing_m < s_goal
            ? std::sqrt(2.0 * options.decel_m_s2 * (s_goal - s0 - i * options.spacing_m))
            : std::sqrt(p.limit_[i + 1] * p.limit_[i + 1] + 2.0 * options.decel_m_s2 * options.spacing_m);
    p.limit_[i] = std::min(p.limit_[i], ahead);
  }
  return p;
}

double SpeedProfile::At(double s) const {
  const double k = std::clamp((s - s0_) / spacing_, 0.0, static_cast<double>(limit_.size() - 1));
  const int i = std::min(static_cast<int>(k), static_cast<int>(limit_.size()) - 2);
  const double f = k - i;
  return limit_[i] + f * (limit_[i + 1] - limit_[i]);
}

}  // namespace altpilot::planner::internal
