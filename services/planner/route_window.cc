#include "services/planner/route_window.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "services/planner/internal/polyline.h"

namespace altpilot::planner {

absl::Status ValidateRouteTrackerOptions(const RouteTrackerOptions& options) {
  auto check = [](const char* field, double v, bool allow_zero) {
    if (std::isfinite(v) && (v > 0 || (allow_zero && v == 0))) return absl::OkStatus();
    return absl::InvalidArgumentError(
        absl::StrCat("route tracker option ", field, " = ", v, " must be ", allow_zero ? ">= 0" : "> 0"));
  };
  if (auto s = check("search_behind_m", options.search_behind_m, true); !s.ok()) return s;
  if (auto s = check("search_ahead_m", options.search_ahead_m, false); !s.ok()) return s;
  if (auto s = check("heading_weight_m", options.heading_weight_m, true); !s.ok()) return s;
  if (auto s = check("lookahead_m", options.lookahead_m, false); !s.ok()) return s;
  return check("waypoint_spacing_m", options.waypoint_spacing_m, false);
}

absl::StatusOr<RouteTracker> RouteTracker::Create(Route route, const RouteTrackerOptions& options) {
  if (auto s = ValidateRouteTrackerOptions(options); !s.ok()) return s;
  if (route.polyline.empty()) return absl::InvalidArgumentError("route has no points");
  if (route.stations.size() != route.polyline.size()) {
    return absl::InvalidArgumentError(
        absl::StrCat("route has ", route.polyline.size(), " points but ", route.stations.size(), " stations"));
  }
  return RouteTracker(std::move(route), options);
}

absl::StatusOr<RouteProgress> RouteTracker::Update(const geo::Pose2& pose) {
  if (!pose.IsFinite()) return absl::InvalidArgumentError("pose for route tracking has NaN/Inf");
  const auto proj = internal::ProjectOntoPolyline(
      route_.polyline, route_.stations, pose.translation(), station_ - options_.search_behind_m,
      station_ + options_.search_ahead_m, pose.theta(), options_.heading_weight_m);
  if (!proj) return absl::InternalError("route has no segment near the last station");
  RouteProgress p;
  p.station_m = proj->station_m;
  p.cross_track_m = proj->lateral_m;
  p.heading_error_rad = geo::WrapAngle(pose.theta() - proj->heading);
  p.remaining_m = std::max(0.0, route_.length_m - proj->station_m);
  p.closest_point = proj->point;
  station_ = proj->station_m;
  return p;
}

std::vector<Eigen::Vector2d> RouteTracker::Waypoints(double s) const {
  return Waypoints(s, options_.lookahead_m, options_.waypoint_spacing_m);
}

std::vector<Eigen::Vector2d> RouteTracker::Waypoints(double s, double lookahead_m, double spacing_m) const {
  const double length = route_.stations.back();
  const double s0 = std::isfinite(s) ? std::clamp(s, 0.0, length) : 0.0;
  std::vector<Eigen::Vector2d> out{internal::PointAtStation(route_.polyline, route_.stations, s0).point};
  if (!(lookahead_m > 0) || !(spacing_m > 0)) return out;
  const double s1 = std::min(length, s0 + lookahead_m);
  for (int k = 1; s0 + k * spacing_m < s1 - 1e-9; ++k) {
    out.push_back(internal::PointAtStation(route_.polyline, route_.stations, s0 + k * spacing_m).point);
  }
  if (s1 > s0) out.push_back(internal::PointAtStation(route_.polyline, route_.stations, s1).point);
  return out;
}

}  // namespace altpilot::planner
