#ifndef ALTPILOT_SERVICES_PLANNER_SERVER_SERIALIZATION_H_
#define ALTPILOT_SERVICES_PLANNER_SERVER_SERIALIZATION_H_

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "absl/status/statusor.h"
#include "altpilot/v1/planner.pb.h"
#include "common/geo/geodesy.h"
#include "common/geo/se2.h"
#include "services/planner/controllers.h"
#include "services/planner/frenet_planner.h"
#include "services/planner/route_planner.h"
#include "services/planner/route_window.h"

// Proto <-> domain conversion for the planner, in one place.
namespace altpilot::planner::server {

// Perception's ESDF in the Grid2 layout, vehicle frame (x forward, y left, origin at the rear
// axle): cell (row r, col c) covers x ∈ x_min + [c, c + 1)·resolution, y ∈ y_min + [r, r + 1)·
// resolution, so rows run along y and columns along x; data[r·cols + c], meters, positive on road.
struct EsdfGrid {
  double x_min = 0.0, y_min = 0.0;
  double resolution_m = 0.1;
  int rows = 0, cols = 0;
  std::vector<float> data;

  // The value of the cell holding vehicle-frame point (x, y); NaN outside the grid.
  double At(double x, double y) const;
};

// The largest grid accepted (cells): a 400 m square at 0.1 m, far beyond any perception range.
inline constexpr uint64_t kMaxEsdfCells = uint64_t{1} << 24;

// Validated inputs of one Plan tick.
struct PlanTick {
  geo::Pose2 pose;  // rear axle, map frame
  double speed_m_s = 0.0;
  double dt_s = 0.0;
  double max_speed_m_s = 0.0;  // a cap below the cruise speed this tick; 0 = none
  std::shared_ptr<const EsdfGrid> esdf;  // null: no clearance checks
};

// INVALID_ARGUMENT naming the field for a NaN/Inf pose, a non-finite or negative speed, a
// negative or non-finite dt_s, or an inconsistent ESDF (rows·cols ≠ data size, more than
// kMaxEsdfCells, resolution ≤ 0, non-finite or rotated origin). An ESDF without cells counts as
// unset.
absl::StatusOr<PlanTick> FromProto(const v1::PlanRequest& request);

absl::StatusOr<EsdfGrid> EsdfFromProto(const v1::Grid2& grid, const std::string& field);

// The Frenet planner's clearance lookup for a tick: a map-frame point is moved into the vehicle
// frame of `pose` (the pose the ESDF was computed at) and read from the nearest cell; NaN
// (unknown) outside the grid. Null `esdf` gives a null function (no clearance checks). The
// function shares ownership of the grid and is thread-safe.
ClearanceFn MakeClearance(std::shared_ptr<const EsdfGrid> esdf, const geo::Pose2& pose);

// INVALID_ARGUMENT naming `field` for NaN/Inf.
absl::StatusOr<geo::Pose2> PoseFromProto(const v1::Pose2& pose, const std::string& field);

// The goal in the map frame: goal_xy as given, goal_latlon through `projection`. INVALID_ARGUMENT
// when neither is set, for non-finite values, or for a lat/lon the projection cannot place.
absl::StatusOr<Eigen::Vector2d> GoalFromProto(const v1::PlanRouteRequest& request,
                                              const geo::MapProjection& projection);

v1::Route ToProto(const Route& route, const std::string& route_id);

v1::ControlCommand ToProto(const Command& command);

// The plan's trajectory, emergency/stopping flags, candidate and rejection counts (one map entry
// per reason that rejected at least one candidate, keyed by RejectionName).
void ToProto(const FrenetPlan& plan, v1::PlanResponse* out);

// Station, remaining distance, cross-track and heading error along the route.
void ToProto(const RouteProgress& progress, v1::PlanResponse* out);

}  // namespace altpilot::planner::server

#endif  // ALTPILOT_SERVICES_PLANNER_SERVER_SERIALIZATION_H_
