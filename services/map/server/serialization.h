#ifndef ALTPILOT_SERVICES_MAP_SERVER_SERIALIZATION_H_
#define ALTPILOT_SERVICES_MAP_SERVER_SERIALIZATION_H_

#include "absl/status/statusor.h"
#include "altpilot/v1/map.pb.h"
#include "common/geo/geodesy.h"
#include "common/geo/se2.h"
#include "services/map/landmark.h"
#include "services/map/landmark_audit.h"
#include "services/map/road_map.h"

// Proto <-> domain conversion for the map service, in one place.
namespace altpilot::map::server {

v1::LatLon ToProto(const geo::LatLon& ll);
v1::Point2 ToProto(const Eigen::Vector2d& p);
v1::Pose2 ToProto(const geo::Pose2& p);
v1::MapFrame ToProto(const geo::MapProjection& projection);
v1::MapInfo ToMapInfo(const RoadMap& map);
v1::RoadPoint ToProto(const RoadPoint& rp, const RoadGraph& graph);
v1::RoadEdge ToProto(const RoadEdge& edge, int id);
// `projection` (may be null) fills position_map.
v1::Landmark ToProto(const Landmark& lm, const geo::MapProjection* projection);
v1::LandmarkChange ToProto(const LandmarkChange& change, const geo::MapProjection* projection);
v1::LandmarkSource ToProto(LandmarkSource source);
v1::Finding ToProto(const Finding& finding, const geo::MapProjection* projection);
v1::FindingKind ToProto(FindingKind kind);
// INVALID_ARGUMENT for FINDING_KIND_UNSPECIFIED or an unknown number.
absl::StatusOr<FindingKind> FromProto(v1::FindingKind kind);

// Validating conversions for request data (INVALID_ARGUMENT naming the field).
absl::StatusOr<Eigen::Vector2d> FromProto(const v1::Point2& p, const char* field);
absl::StatusOr<geo::Pose2> FromProto(const v1::Pose2& p, const char* field);
absl::StatusOr<geo::LatLon> FromProto(const v1::LatLon& ll, const char* field);
absl::StatusOr<Box> FromProto(const v1::Box2& box, const char* field);
absl::StatusOr<LatLonBox> FromProto(const v1::LatLonBox& box, const char* field);
// UNSPECIFIED → `fallback`.
LandmarkSource FromProto(v1::LandmarkSource source, LandmarkSource fallback);

}  // namespace altpilot::map::server

#endif  // ALTPILOT_SERVICES_MAP_SERVER_SERIALIZATION_H_
