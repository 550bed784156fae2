#ifndef ALTPILOT_SERVICES_SIM_GIVEN_MAP_H_
#define ALTPILOT_SERVICES_SIM_GIVEN_MAP_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "absl/status/status.h"
#include "services/map/road_map.h"
#include "services/sim/map_corruption.h"

namespace altpilot::sim {

// The road network of the map the car is given, in the world's map frame (before the frame
// shift): one polyline per world graph edge (same topology, graph nodes shared) and its width.
struct GivenRoads {
  std::vector<Eigen::Vector2d> nodes;  // per world graph node
  struct Edge {
    std::vector<Eigen::Vector2d> polyline;  // from nodes[from] to nodes[to], vertices <= 10 m apart
    double width_m = 0.0;
  };
  std::vector<Edge> edges;  // per world graph edge
  // The offset of the given centerlines from the (transformed) world's, as a function of the
  // world position: given vertex = transform(p) + trace.At(p) (before the frame shift).
  SmoothField trace;
};

// Points along the world's road network at most `spacing_m` apart (vertices included).
std::vector<Eigen::Vector2d> NetworkSamples(const map::RoadGraph& graph, double spacing_m);

// The transform that moves the truth onto the given map (scale about the frame's origin, warp
// fitted to the network so that its largest displacement on the roads is warp_m); shift 0.
// Precondition: `options` valid.
CorruptionTransform MakeTruthTransform(const map::RoadMap& world_map, const CorruptionOptions& options);

// The given road network: every world vertex p (densified to <= 10 m) at transform(p) + trace(p),
// with trace a SmoothField of amplitude trace_offset_m and correlation trace_correlation_m
// (how an OSM trace sits beside the real road; it does not move the truth), and every way's width
// × (1 + U(−e, e)/100), e = width_error_pct, drawn per OSM way. Sets transform->shift so that the
// given map, loaded from its file, has its origin where the transform puts it.
// Preconditions: `options` valid, transform->shift zero.
GivenRoads BuildGivenRoads(const map::RoadMap& world_map, const CorruptionOptions& options,
                           CorruptionTransform* transform);

// Writes the map the car is given, as files the map service loads like any other map:
//   `osm_path`: `roads` (one way per graph edge, graph nodes shared, so the topology is the
//     world's; highway, name, oneway and junction of the world's edge, the given width);
//   `geojson_path`: the given landmarks (after coverage, noise, false negatives and false
//     positives) as a GeoJSON FeatureCollection for ImportGeoJson / `altpilot landmarks import`.
// Coordinates go back to WGS84 through `world_map`'s projection (landmark positions less
// `transform.shift`), so the given map loads with the frame `transform` maps into, and poses
// compare directly. Both files are written atomically (temp + rename).
absl::Status WriteGivenMap(const map::RoadMap& world_map, const GivenRoads& roads,
                           const CorruptionTransform& transform, const CorruptedLandmarks& landmarks,
                           const std::string& osm_path, const std::string& geojson_path);

}  // namespace altpilot::sim

#endif  // ALTPILOT_SERVICES_SIM_GIVEN_MAP_H_
