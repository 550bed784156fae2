#ifndef ALTPILOT_SERVICES_GOAL_GATEWAY_GOAL_TYPES_H_
#define ALTPILOT_SERVICES_GOAL_GATEWAY_GOAL_TYPES_H_

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/geo/geodesy.h"
#include "services/map/landmark.h"
#include "services/map/road_map.h"

// The goal gateway's domain: what was asked, and the place it resolved to.
namespace altpilot::goal_gateway {

// Exactly one of text, latlon, xy, landmark_id (text may accompany landmark_id).
struct GoalRequest {
  std::string text;
  std::optional<geo::LatLon> latlon;
  std::optional<Eigen::Vector2d> xy;  // the loaded map's frame (a map click)
  std::string landmark_id;
  std::optional<geo::LatLon> from;    // where the rider is (phone GPS), for near-ties
};

struct Candidate {
  map::Landmark landmark;
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();  // the landmark in the map frame
  float score = 0.0f;
  double route_m = -1.0;  // from `from` to the landmark's road point; -1 when not computed
  double off_road_m = -1.0;  // from the landmark to the nearest drivable road; -1 when not computed
};

// Where the rider gets out for a landmark goal (see GoalResolver: along the footways for a place
// off the road, else the nearest road point) and the walk from there.
struct Dropoff {
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();
  geo::LatLon latlon;
  double walk_m = 0.0;
  std::string via = "straight line";  // or "footway"
};

enum class GoalKind { kLandmark, kLatLon, kXy };

struct Resolution {
  GoalKind kind = GoalKind::kLandmark;
  std::string description;  // what is looked for
  std::string backend;      // "offline", "llm:<model>", "offline (llm …)", "latlon", "xy", "landmark_id"
  std::string rule;         // the offline parser's rule
  std::optional<Candidate> landmark;
  std::vector<Candidate> candidates;
  bool ambiguous = false;
  std::string note;
  Eigen::Vector2d goal_xy = Eigen::Vector2d::Zero();       // requested point (map frame)
  Eigen::Vector2d goal_on_road = Eigen::Vector2d::Zero();  // where the car will stop
  geo::LatLon goal_latlon;
  double goal_snap_m = 0.0;
  // Landmark goals: where the car lets the rider out (point goals: none).
  std::optional<Dropoff> dropoff;
  // The map it was resolved on (its frame places every coordinate above).
  std::shared_ptr<const map::RoadMap> map;
};

}  // namespace altpilot::goal_gateway

#endif  // ALTPILOT_SERVICES_GOAL_GATEWAY_GOAL_TYPES_H_
