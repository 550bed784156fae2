#include "services/map/server/serialization.h"

#include <cmath>

#include <google/protobuf/util/time_util.h>

#include "absl/strings/str_cat.h"

namespace altpilot::map::server {
namespace {

absl::Status NotFinite(const char* field) {
  return absl::InvalidArgumentError(absl::StrCat(field, ": coordinates must be finite numbers (got NaN or Inf)"));
}

google::protobuf::Timestamp FromMs(int64_t ms) { return google::protobuf::util::TimeUtil::MillisecondsToTimestamp(ms); }

}  // namespace

v1::LatLon ToProto(const geo::LatLon& ll) {
  v1::LatLon out;
  out.set_lat(ll.lat);
  out.set_lon(ll.lon);
  return out;
}

v1::Point2 ToProto(const Eigen::Vector2d& p) {
  v1::Point2 out;
  out.set_x(p.x());
  out.set_y(p.y());
  return out;
}

v1::Pose2 ToProto(const geo::Pose2& p) {
  v1::Pose2 out;
  out.set_x(p.x());
  out.set_y(p.y());
  out.set_theta(p.theta());
  return out;
}

v1::MapFrame ToProto(const geo::MapProjection& projection) {
  v1::MapFrame f;
  f.set_utm_zone(projection.zone());
  f.set_northern(projection.northern());
  *f.mutable_origin() = ToProto(projection.origin());
  f.set_origin_easting_m(projection.origin_easting());
  f.set_origin_northing_m(projection.origin_northing());
  return f;
}

v1::MapInfo ToMapInfo(const RoadMap& map) {
  const MapStats& st = map.stats();
  v1::MapInfo info;
  info.set_path(map.path());
  *info.mutable_frame() = ToProto(map.projection());
  info.set_ways(st.ways);
  info.set_edges(st.edges);
  info.set_nodes(st.nodes);
  info.set_intersections(st.intersections);
  info.set_road_km(st.road_km);
  *info.mutable_bbox()->mutable_min() = ToProto(st.bbox.min);
  *info.mutable_bbox()->mutable_max() = ToProto(st.bbox.max);
  *info.mutable_bbox_map()->mutable_min() = ToProto(st.bbox_map.min);
  *info.mutable_bbox_map()->mutable_max() = ToProto(st.bbox_map.max);
  info.set_osm_landmarks(st.osm_landmarks);
  for (const auto& [tag, n] : st.landmark_tags) (*info.mutable_landmark_tags())[tag] = n;
  info.set_load_ms(st.load_ms);
  info.set_buildings(st.buildings);
  return info;
}

v1::RoadPoint ToProto(const RoadPoint& rp, const RoadGraph& graph) {
  v1::RoadPoint out;
  *out.mutable_point() = ToProto(rp.point);
  out.set_heading(rp.heading);
  out.set_edge_id(rp.edge);
  out.set_lateral_offset_m(rp.lateral_offset_m);
  out.set_station_m(rp.station_m);
  out.set_distance_m(rp.distance_m);
  out.set_width_m(graph.edges[rp.edge].width_m);
  return out;
}

v1::RoadEdge ToProto(const RoadEdge& e, int id) {
  v1::RoadEdge out;
  out.set_id(id);
  out.set_from_node(e.from);
  out.set_to_node(e.to);
  for (const auto& p : e.polyline) *out.add_polyline() = ToProto(p);
  out.set_length_m(e.length_m);
  out.set_width_m(e.width_m);
  out.set_highway(e.highway);
  out.set_name(e.name);
  out.set_forward(e.forward);
  out.set_backward(e.backward);
  out.set_osm_way_id(e.osm_way_id);
  return out;
}

v1::LandmarkSource ToProto(LandmarkSource source) {
  switch (source) {
    case LandmarkSource::kOsm: return v1::LANDMARK_SOURCE_OSM;
    case LandmarkSource::kUser: return v1::LANDMARK_SOURCE_USER;
    case LandmarkSource::kFleet: return v1::LANDMARK_SOURCE_FLEET;
    case LandmarkSource::kAudit: return v1::LANDMARK_SOURCE_AUDIT;
  }
  return v1::LANDMARK_SOURCE_UNSPECIFIED;
}

LandmarkSource FromProto(v1::LandmarkSource source, LandmarkSource fallback) {
  switch (source) {
    case v1::LANDMARK_SOURCE_OSM: return LandmarkSource::kOsm;
    case v1::LANDMARK_SOURCE_USER: return LandmarkSource::kUser;
    case v1::LANDMARK_SOURCE_FLEET: return LandmarkSource::kFleet;
    case v1::LANDMARK_SOURCE_AUDIT: return LandmarkSource::kAudit;
    default: return fallback;
  }
}

v1::Landmark ToProto(const Landmark& lm, const geo::MapProjection* projection) {
  v1::Landmark out;
  out.set_id(lm.id);
  *out.mutable_position() = ToProto(lm.position);
  if (projection) *out.mutable_position_map() = ToProto(projection->ToMap(lm.position));
  out.set_tag(lm.tag);
  out.set_source(ToProto(lm.source));
  out.set_osm_ref(lm.osm_ref);
  *out.mutable_created() = FromMs(lm.created_ms);
  *out.mutable_updated() = FromMs(lm.updated_ms);
  out.set_revision(lm.revision);
  return out;
}

v1::LandmarkChange ToProto(const LandmarkChange& c, const geo::MapProjection* projection) {
  v1::LandmarkChange out;
  switch (c.kind) {
    case LandmarkChange::Kind::kCreated: out.set_kind(v1::LandmarkChange::CREATED); break;
    case LandmarkChange::Kind::kUpdated: out.set_kind(v1::LandmarkChange::UPDATED); break;
    case LandmarkChange::Kind::kDeleted: out.set_kind(v1::LandmarkChange::DELETED); break;
  }
  out.set_revision(c.revision);
  out.set_landmark_id(c.landmark.id);
  *out.mutable_landmark() = ToProto(c.landmark, projection);
  *out.mutable_time() = FromMs(c.time_ms);
  return out;
}

absl::StatusOr<Eigen::Vector2d> FromProto(const v1::Point2& p, const char* field) {
  if (!std::isfinite(p.x()) || !std::isfinite(p.y())) return NotFinite(field);
  return Eigen::Vector2d(p.x(), p.y());
}

absl::StatusOr<geo::Pose2> FromProto(const v1::Pose2& p, const char* field) {
  if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.theta())) return NotFinite(field);
  return geo::Pose2(p.x(), p.y(), p.theta());
}

