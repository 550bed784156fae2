#include "services/planner/server/serialization.h"

#include <cmath>
#include <limits>
#include <utility>

#include "absl/strings/str_cat.h"
#include "common/grid/grid_codec.h"

namespace altpilot::planner::server {

double EsdfGrid::At(double x, double y) const {
  const double fc = std::floor((x - x_min) / resolution_m);
  const double fr = std::floor((y - y_min) / resolution_m);
  // Compared as doubles first: a far point must not overflow the int conversion.
  if (!(fc >= 0 && fc < cols && fr >= 0 && fr < rows)) return std::numeric_limits<double>::quiet_NaN();
  return data[static_cast<size_t>(fr) * cols + static_cast<size_t>(fc)];
}

absl::StatusOr<EsdfGrid> EsdfFromProto(const v1::Grid2& g, const std::string& field) {
  if (g.origin().theta() != 0.0) {
    return absl::InvalidArgumentError(absl::StrCat(
        field, ": a rotated grid origin is not supported (theta must be 0, got ", g.origin().theta(), ")"));
  }
  if (!std::isfinite(g.origin().x()) || !std::isfinite(g.origin().y())) {
    return absl::InvalidArgumentError(absl::StrCat(field, ".origin has NaN/Inf"));
  }
  if (!std::isfinite(g.resolution_m()) || g.resolution_m() <= 0) {
    return absl::InvalidArgumentError(
        absl::StrCat(field, ".resolution_m = ", g.resolution_m(), " must be finite and > 0"));
  }
  auto cells = grid::Cells(g, kMaxEsdfCells, field);
  if (!cells.ok()) return cells.status();
  EsdfGrid out;
  out.x_min = g.origin().x();
  out.y_min = g.origin().y();
  out.resolution_m = g.resolution_m();
  out.rows = static_cast<int>(g.rows());
  out.cols = static_cast<int>(g.cols());
  out.data = std::move(*cells);
  return out;
}

absl::StatusOr<geo::Pose2> PoseFromProto(const v1::Pose2& p, const std::string& field) {
  if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.theta())) {
    return absl::InvalidArgumentError(
        absl::StrCat(field, " = (", p.x(), ", ", p.y(), ", ", p.theta(), ") has NaN/Inf"));
  }
  return geo::Pose2(p.x(), p.y(), p.theta());
}

absl::StatusOr<PlanTick> FromProto(const v1::PlanRequest& r) {
  if (!r.has_pose()) return absl::InvalidArgumentError("pose is unset: give the car's map-frame pose");
  PlanTick t;
  auto pose = PoseFromProto(r.pose().pose(), "pose.pose");
  if (!pose.ok()) return pose.status();
  t.pose = *pose;
  if (!std::isfinite(r.speed_m_s()) || r.speed_m_s() < 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("speed_m_s = ", r.speed_m_s(), " must be finite and >= 0 (the car cannot back up)"));
  }
  t.speed_m_s = r.speed_m_s();
  if (!std::isfinite(r.dt_s()) || r.dt_s() < 0) {
    return absl::InvalidArgumentError(absl::StrCat("dt_s = ", r.dt_s(), " must be finite and >= 0 (0 = first tick)"));
  }
  t.dt_s = r.dt_s();
  if (!std::isfinite(r.max_speed_m_s()) || r.max_speed_m_s() < 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("max_speed_m_s = ", r.max_speed_m_s(), " must be finite and >= 0 (0 = no cap)"));
  }
  t.max_speed_m_s = r.max_speed_m_s();
  const v1::Grid2& g = r.esdf();
  if (r.has_esdf() && !(g.rows() == 0 && g.cols() == 0 && g.data_size() == 0 && g.cells_q16_zstd().empty())) {
    auto esdf = EsdfFromProto(g, "esdf");
    if (!esdf.ok()) return esdf.status();
    t.esdf = std::make_shared<const EsdfGrid>(std::move(*esdf));
  }
  return t;
}

