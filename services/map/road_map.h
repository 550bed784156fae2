#ifndef ALTPILOT_SERVICES_MAP_ROAD_MAP_H_
#define ALTPILOT_SERVICES_MAP_ROAD_MAP_H_

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "common/geo/geodesy.h"
#include "common/geo/se2.h"
#include "services/map/landmark.h"
#include "services/map/road_graph.h"
#include "services/map/road_graph_builder.h"
#include "services/map/road_index.h"
#include "services/map/walk_network.h"

namespace altpilot::map {

struct MapOptions {
  RoadOptions roads;
  // Spacing of the centerline samples used for the "v closest road points" query (meters).
  double sample_spacing_m = 1.0;
  // What a map file may span, so that the cost of sampling it is bounded by its size: the
  // diagonal of the drivable network's box, and the distance between two consecutive nodes of a
  // drivable way (a real long straight segment is a few km). A 257-byte file with two nodes on
  // opposite sides of the earth would otherwise be a 20,000 km road of 2.5 GB of samples.
  double max_extent_km = 300.0;
  double max_segment_km = 30.0;
};

absl::Status ValidateMapOptions(const MapOptions& options);

// A building footprint in the map frame (closed ring), for the simulator's world.
struct Building {
  std::vector<Eigen::Vector2d> footprint;
  double height_m = 0.0;  // NaN when the file gives none
};

struct MapStats {
  int ways = 0;  // drivable OSM ways
  int edges = 0;
  int nodes = 0;
  int intersections = 0;
  double road_km = 0.0;
  LatLonBox bbox;  // of the drivable road network
  Box bbox_map;
  int osm_landmarks = 0;
  std::map<std::string, int> landmark_tags;  // tag -> count among the OSM landmarks
  int buildings = 0;
  int64_t missing_locations = 0;
  // Nodes with a place key and how many became landmarks; the others by "key=value" (OsmExtract).
  int64_t place_nodes = 0;
  int64_t place_nodes_imported = 0;
  std::map<std::string, int64_t> unmapped_place_kinds;
  double load_ms = 0.0;
};

// One loaded OSM map: its frame, road graph, spatial index, OSM landmarks and buildings.
// Immutable after Load, so it is shared between threads without locking.
class RoadMap {
 public:
  static absl::StatusOr<std::shared_ptr<const RoadMap>> Load(const std::string& path, const MapOptions& options = {});

  const std::string& path() const { return path_; }
  const geo::MapProjection& projection() const { return projection_; }
  const RoadGraph& graph() const { return graph_; }
  const RoadIndex& index() const { return *index_; }
  const MapStats& stats() const { return stats_; }
  const std::vector<Building>& buildings() const { return buildings_; }
  // The file's tagged nodes as landmarks (source osm, osm_ref "node/<id>", no store id).
  const std::vector<Landmark>& osm_landmarks() const { return osm_landmarks_; }
  // The ways a rider can walk (footways, paths, streets), for drop-offs at places off the road.
  const WalkNetwork& walks() const { return walks_; }

  // `count` poses drawn uniformly on the road surface (see RoadIndex::SamplePose); deterministic
  // for a seed.
  std::vector<geo::Pose2> SamplePoses(int count, uint64_t seed, bool both_directions) const;

 private:
  explicit RoadMap(geo::MapProjection projection) : projection_(projection) {}

  std::string path_;
  geo::MapProjection projection_;
  RoadGraph graph_;
  std::unique_ptr<RoadIndex> index_;
  WalkNetwork walks_;
  MapStats stats_;
  std::vector<Building> buildings_;
  std::vector<Landmark> osm_landmarks_;
};

}  // namespace altpilot::map

#endif  // ALTPILOT_SERVICES_MAP_ROAD_MAP_H_