absl::StatusOr<geo::LatLon> FromProto(const v1::LatLon& ll, const char* field) {
  const geo::LatLon out{ll.lat(), ll.lon()};
  if (auto s = geo::ValidateLatLon(out, field); !s.ok()) return s;
  return out;
}

absl::StatusOr<Box> FromProto(const v1::Box2& box, const char* field) {
  auto a = FromProto(box.min(), field);
  if (!a.ok()) return a.status();
  auto b = FromProto(box.max(), field);
  if (!b.ok()) return b.status();
  if (a->x() > b->x() || a->y() > b->y()) {
    return absl::InvalidArgumentError(absl::StrCat(field, ": min must be <= max on both axes"));
  }
  return Box{*a, *b};
}

absl::StatusOr<LatLonBox> FromProto(const v1::LatLonBox& box, const char* field) {
  LatLonBox out{{box.min().lat(), box.min().lon()}, {box.max().lat(), box.max().lon()}};
  if (auto s = ValidateBox(out); !s.ok()) return absl::InvalidArgumentError(absl::StrCat(field, ": ", s.message()));
  return out;
}

v1::FindingKind ToProto(FindingKind kind) {
  switch (kind) {
    case FindingKind::kMissing: return v1::LIKELY_MISSING;
    case FindingKind::kMisplaced: return v1::LIKELY_MISPLACED;
    case FindingKind::kMislabeled: return v1::LIKELY_MISLABELED;
    case FindingKind::kCandidateNew: return v1::CANDIDATE_NEW;
  }
  return v1::FINDING_KIND_UNSPECIFIED;
}

absl::StatusOr<FindingKind> FromProto(v1::FindingKind kind) {
  switch (kind) {
    case v1::LIKELY_MISSING: return FindingKind::kMissing;
    case v1::LIKELY_MISPLACED: return FindingKind::kMisplaced;
    case v1::LIKELY_MISLABELED: return FindingKind::kMislabeled;
    case v1::CANDIDATE_NEW: return FindingKind::kCandidateNew;
    default: break;
  }
  return absl::InvalidArgumentError(absl::StrCat("finding kind ", static_cast<int>(kind), " is not one of 1-4"));
}

v1::Finding ToProto(const Finding& f, const geo::MapProjection* projection) {
  v1::Finding out;
  out.set_id(f.id);
  out.set_kind(ToProto(f.kind));
  out.set_landmark_id(f.landmark_id);
  out.set_tag(f.tag);
  const bool located = f.status == FindingStatus::kOpen || f.confidence > 0;
  if (located) {
    *out.mutable_position() = ToProto(f.position);
    *out.mutable_proposed_position() = ToProto(f.proposed_position);
    if (projection != nullptr) {
      *out.mutable_position_map() = ToProto(projection->ToMap(f.position));
      *out.mutable_proposed_position_map() = ToProto(projection->ToMap(f.proposed_position));
    }
  }
  out.set_proposed_tag(f.proposed_tag);
  out.set_confidence(f.confidence);
  out.set_passes(static_cast<uint32_t>(f.passes));
  out.set_seen(static_cast<uint32_t>(f.seen));
  out.set_drives(static_cast<uint32_t>(f.drives));
  out.set_detections(static_cast<uint32_t>(f.detections));
  out.set_position_sd_m(f.position_sd_m);
  out.set_status(f.status == FindingStatus::kAccepted   ? v1::ACCEPTED
                 : f.status == FindingStatus::kRejected ? v1::REJECTED
                                                        : v1::OPEN);
  out.set_resolved_by(f.resolved_by);
  out.set_applied_revision(f.applied_revision);
  return out;
}

}  // namespace altpilot::map::server
