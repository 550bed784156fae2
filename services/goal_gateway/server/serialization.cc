#include "services/goal_gateway/server/serialization.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "services/map/server/serialization.h"

namespace altpilot::goal_gateway::server {
namespace {

absl::StatusOr<std::optional<geo::LatLon>> PairOf(bool has_lat, double lat, bool has_lon, double lon,
                                                  const char* lat_name, const char* lon_name) {
  if (!has_lat && !has_lon) return std::optional<geo::LatLon>();
  if (has_lat != has_lon) {
    return absl::InvalidArgumentError(absl::StrCat("give both ", lat_name, " and ", lon_name, ", or neither"));
  }
  if (!std::isfinite(lat) || !std::isfinite(lon) || std::abs(lat) > 90 || std::abs(lon) > 180) {
    return absl::InvalidArgumentError(
        absl::StrCat(lat_name, "/", lon_name, " must be finite degrees (|lat| <= 90, |lon| <= 180)"));
  }
  return std::optional<geo::LatLon>(geo::LatLon{lat, lon});
}

}  // namespace

absl::StatusOr<GoalRequest> FromProto(const v1::GoalRequest& p) {
  GoalRequest q;
  q.text = p.text();
  q.landmark_id = p.landmark_id();
  auto goal = PairOf(p.has_lat(), p.lat(), p.has_lon(), p.lon(), "lat", "lon");
  if (!goal.ok()) return goal.status();
  q.latlon = *goal;
  auto from = PairOf(p.has_from_lat(), p.from_lat(), p.has_from_lon(), p.from_lon(), "from_lat", "from_lon");
  if (!from.ok()) return from.status();
  q.from = *from;
  if (p.has_x() || p.has_y()) {
    if (p.has_x() != p.has_y()) return absl::InvalidArgumentError("give both x and y, or neither");
    if (!std::isfinite(p.x()) || !std::isfinite(p.y())) return absl::InvalidArgumentError("x and y must be finite meters");
    q.xy = Eigen::Vector2d(p.x(), p.y());
  }
  return q;
}

map::Landmark FromProto(const v1::Landmark& p) {
  map::Landmark l;
  l.id = p.id();
  l.position = geo::LatLon{p.position().lat(), p.position().lon()};
  l.tag = p.tag();
  l.osm_ref = p.osm_ref();
  l.revision = p.revision();
  l.source = map::server::FromProto(p.source(), map::LandmarkSource::kUser);
  return l;
}

v1::GoalResolution ToProto(const Resolution& r, const geo::MapProjection& projection) {
  v1::GoalResolution p;
  p.set_description(r.description);
  p.set_backend(r.backend);
  p.set_rule(r.rule);
  const auto candidate = [&projection](const Candidate& c) {
    v1::GoalCandidate out;
    *out.mutable_landmark() = map::server::ToProto(c.landmark, &projection);
    out.set_score(c.score);
    out.set_route_m(c.route_m);
    out.set_off_road_m(c.off_road_m);
    return out;
  };
  if (r.landmark) *p.mutable_landmark() = candidate(*r.landmark);
  for (const auto& c : r.candidates) *p.add_candidates() = candidate(c);
  p.set_ambiguous(r.ambiguous);
  p.set_note(r.note);
  *p.mutable_goal_xy() = map::server::ToProto(r.goal_xy);
  *p.mutable_goal_on_road() = map::server::ToProto(r.goal_on_road);
  *p.mutable_goal_latlon() = map::server::ToProto(r.goal_latlon);
  p.set_goal_snap_m(r.goal_snap_m);
  if (r.dropoff) {
    *p.mutable_dropoff()->mutable_latlon() = map::server::ToProto(r.dropoff->latlon);
    *p.mutable_dropoff()->mutable_xy() = map::server::ToProto(r.dropoff->xy);
    p.mutable_dropoff()->set_walk_m(r.dropoff->walk_m);
    p.mutable_dropoff()->set_via(r.dropoff->via);
  }
  return p;
}

}  // namespace altpilot::goal_gateway::server
