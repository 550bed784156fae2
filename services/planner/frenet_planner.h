#ifndef ALTPILOT_SERVICES_PLANNER_FRENET_PLANNER_H_
#define ALTPILOT_SERVICES_PLANNER_FRENET_PLANNER_H_

#include <array>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "common/geo/se2.h"
#include "services/planner/planner_types.h"
#include "services/planner/route_planner.h"

// Local trajectory planning by sampling in the Frenet frame of the route, after Werling, Ziegler,
// Kammel, Thrun, "Optimal Trajectory Generation for Dynamic Street Scenarios in a Frenét Frame"
// (ICRA 2010): lateral quintics d(t) (d(s) at low speed) to a set of end offsets, longitudinal
// quartics s(t) to a set of end speeds (or quintics to a stop at the route end), over a set of
// horizons; each pair is converted to Cartesian states, checked against the vehicle's limits and
// the clearance map, and the cheapest feasible one wins. The reference line is the route with its
// corners filleted (internal/reference_line.h); the desired speed comes from a speed-limit profile
// along it. Deterministic: same inputs, same trajectory.
namespace altpilot::planner {

struct FrenetOptions {
  VehicleLimits limits;
  // Sampling grid: end offsets from the reference line (m, + left), horizons (s, > 0)
  // and end-speed offsets around the desired speed (m/s). The current offset is always added as
  // an extra end offset, so a car standing off the line can still start.
  std::vector<double> lateral_offsets_m = {-1.5, -1.0, -0.5, 0.0, 0.5, 1.0, 1.5};
  std::vector<double> horizons_s = {2.0, 3.0, 4.0};
  std::vector<double> speed_offsets_m_s = {-1.0, 0.0, 1.0};
  double dt_s = 0.1;  // time step of trajectory points (s, > 0)
  // Below this start speed lateral moves are quintics in station d(s) rather than in time d(t)
  // (Werling's low-speed trajectories): at walking pace d(t) asks for sideways motion without
  // forward motion.
  double low_speed_threshold_m_s = 2.0;

  // Desired speed: a speed-limit profile along the reference, min(cruise, max speed, curve speeds,
  // 0 at the route end), braked back at comfort_decel_m_s2 so every limit is met in time. End-speed
  // targets sit around the profile's value where each candidate ends, and the speed cost compares
  // with it there.
  double cruise_speed_m_s = 8.0;
  double comfort_accel_m_s2 = 1.2;          // end speeds are limited to what this reaches in T
  double comfort_decel_m_s2 = 1.5;          // a_comfort: v² ≤ 2·a_comfort·(distance to a curve/the end)
  double comfort_lateral_accel_m_s2 = 2.0;  // curve speed v = sqrt(a_lat / |κ|)

  // Stopping at the route end (Werling's stopping mode, quintic s(t) to the end with ṡ = s̈ = 0)
  // takes over when the remaining distance is below v²/(2·a_comfort) + v·stop_lead_s + stop_min_m.
  double stop_lead_s = 2.0;
  double stop_min_m = 5.0;
  double max_stop_horizon_s = 15.0;  // bound of the extra horizon 2·remaining/v tried when stopping
  // A stopping candidate's lateral move ends after this fraction of its horizon (at most the
  // longest horizon), then d holds: d(t) = d(s(t)) is singular where lateral motion goes on while
  // ṡ → 0 at the stop. In (0, 1].
  double stop_lateral_fraction = 0.5;

  // Feasibility (a candidate with one violating point is rejected). Curvature, speed and
  // acceleration limits come from `limits`, the accelerations scaled by this fraction to leave
  // the speed controller headroom ((0, 1]).
  double accel_limit_fraction = 0.8;
  double max_lateral_accel_m_s2 = 4.0;
  double overshoot_tolerance_m = 0.25;  // velocity keeping may end at most this past the route end
  // Clearance: every point's discs (centres at these offsets ahead of the rear axle along the
  // heading) need clearance >= width/2 + margin. Unknown (NaN) clearance is allowed but costs.
  double clearance_margin_m = 0.3;
  std::vector<double> clearance_offsets_m = {0.0, 1.35, 2.7};
  // Every trajectory is evaluated (and returned) over at least the longest horizon: after its own
  // horizon it holds its end offset and end speed (stopping ones stand still), so short and long
  // candidates are judged against the same stretch of clearance. The kinematic limits are checked
  // over the candidate's own horizon only: the hold is a placeholder, replanned before it is reached.

  // Cost weights (Werling's jerk/time/offset/speed terms, plus speed-limit and clearance terms):
  //   C = w_lat_jerk·∫d⃛² + w_lon_jerk·∫s⃛² + w_time·T + w_offset·d(T)² + w_speed·(ṡ(T) − v_limit(s(T)))²
  //       + w_overspeed·∫max(0, v − v_limit(s))² dt
  //       + w_clearance·mean(1 / clearance) + w_unknown·(fraction of points with unknown clearance)
  // (the end-speed term is left out for stopping candidates, which all end at the route end).
  double w_lat_jerk = 0.1;
  double w_lon_jerk = 0.1;
  double w_time = 0.1;
  double w_offset = 1.0;
  double w_speed = 1.0;
  double w_overspeed = 100.0;
  double w_clearance = 1.0;
  double w_unknown = 1.0;