ClearanceFn MakeClearance(std::shared_ptr<const EsdfGrid> esdf, const geo::Pose2& pose) {
  if (esdf == nullptr) return nullptr;
  const geo::Pose2 map_to_vehicle = pose.inverse();
  return [esdf = std::move(esdf), map_to_vehicle](const Eigen::Vector2d& map_xy) {
    const Eigen::Vector2d v = map_to_vehicle * map_xy;
    return esdf->At(v.x(), v.y());
  };
}

absl::StatusOr<Eigen::Vector2d> GoalFromProto(const v1::PlanRouteRequest& r, const geo::MapProjection& projection) {
  switch (r.goal_case()) {
    case v1::PlanRouteRequest::kGoalXy: {
      const Eigen::Vector2d g(r.goal_xy().x(), r.goal_xy().y());
      if (!g.allFinite()) {
        return absl::InvalidArgumentError(absl::StrCat("goal_xy = (", g.x(), ", ", g.y(), ") has NaN/Inf"));
      }
      return g;
    }
    case v1::PlanRouteRequest::kGoalLatlon: {
      auto g = projection.ToMapChecked({r.goal_latlon().lat(), r.goal_latlon().lon()});
      // Too far from the map is the caller's mistake like any other bad goal, not OUT_OF_RANGE.
      if (!g.ok()) return absl::InvalidArgumentError(absl::StrCat("goal_latlon: ", g.status().message()));
      return *g;
    }
    case v1::PlanRouteRequest::GOAL_NOT_SET:
      break;
  }
  return absl::InvalidArgumentError("goal is unset: give goal_xy (map frame) or goal_latlon");
}

v1::Route ToProto(const Route& route, const std::string& route_id) {
  v1::Route out;
  out.set_route_id(route_id);
  out.mutable_polyline()->Reserve(static_cast<int>(route.polyline.size()));
  for (const Eigen::Vector2d& p : route.polyline) {
    auto* q = out.add_polyline();
    q->set_x(p.x());
    q->set_y(p.y());
  }
  out.set_length_m(route.length_m);
  out.mutable_goal_on_road()->set_x(route.goal_on_road.x());
  out.mutable_goal_on_road()->set_y(route.goal_on_road.y());
  out.set_goal_snap_m(route.goal_snap_m);
  out.set_start_snap_m(route.start_snap_m);
  for (const RouteEdge& e : route.edges) {
    out.add_edges(static_cast<uint32_t>(e.edge));
    out.add_edges_forward(e.forward);
  }
  return out;
}

v1::ControlCommand ToProto(const Command& c) {
  v1::ControlCommand out;
  out.set_steer(c.steer);
  out.set_throttle(c.throttle);
  out.set_brake(c.brake);
  return out;
}

void ToProto(const FrenetPlan& plan, v1::PlanResponse* out) {
  out->mutable_trajectory()->Reserve(static_cast<int>(plan.trajectory.points.size()));
  for (const TrajectoryPoint& p : plan.trajectory.points) {
    auto* q = out->add_trajectory();
    q->set_t_s(p.t_s);
    q->set_x(p.position.x());
    q->set_y(p.position.y());
    q->set_yaw(p.yaw_rad);
    q->set_curvature(p.curvature_1_m);
    q->set_speed_m_s(p.speed_m_s);
    q->set_accel_m_s2(p.accel_m_s2);
  }
  out->set_emergency_stop(plan.emergency_stop);
  out->set_stopping(plan.stopping);
  out->set_candidates(static_cast<uint32_t>(plan.sampled));
  out->set_rejected(static_cast<uint32_t>(plan.rejected));
  for (int r = 1; r < kRejectionCount; ++r) {
    if (plan.rejections[r] > 0) {
      (*out->mutable_rejections())[RejectionName(static_cast<Rejection>(r))] =
          static_cast<uint32_t>(plan.rejections[r]);
    }
  }
}

void ToProto(const RouteProgress& progress, v1::PlanResponse* out) {
  out->set_station_m(progress.station_m);
  out->set_remaining_m(progress.remaining_m);
  out->set_cross_track_m(progress.cross_track_m);
  out->set_heading_error_rad(progress.heading_error_rad);
}

}  // namespace altpilot::planner::server
