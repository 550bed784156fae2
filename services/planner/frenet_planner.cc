#include "services/planner/frenet_planner.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "absl/strings/str_cat.h"
#include "services/planner/internal/frenet_candidate.h"
#include "services/planner/internal/reference_line.h"
#include "services/planner/internal/speed_profile.h"

namespace altpilot::planner {
namespace {

using internal::CandidateSpec;
using internal::FrenetState;
using internal::ReferenceLine;

// Car position on the reference is searched this far around its mapped route station (m).
constexpr double kProjectionWindowM = 10.0;
// Sampled values closer than this count as the same (m, m/s, s).
constexpr double kSameValue = 0.05;
// Below this station rate (m/s) the car counts as standing still.
constexpr double kStandstillM_S = 0.05;

bool Contains(const std::vector<double>& values, double v) {
  return std::any_of(values.begin(), values.end(), [v](double x) { return std::abs(x - v) < kSameValue; });
}

absl::Status Bad(const char* field, const std::string& why) {
  return absl::InvalidArgumentError(absl::StrCat("frenet option ", field, " ", why));
}

absl::Status CheckRange(const char* field, double v, double lo, double hi) {
  if (std::isfinite(v) && v >= lo && v <= hi) return absl::OkStatus();
  return Bad(field, absl::StrCat("= ", v, " must be in [", lo, ", ", hi, "]"));
}

absl::Status CheckList(const char* field, const std::vector<double>& values, double lo, double hi) {
  if (values.empty()) return Bad(field, "must not be empty");
  for (double v : values) {
    if (auto s = CheckRange(field, v, lo, hi); !s.ok()) return s;
  }
  return absl::OkStatus();
}

// Adds the clearance terms and the cost of a kinematically feasible candidate (or rejects it).
void Evaluate(const FrenetOptions& o, const ClearanceFn& clearance, const internal::KinematicCandidate& k,
              const internal::SpeedProfile& profile, FrenetCandidate& c) {
  double inverse_sum = 0.0;
  int known = 0, unknown = 0;
  c.min_clearance_m = std::numeric_limits<double>::infinity();
  if (clearance) {
    const double required = 0.5 * o.limits.width_m + o.clearance_margin_m;
    // As for the kinematic limits, the start point is given, not chosen: it is not checked.
    for (size_t i = 1; i < k.trajectory.points.size(); ++i) {
      const TrajectoryPoint& p = k.trajectory.points[i];
      const Eigen::Vector2d dir(std::cos(p.yaw_rad), std::sin(p.yaw_rad));
      for (double offset : o.clearance_offsets_m) {
        const double value = clearance(p.position + offset * dir);
        if (std::isnan(value)) {
          ++unknown;
          continue;
        }
        if (value < required) {
          c.rejection = Rejection::kClearance;
          c.min_clearance_m = value;
          return;
        }
        ++known;
        inverse_sum += 1.0 / value;
        c.min_clearance_m = std::min(c.min_clearance_m, value);
      }
    }
  }
  const double lookups = known + unknown;
  double cost = o.w_lat_jerk * k.lateral_jerk_integral + o.w_lon_jerk * k.longitudinal_jerk_integral +
                o.w_time * c.horizon_s + o.w_offset * k.end_offset_m * k.end_offset_m;
  if (!c.stopping) {
    const double error = k.end_speed_m_s - profile.At(k.end_station_m);
    cost += o.w_speed * error * error;
  }
  // Speed above the profile anywhere within the horizon (the end-speed term alone would let a
  // candidate that ends past a curve speed up through it).
  for (const TrajectoryPoint& p : k.trajectory.points) {
    if (p.t_s > c.horizon_s + 1e-9) break;
    const double over = std::max(0.0, p.speed_m_s - profile.At(p.s_m));
    cost += o.w_overspeed * over * over * o.dt_s;
  }
  if (known > 0) cost += o.w_clearance * inverse_sum / known;
  if (lookups > 0) cost += o.w_unknown * unknown / lookups;
  c.cost = cost;
}

// Werling's temporal consistency: start from the previous trajectory's state at the point nearest
// the car while the car follows it closely enough, else from the measured state.
FrenetState StartState(const ReferenceLine& line, const internal::FrenetPoint& at, const PlanningInput& input,
                       const Trajectory* previous, const FrenetOptions& o) {
  FrenetState start = internal::MeasuredFrenetState(line, at, input.pose.theta(), input.speed_m_s, input.accel_m_s2);
  if (previous && !previous->emergency_stop && !previous->points.empty()) {
    const Eigen::Vector2d car = input.pose.translation();
    const TrajectoryPoint* nearest = &previous->points.front();
    for (const TrajectoryPoint& p : previous->points) {
      if ((p.position - car).norm() < (nearest->position - car).norm()) nearest = &p;
    }
    const auto prev_at = line.Project(nearest->position, at.s - kProjectionWindowM, at.s + kProjectionWindowM);
    if (prev_at && (nearest->position - car).norm() <= o.replan_max_position_error_m &&
        std::abs(nearest->speed_m_s - input.speed_m_s) <= o.replan_max_speed_error_m_s) {
      start = {prev_at->s,   nearest->s_d,  nearest->s_dd,    prev_at->d,
               nearest->d_d, nearest->d_dd, nearest->d_prime, nearest->d_pprime};
    }
  }
  // A start acceleration beyond the planning limits (measured at full throttle or braking) would
  // make every candidate infeasible at once, and a car at rest does not keep decelerating.
  const double max_decel = o.accel_limit_fraction * o.limits.max_brake_m_s2;
  start.s_dd = std::clamp(start.s_dd, start.s_d < kStandstillM_S ? 0.0 : -max_decel,
                          o.accel_limit_fraction * o.limits.max_accel_m_s2);
  return start;
}

// The sampling grid: end offsets × horizons × end speeds (velocity keeping), or end offsets ×
// horizons with a stop at s_goal (stopping).
std::vector<CandidateSpec> SampleSpecs(const FrenetState& start, const internal::SpeedProfile& profile, double s_goal,
                                       bool stopping, const FrenetOptions& o) {
  std::vector<double> offsets = o.lateral_offsets_m;
  if (!Contains(offsets, start.d)) offsets.push_back(start.d);
  std::vector<double> horizons = o.horizons_s;
  const double max_horizon = *std::max_element(horizons.begin(), horizons.end());
  const double v0 = std::max(0.0, start.s_d);
  if (stopping) {
    // T = 2·D/v0: the horizon over which the jerk-optimal stop from v0 (zero start and end
    // acceleration, speed falling as a smoothstep) covers exactly the distance D to the end.
    const double natural = std::clamp(2.0 * std::max(0.0, s_goal - start.s) / std::max(v0, 0.1),
                                      *std::min_element(horizons.begin(), horizons.end()), o.max_stop_horizon_s);
    if (!Contains(horizons, natural)) horizons.push_back(natural);
  }
  std::vector<CandidateSpec> specs;
  for (double T : horizons) {
    std::vector<double> targets;
    if (stopping) {
      targets.push_back(0.0);
    } else {
      const double hi = v0 + o.comfort_accel_m_s2 * T, lo = std::max(0.0, v0 - o.comfort_decel_m_s2 * T);
      // The profile's speed where the candidate ends (its end station estimated from the mean
      // speed, refined once): curves and the goal ahead slow the targets before they are reached.
      double base = std::clamp(profile.At(start.s), lo, hi);
      for (int pass = 0; pass < 2; ++pass) base = std::clamp(profile.At(start.s + 0.5 * (v0 + base) * T), lo, hi);
      for (double off : o.speed_offsets_m_s) {
        const double v = std::clamp(base + off, 0.0, o.limits.max_speed_m_s);
        if (!Contains(targets, v)) targets.push_back(v);
      }
    }
    const double T_lat = stopping ? std::min(o.stop_lateral_fraction * T, max_horizon) : T;
    for (double v : targets) {
      for (double d : offsets) specs.push_back({d, T, T_lat, v, stopping, std::max(s_goal, start.s)});
    }
  }
  return specs;
}

}  // namespace

struct FrenetPlanner::Sampling {
  std::vector<FrenetCandidate> candidates;
  Trajectory emergency;  // full braking along the reference line
  double desired_speed_m_s = 0.0;
  double remaining_m = 0.0;
  bool stopping = false;
};

const char* RejectionName(Rejection reason) {
  switch (reason) {
    case Rejection::kNone: return "none";
    case Rejection::kCurvature: return "curvature";
    case Rejection::kSpeed: return "speed";
    case Rejection::kAcceleration: return "acceleration";
    case Rejection::kLateralAcceleration: return "lateral_acceleration";
    case Rejection::kReversing: return "reversing";
    case Rejection::kOvershoot: return "overshoot";
    case Rejection::kClearance: return "clearance";
  }
  return "unknown";
}

absl::Status ValidateFrenetOptions(const FrenetOptions& o) {
  if (auto s = ValidateVehicleLimits(o.limits); !s.ok()) return s;
  constexpr double kInf = std::numeric_limits<double>::max();
  if (auto s = CheckList("lateral_offsets_m", o.lateral_offsets_m, -50.0, 50.0); !s.ok()) return s;
  if (auto s = CheckList("horizons_s", o.horizons_s, 0.1, 60.0); !s.ok()) return s;
  if (auto s = CheckList("speed_offsets_m_s", o.speed_offsets_m_s, -50.0, 50.0); !s.ok()) return s;
  if (auto s = CheckList("clearance_offsets_m", o.clearance_offsets_m, -20.0, 20.0); !s.ok()) return s;
  if (auto s = CheckRange("dt_s", o.dt_s, 1e-3, 1.0); !s.ok()) return s;
  if (auto s = CheckRange("cruise_speed_m_s", o.cruise_speed_m_s, 0.0, kInf); !s.ok()) return s;
  for (const auto& [name, v] : {std::pair{"comfort_accel_m_s2", o.comfort_accel_m_s2},
                                {"comfort_decel_m_s2", o.comfort_decel_m_s2},
                                {"comfort_lateral_accel_m_s2", o.comfort_lateral_accel_m_s2},
                                {"max_lateral_accel_m_s2", o.max_lateral_accel_m_s2},
                                {"reference_ahead_m", o.reference_ahead_m},
                                {"reference_spacing_m", o.reference_spacing_m},
                                {"max_stop_horizon_s", o.max_stop_horizon_s},
                                {"corner_radius_m", o.corner_radius_m},
                                {"max_corner_rad", o.max_corner_rad}}) {
    if (auto s = CheckRange(name, v, 1e-6, kInf); !s.ok()) return s;
  }
  for (const auto& [name, v] : {std::pair{"stop_lead_s", o.stop_lead_s},
                                {"stop_min_m", o.stop_min_m},
                                {"low_speed_threshold_m_s", o.low_speed_threshold_m_s},
                                {"clearance_margin_m", o.clearance_margin_m},
                                {"overshoot_tolerance_m", o.overshoot_tolerance_m},
                                {"reference_behind_m", o.reference_behind_m},
                                {"reference_extension_m", o.reference_extension_m},
                                {"smoothing_half_width_m", o.smoothing_half_width_m},
                                {"replan_max_position_error_m", o.replan_max_position_error_m},
                                {"replan_max_speed_error_m_s", o.replan_max_speed_error_m_s},
                                {"w_lat_jerk", o.w_lat_jerk},
                                {"w_lon_jerk", o.w_lon_jerk},
                                {"w_time", o.w_time},
                                {"w_offset", o.w_offset},
                                {"w_speed", o.w_speed},
                                {"w_overspeed", o.w_overspeed},
                                {"w_clearance", o.w_clearance},
                                {"w_unknown", o.w_unknown}}) {
    if (auto s = CheckRange(name, v, 0.0, kInf); !s.ok()) return s;
  }
  if (auto s = CheckRange("accel_limit_fraction", o.accel_limit_fraction, 1e-3, 1.0); !s.ok()) return s;
  if (auto s = CheckRange("stop_lateral_fraction", o.stop_lateral_fraction, 1e-3, 1.0); !s.ok()) return s;
  if (o.smoothing_passes < 0 || o.smoothing_passes > 10) {
    return Bad("smoothing_passes", absl::StrCat("= ", o.smoothing_passes, " must be in [0, 10]"));
  }
  return absl::OkStatus();
}

absl::StatusOr<FrenetPlanner> FrenetPlanner::Create(const FrenetOptions& options) {
  if (auto s = ValidateFrenetOptions(options); !s.ok()) return s;
  return FrenetPlanner(options);
}

absl::StatusOr<FrenetPlanner::Sampling> FrenetPlanner::Sample(const Route& route, const PlanningInput& input,
                                                              const ClearanceFn& clearance,
                                                              const Trajectory* previous) const {
  const FrenetOptions& o = options_;
  if (route.polyline.empty() || route.stations.size() != route.polyline.size()) {
    return absl::InvalidArgumentError("route for the Frenet planner has no points or mismatched stations");
  }
  if (!input.pose.IsFinite() || !std::isfinite(input.speed_m_s) || !std::isfinite(input.accel_m_s2) ||
      !std::isfinite(input.route_station_m) || !std::isfinite(input.speed_cap_m_s)) {
    return absl::InvalidArgumentError("planning input has NaN/Inf");
  }
  if (input.speed_m_s < 0) return absl::InvalidArgumentError(absl::StrCat("speed ", input.speed_m_s, " is negative"));
  if (input.speed_cap_m_s < 0) {
    return absl::InvalidArgumentError(absl::StrCat("speed cap ", input.speed_cap_m_s, " is negative (0 = none)"));
  }

  // Reference line on a grid aligned to the route, so consecutive plans see the same geometry.
  const double length = route.stations.back();
  const double station = std::clamp(input.route_station_m, 0.0, length);
  const double s_begin = std::floor((station - o.reference_behind_m) / o.reference_spacing_m) * o.reference_spacing_m;
  const double s_end = std::max(s_begin + 2 * o.reference_spacing_m,
                                std::min(station + o.reference_ahead_m, length + o.reference_extension_m));
  const ReferenceLine line = ReferenceLine::Build(
      route.polyline, route.stations, s_begin, s_end, input.pose.theta(),
      {o.reference_spacing_m, o.corner_radius_m, o.max_corner_rad, o.smoothing_half_width_m, o.smoothing_passes});

  const double hint = line.FromRouteStation(station);
  const auto at = line.Project(input.pose.translation(), hint - kProjectionWindowM, hint + kProjectionWindowM);
  if (!at) return absl::InternalError("car does not project onto the reference line");
  const FrenetState start = StartState(line, *at, input, previous, o);

  Sampling out;
  out.emergency = internal::BrakingTrajectory(line, start, o.limits.max_brake_m_s2, o.dt_s);
  const double s_goal = line.FromRouteStation(length);
  out.remaining_m = length - station;
  double cruise = std::min(o.cruise_speed_m_s, o.limits.max_speed_m_s);
  if (input.speed_cap_m_s > 0) cruise = std::min(cruise, input.speed_cap_m_s);
  const auto profile = internal::SpeedProfile::Build(
      line, start.s, s_goal, {cruise, o.comfort_lateral_accel_m_s2, o.comfort_decel_m_s2, o.reference_spacing_m});
  out.desired_speed_m_s = profile.At(start.s);
  const double v0 = std::max(0.0, start.s_d);
  const double to_goal = std::max(0.0, s_goal - start.s);
  out.stopping = to_goal <= v0 * v0 / (2.0 * o.comfort_decel_m_s2) + v0 * o.stop_lead_s + o.stop_min_m;

  const std::vector<CandidateSpec> specs = SampleSpecs(start, profile, s_goal, out.stopping, o);

  internal::CandidateSettings limits;
  limits.max_curvature_1_m = o.limits.MaxCurvature();
  limits.max_speed_m_s = o.limits.max_speed_m_s;
  limits.max_accel_m_s2 = o.accel_limit_fraction * o.limits.max_accel_m_s2;
  limits.max_decel_m_s2 = o.accel_limit_fraction * o.limits.max_brake_m_s2;
  limits.max_lateral_accel_m_s2 = o.max_lateral_accel_m_s2;
  limits.goal_station_m = s_goal;
  limits.overshoot_tolerance_m = o.overshoot_tolerance_m;
  limits.duration_s = *std::max_element(o.horizons_s.begin(), o.horizons_s.end());
  limits.dt_s = o.dt_s;
  limits.low_speed_m_s = o.low_speed_threshold_m_s;
  for (const CandidateSpec& spec : specs) {
    internal::KinematicCandidate k = internal::GenerateCandidate(line, start, spec, limits);
    FrenetCandidate c;
    c.lateral_offset_m = spec.lateral_offset_m;
    c.horizon_s = spec.horizon_s;
    c.target_speed_m_s = spec.stopping ? 0.0 : spec.target_speed_m_s;
    c.stopping = spec.stopping;
    c.rejection = k.rejection;
    if (c.rejection == Rejection::kNone) Evaluate(o, clearance, k, profile, c);
    c.trajectory = std::move(k.trajectory);
    c.trajectory.cost = c.cost;
    out.candidates.push_back(std::move(c));
  }
  return out;
}

absl::StatusOr<std::vector<FrenetCandidate>> FrenetPlanner::Candidates(const Route& route, const PlanningInput& input,
                                                                       const ClearanceFn& clearance,
                                                                       const Trajectory* previous) const {
  auto sampling = Sample(route, input, clearance, previous);
  if (!sampling.ok()) return sampling.status();
  return std::move(sampling->candidates);
}

absl::StatusOr<FrenetPlan> FrenetPlanner::Plan(const Route& route, const PlanningInput& input,
                                               const ClearanceFn& clearance, const Trajectory* previous) const {
  auto sampling = Sample(route, input, clearance, previous);
  if (!sampling.ok()) return sampling.status();
  FrenetPlan plan;
  plan.desired_speed_m_s = sampling->desired_speed_m_s;
  plan.remaining_m = sampling->remaining_m;
  plan.stopping = sampling->stopping;
  plan.sampled = static_cast<int>(sampling->candidates.size());
  FrenetCandidate* best = nullptr;
  for (FrenetCandidate& c : sampling->candidates) {
    if (c.rejection != Rejection::kNone) {
      ++plan.rejected;
      ++plan.rejections[static_cast<int>(c.rejection)];
    } else if (!best || c.cost < best->cost) {
      best = &c;
    }
  }
  if (!best) {
    plan.trajectory = std::move(sampling->emergency);
    plan.emergency_stop = true;
    return plan;
  }
  plan.trajectory = std::move(best->trajectory);
  plan.chosen = std::move(*best);
  plan.chosen.trajectory = {};
  return plan;
}

}  // namespace altpilot::planner
