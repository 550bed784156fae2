#ifndef ALTPILOT_SERVICES_PLANNER_INTERNAL_FRENET_CANDIDATE_H_
#define ALTPILOT_SERVICES_PLANNER_INTERNAL_FRENET_CANDIDATE_H_

#include <optional>

#include "services/planner/frenet_planner.h"
#include "services/planner/internal/reference_line.h"
#include "services/planner/planner_types.h"

// One Frenet candidate: the polynomials, their Cartesian states and the kinematic checks.
namespace altpilot::planner::internal {

// Station s and lateral offset d along a reference line: time derivatives of both, and the
// offset's derivatives by station (d_p = d', d_pp = d'').
struct FrenetState {
  double s = 0.0, s_d = 0.0, s_dd = 0.0;
  double d = 0.0, d_d = 0.0, d_dd = 0.0;
  double d_p = 0.0, d_pp = 0.0;
};

struct CandidateSpec {
  double lateral_offset_m = 0.0;   // d at the end of the lateral move
  double horizon_s = 1.0;          // T, of the longitudinal profile
  double lateral_horizon_s = 1.0;  // <= T: the lateral move ends here, then d holds
  double target_speed_m_s = 0.0;   // ṡ(T) when velocity keeping
  bool stopping = false;           // quintic s(t) to stop_station_m with ṡ = s̈ = 0 instead
  double stop_station_m = 0.0;
};

struct CandidateSettings {
  double max_curvature_1_m = 0.0;
  double max_speed_m_s = 0.0;
  double max_accel_m_s2 = 0.0;
  double max_decel_m_s2 = 0.0;  // > 0
  double max_lateral_accel_m_s2 = 0.0;
  double goal_station_m = 0.0;  // velocity keeping must not pass it by more than the tolerance
  double overshoot_tolerance_m = 0.0;
  double duration_s = 0.0;  // evaluate over max(T, duration)
  double dt_s = 0.1;
  // Below this start speed the lateral move is a quintic in station, d(s), instead of in time
  // (Werling 2010, low-speed trajectories): d(t) asks for sideways motion the car cannot
  // make while ṡ is near zero.
  double low_speed_m_s = 0.0;
};

struct KinematicCandidate {
  Trajectory trajectory;
  Rejection rejection = Rejection::kNone;
  // ∫ d⃛² dt over the lateral move (in time), or ∫ (d''')² ds (in station, at low speed).
  double lateral_jerk_integral = 0.0;
  double longitudinal_jerk_integral = 0.0;  // ∫₀ᵀ s⃛² dt
  double end_speed_m_s = 0.0;
  double end_station_m = 0.0;
  double end_offset_m = 0.0;
};

// Frenet → Cartesian state of the reference point from (s, ṡ, s̈, d, d', d'') (Werling 2010;
// the closed forms as in Apollo's CartesianFrenetConverter). nullopt when the point lies beyond
// the reference's centre of curvature.
std::optional<TrajectoryPoint> FrenetToCartesian(const ReferencePoint& ref, const FrenetState& f);

// Frenet state of a measured vehicle state at Frenet point `at` (lateral accelerations
// approximated: d̈ = a·sin Δθ, d'' = 0).
FrenetState MeasuredFrenetState(const ReferenceLine& line, const FrenetPoint& at, double yaw_rad, double speed_m_s,
                                double accel_m_s2);

// Builds the candidate from `start`, samples it every dt and checks the kinematic limits at every
// point of its horizon after the first (the start is given, not chosen; the hold past the horizon
// is a placeholder for clearance checks, replanned long before it is reached). Stops at the first
// violation (the trajectory is then partial).
KinematicCandidate GenerateCandidate(const ReferenceLine& line, const FrenetState& start, const CandidateSpec& spec,
                                     const CandidateSettings& settings);

// Braking at `decel_m_s2` along the reference line at the start's offset, one point every dt until
// standstill: the emergency stop, which stays on the road's geometry. Never rejected.
Trajectory BrakingTrajectory(const ReferenceLine& line, const FrenetState& start, double decel_m_s2, double dt_s);

}  // namespace altpilot::planner::internal

#endif  // ALTPILOT_SERVICES_PLANNER_INTERNAL_FRENET_CANDIDATE_H_
