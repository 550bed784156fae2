#ifndef ALTPILOT_SERVICES_MAP_WALK_NETWORK_H_
#define ALTPILOT_SERVICES_MAP_WALK_NETWORK_H_

#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "common/geo/geodesy.h"
#include "services/map/osm_reader.h"

namespace altpilot::map {

// Where a rider can walk: every highway way but motorways and trunk roads (footways, paths,
// steps, pedestrian streets, cycleways, tracks and the streets' own sidewalks), joined where
// they share OSM nodes, in the map frame. For a place off the road (a memorial in a park), the
// road point a car should let the rider out at is the one the shortest walk reaches, not the
// nearest in a straight line (which may be behind a fence or across a river). Immutable.
class WalkNetwork {
 public:
  WalkNetwork() = default;
  // `drivable`: the highway values a car uses (their nodes are where a walk meets the road).
  static WalkNetwork Build(const std::vector<OsmWay>& ways, const geo::MapProjection& projection,
                           const std::set<std::string>& drivable);

  struct Walk {
    Eigen::Vector2d road_point = Eigen::Vector2d::Zero();  // on a drivable way's centerline
    double walk_m = 0.0;  // from the place: straight to the network, then along it
  };
  // The drivable-road point the shortest walk from `place` reaches, entering the network at a
  // point at most `max_entry_m` from the place, walking at most `max_walk_m` in all; nullopt when
  // no walkable way is that near or none leads to a road within the limit.
  std::optional<Walk> WalkToRoad(const Eigen::Vector2d& place, double max_entry_m, double max_walk_m) const;

  size_t points() const { return points_.size(); }

 private:
  int64_t Cell(const Eigen::Vector2d& p) const;
  std::vector<Eigen::Vector2d> points_;
  std::vector<bool> on_road_;
  std::vector<std::vector<std::pair<int, float>>> next_;
  std::unordered_map<int64_t, std::vector<int>> cells_;
};

}  // namespace altpilot::map

#endif  // ALTPILOT_SERVICES_MAP_WALK_NETWORK_H_