  // Reference line: the route from reference_behind_m behind the car to reference_ahead_m ahead,
  // continued straight for reference_extension_m past the route end, its corners rounded by
  // circular fillets of corner_radius_m (smaller where segments are short; corners sharper than
  // max_corner_rad, i.e. turning back, stay sharp), resampled every reference_spacing_m and
  // smoothed by `smoothing_passes` moving averages of half-width smoothing_half_width_m.
  double reference_behind_m = 15.0;
  double reference_ahead_m = 120.0;
  double reference_extension_m = 20.0;
  double reference_spacing_m = 0.5;
  double corner_radius_m = 6.0;
  double max_corner_rad = 2.6;
  double smoothing_half_width_m = 2.0;
  int smoothing_passes = 2;

  // Temporal consistency (Werling): plan from the previous trajectory's state at the point
  // nearest the car, unless the car is farther than this from it or its speed differs more.
  double replan_max_position_error_m = 0.5;
  double replan_max_speed_error_m_s = 0.5;
};

// OK, or INVALID_ARGUMENT naming the first bad field.
absl::Status ValidateFrenetOptions(const FrenetOptions& options);

enum class Rejection {
  kNone = 0,
  kCurvature,            // |κ| above tan(max_steer)/wheelbase, or a Frenet singularity
  kSpeed,                // above max speed
  kAcceleration,         // beyond the (scaled) accel / brake limits
  kLateralAcceleration,  // v²|κ| above max_lateral_accel_m_s2
  kReversing,            // ṡ < 0: the car cannot back up
  kOvershoot,            // drives past the route end
  kClearance,            // a disc too close to an obstacle or the road edge
};
inline constexpr int kRejectionCount = 8;
const char* RejectionName(Rejection reason);  // "none", "curvature", ...

struct FrenetCandidate {
  double lateral_offset_m = 0.0;
  double horizon_s = 0.0;
  double target_speed_m_s = 0.0;  // end speed (0 for stopping candidates)
  bool stopping = false;
  Rejection rejection = Rejection::kNone;
  double cost = 0.0;             // meaningful when not rejected
  double min_clearance_m = 0.0;  // over the known points (+inf when none is known)
  Trajectory trajectory;
};

struct FrenetPlan {
  // The best candidate, or the emergency stop: full braking (limits.max_brake_m_s2) along the
  // reference line at the car's current offset.
  Trajectory trajectory;
  bool emergency_stop = false;  // = trajectory.emergency_stop
  int sampled = 0;
  int rejected = 0;
  std::array<int, kRejectionCount> rejections{};  // indexed by Rejection (kNone unused)
  double desired_speed_m_s = 0.0;
  double remaining_m = 0.0;  // route length − station
  bool stopping = false;     // stopping mode was active
  FrenetCandidate chosen;    // parameters of the winner (its trajectory moved to `trajectory`)

  int rejected_for(Rejection r) const { return rejections[static_cast<int>(r)]; }
};

// Where the car is: rear-axle pose (map frame), speed, tangential acceleration, and its station
// on the route (from RouteTracker).
struct PlanningInput {
  geo::Pose2 pose;
  double speed_m_s = 0.0;
  double accel_m_s2 = 0.0;
  double route_station_m = 0.0;
  double speed_cap_m_s = 0.0;  // the desired speed's cap this tick, below cruise (0: none)
};

// Immutable after creation; Plan is const and thread-safe (if `clearance` is).
class FrenetPlanner {
 public:
  static absl::StatusOr<FrenetPlanner> Create(const FrenetOptions& options);

  // The best trajectory along `route` from `input`. `clearance` may be null (no clearance checks
  // or costs). `previous`, when given, is the last trajectory this planner returned. All
  // candidates rejected is not an error: the plan is an emergency stop. INVALID_ARGUMENT for a
  // route without points or non-finite / negative-speed input.
  absl::StatusOr<FrenetPlan> Plan(const Route& route, const PlanningInput& input, const ClearanceFn& clearance,
                                  const Trajectory* previous = nullptr) const;

  // Every sampled candidate, evaluated (Plan picks the cheapest feasible one), in sampling order.
  absl::StatusOr<std::vector<FrenetCandidate>> Candidates(const Route& route, const PlanningInput& input,
                                                          const ClearanceFn& clearance,
                                                          const Trajectory* previous = nullptr) const;

  const FrenetOptions& options() const { return options_; }

 private:
  struct Sampling;
  explicit FrenetPlanner(const FrenetOptions& options) : options_(options) {}
  absl::StatusOr<Sampling> Sample(const Route& route, const PlanningInput& input, const ClearanceFn& clearance,
                                  const Trajectory* previous) const;

  FrenetOptions options_;
};

}  // namespace altpilot::planner

#endif  // ALTPILOT_SERVICES_PLANNER_FRENET_PLANNER_H_
