#ifndef ALTPILOT_SERVICES_GOAL_GATEWAY_SERVER_SERIALIZATION_H_
#define ALTPILOT_SERVICES_GOAL_GATEWAY_SERVER_SERIALIZATION_H_

#include "absl/status/statusor.h"
#include "altpilot/v1/goal.pb.h"
#include "common/geo/geodesy.h"
#include "services/goal_gateway/goal_types.h"
#include "services/map/landmark.h"

// Goal gateway proto <-> domain, in one place.
namespace altpilot::goal_gateway::server {

// INVALID_ARGUMENT naming the field for half a point (lat without lon), NaN, out-of-range degrees.
absl::StatusOr<GoalRequest> FromProto(const v1::GoalRequest& request);
v1::GoalResolution ToProto(const Resolution& resolution, const geo::MapProjection& projection);
// A landmark from the map service (id, position, tag, source, osm_ref, revision).
map::Landmark FromProto(const v1::Landmark& landmark);

}  // namespace altpilot::goal_gateway::server

#endif  // ALTPILOT_SERVICES_GOAL_GATEWAY_SERVER_SERIALIZATION_H_
