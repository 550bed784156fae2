#include "services/planner/internal/frenet_candidate.h"

#include <algorithm>
#include <cmath>

#include "common/geo/se2.h"
#include "services/planner/internal/frenet_polynomials.h"

namespace altpilot::planner::internal {
namespace {

// Below this station rate (m/s) d' = ḋ/ṡ is not formed: the point counts as standing still.
constexpr double kStandstillRateM_S = 0.05;
// Lateral speed (m/s) tolerated while standing still (numerical noise of the polynomials).
constexpr double kLateralRateAtRestM_S = 0.05;
// 1 − κ_r·d must stay above this: nearer the reference's centre of curvature the frame folds.
constexpr double kMinOneMinusKappaD = 0.1;
// ṡ below −this (m/s) is reversing.
constexpr double kReverseToleranceM_S = 0.01;
// A station-based lateral move needs at least this much forward travel (m).
constexpr double kMinLateralRunM = 0.1;
// Offsets closer than this count as the same (m).
constexpr double kSameOffsetM = 0.05;
// Slack on the limits for rounding.
constexpr double kLimitSlack = 1e-9;

// False (and the reason) when the point breaks a kinematic limit.
bool CheckLimits(const TrajectoryPoint& p, const CandidateSettings& c, Rejection& reason) {
  if (std::abs(p.curvature_1_m) > c.max_curvature_1_m + kLimitSlack) {
    reason = Rejection::kCurvature;
  } else if (p.speed_m_s > c.max_speed_m_s + kLimitSlack) {
    reason = Rejection::kSpeed;
  } else if (p.accel_m_s2 > c.max_accel_m_s2 + kLimitSlack || p.accel_m_s2 < -c.max_decel_m_s2 - kLimitSlack) {
    reason = Rejection::kAcceleration;
  } else if (p.speed_m_s * p.speed_m_s * std::abs(p.curvature_1_m) > c.max_lateral_accel_m_s2 + kLimitSlack) {
    reason = Rejection::kLateralAcceleration;
  } else {
    return true;
  }
  return false;
}

// d' and d'' from the time derivatives: d' = ḋ/ṡ, d'' = (d̈ − d'·s̈)/ṡ². False when the point moves
// sideways while standing still.
bool SpatialFromTime(FrenetState& f) {
  if (f.s_d > kStandstillRateM_S) {
    f.d_p = f.d_d / f.s_d;
    f.d_pp = (f.d_dd - f.d_p * f.s_dd) / (f.s_d * f.s_d);
    return true;
  }
  f.d_p = f.d_pp = 0.0;
  return std::abs(f.d_d) <= kLateralRateAtRestM_S;
}

void TimeFromSpatial(FrenetState& f) {
  f.d_d = f.d_p * f.s_d;
  f.d_dd = f.d_pp * f.s_d * f.s_d + f.d_p * f.s_dd;
}

}  // namespace

std::optional<TrajectoryPoint> FrenetToCartesian(const ReferencePoint& ref, const FrenetState& f) {
  const double one_minus = 1.0 - ref.curvature * f.d;
  if (one_minus < kMinOneMinusKappaD) return std::nullopt;
  const double s_d = std::max(f.s_d, 0.0);
  const double d1 = f.d_p, d2 = f.d_pp;
  const double delta = std::atan2(d1, one_minus);
  const double cos_d = std::cos(delta);
  const double tan_d = d1 / one_minus;
  const double kr_d_prime = ref.dcurvature * f.d + ref.curvature * d1;
  TrajectoryPoint p;
  p.position = ref.point + f.d * Eigen::Vector2d(-std::sin(ref.heading), std::cos(ref.heading));
  p.yaw_rad = geo::WrapAngle(ref.heading + delta);
  p.curvature_1_m = ((d2 + kr_d_prime * tan_d) * cos_d * cos_d / one_minus + ref.curvature) * cos_d / one_minus;
  p.speed_m_s = std::hypot(one_minus * s_d, d1 * s_d);
  const double delta_prime = one_minus / cos_d * p.curvature_1_m - ref.curvature;
  p.accel_m_s2 = f.s_dd * one_minus / cos_d + s_d * s_d / cos_d * (d1 * delta_prime - kr_d_prime);
  p.s_m = f.s;
  p.s_d = f.s_d;
  p.s_dd = f.s_dd;
  p.d_m = f.d;
  p.d_d = f.d_d;
  p.d_dd = f.d_dd;
  p.d_prime = d1;
  p.d_pprime = d2;
  return p;
}

FrenetState MeasuredFrenetState(const ReferenceLine& line, const FrenetPoint& at, double yaw_rad, double speed_m_s,
                                double accel_m_s2) {
  const ReferencePoint r = line.At(at.s);
  const double delta = geo::WrapAngle(yaw_rad - r.heading);
  const double one_minus = std::max(kMinOneMinusKappaD, 1.0 - r.curvature * at.d);
  FrenetState f;
  f.s = at.s;
  f.d = at.d;
  f.s_d = speed_m_s * std::cos(delta) / one_minus;
  f.d_d = speed_m_s * std::sin(delta);
  f.s_dd = accel_m_s2 * std::cos(delta) / one_minus;
  f.d_dd = accel_m_s2 * std::sin(delta);
  // tan Δθ = d' / (1 − κ_r d); beyond ±80° the car faces across the road and d' is capped.
  f.d_p = one_minus * std::tan(std::clamp(delta, -1.4, 1.4));
  f.d_pp = 0.0;
  return f;
}

KinematicCandidate GenerateCandidate(const ReferenceLine& line, const FrenetState& start, const CandidateSpec& spec,
                                     const CandidateSettings& settings) {
  const double T = spec.horizon_s;
  const double T_lat = std::min(spec.lateral_horizon_s, T);
  const Polynomial lon = spec.stopping
                             ? Polynomial::Quintic(start.s, start.s_d, start.s_dd, spec.stop_station_m, 0.0, 0.0, T)
                             : Polynomial::Quartic(start.s, start.s_d, start.s_dd, spec.target_speed_m_s, 0.0, T);
  KinematicCandidate out;
  out.end_speed_m_s = lon.D1(T);
  out.end_offset_m = spec.lateral_offset_m;
  const bool by_station = start.s_d < settings.low_speed_m_s;
  // Lateral move over time [0, T_lat], or over station [s0, s0 + run] at low speed.
  const double run = lon.Value(T_lat) - start.s;
  if (by_station && run < kMinLateralRunM && std::abs(spec.lateral_offset_m - start.d) > kSameOffsetM) {
    out.rejection = Rejection::kCurvature;  // sideways without moving forward
    return out;
  }
  const Polynomial lat =
      by_station ? Polynomial::Quintic(start.d, start.d_p, start.d_pp, spec.lateral_offset_m, 0.0, 0.0,
                                       std::max(run, kMinLateralRunM))
                 : Polynomial::Quintic(start.d, start.d_d, start.d_dd, spec.lateral_offset_m, 0.0, 0.0, T_lat);
  const double s_end = lon.Value(T);
  out.end_station_m = s_end;
  const int steps = static_cast<int>(std::ceil(std::max(T, settings.duration_s) / settings.dt_s - 1e-9));
  out.trajectory.points.reserve(steps + 1);
  double last_sigma = 0.0;
  for (int k = 0; k <= steps; ++k) {
    const double t = k * settings.dt_s;
    FrenetState f;
    if (t <= T + 1e-9) {
      f.s = lon.Value(t);
      f.s_d = lon.D1(t);
      f.s_dd = lon.D2(t);
      if (t < T - 1e-9) out.longitudinal_jerk_integral += lon.D3(t) * lon.D3(t) * settings.dt_s;
      if (f.s_d < -kReverseToleranceM_S) {
        out.rejection = Rejection::kReversing;
        return out;
      }
      if (!spec.stopping && f.s > settings.goal_station_m + settings.overshoot_tolerance_m) {
        out.rejection = Rejection::kOvershoot;
        return out;
      }
    } else {
      // Past the horizon: hold the end offset and the end speed (standstill when stopping); the
      // hold ends at the route end.
      f.s_d = spec.stopping ? 0.0 : out.end_speed_m_s;
      f.s = spec.stopping ? spec.stop_station_m : s_end + f.s_d * (t - T);
      if (!spec.stopping && f.s > settings.goal_station_m + settings.overshoot_tolerance_m) break;
    }
    f.d = spec.lateral_offset_m;
    if (by_station) {
      const double sigma = f.s - start.s;
      if (sigma < run) {
        f.d = lat.Value(sigma);
        f.d_p = lat.D1(sigma);
        f.d_pp = lat.D2(sigma);
        out.lateral_jerk_integral += lat.D3(sigma) * lat.D3(sigma) * std::max(0.0, sigma - last_sigma);
      }
      last_sigma = sigma;
      TimeFromSpatial(f);
    } else {
      if (t < T_lat - 1e-9) {
        f.d = lat.Value(t);
        f.d_d = lat.D1(t);
        f.d_dd = lat.D2(t);
        out.lateral_jerk_integral += lat.D3(t) * lat.D3(t) * settings.dt_s;
      }
      if (!SpatialFromTime(f)) {
        out.rejection = Rejection::kCurvature;  // sideways while standing still
        return out;
      }
    }
    const auto p = FrenetToCartesian(line.At(f.s), f);
    if (!p) {
      out.rejection = Rejection::kCurvature;
      return out;
    }
    // The start is given, not chosen, and the hold past the horizon is a placeholder.
    if (k > 0 && t <= T + 1e-9 && !CheckLimits(*p, settings, out.rejection)) return out;
    out.trajectory.points.push_back(*p);
    out.trajectory.points.back().t_s = t;
  }
  return out;
}

Trajectory BrakingTrajectory(const ReferenceLine& line, const FrenetState& start, double decel_m_s2, double dt_s) {
  Trajectory out;
  out.emergency_stop = true;
  const double v0 = std::max(0.0, start.s_d);
  const double stop_s = v0 / decel_m_s2;
  for (int k = 0;; ++k) {
    const double t = std::min(k * dt_s, stop_s);
    FrenetState f;
    f.s = start.s + v0 * t - 0.5 * decel_m_s2 * t * t;
    f.s_d = v0 - decel_m_s2 * t;
    f.s_dd = t < stop_s ? -decel_m_s2 : 0.0;
    f.d = start.d;
    const ReferencePoint r = line.At(f.s);
    auto p = FrenetToCartesian(r, f);
    if (!p) {
      // Beyond the reference's centre of curvature: follow the reference's direction instead.
      p = TrajectoryPoint{};
      p->position = line.ToCartesian(f.s, f.d);
      p->yaw_rad = r.heading;
      p->speed_m_s = f.s_d;
      p->accel_m_s2 = f.s_dd;
      p->s_m = f.s;
      p->s_d = f.s_d;
      p->s_dd = f.s_dd;
      p->d_m = f.d;
    }
    p->t_s = k * dt_s;
    out.points.push_back(*p);
    if (k >= 1 && k * dt_s >= stop_s) break;
  }
  return out;
}

}  // namespace altpilot::planner::internal
