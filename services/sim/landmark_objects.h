#ifndef ALTPILOT_SERVICES_SIM_LANDMARK_OBJECTS_H_
#define ALTPILOT_SERVICES_SIM_LANDMARK_OBJECTS_H_

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "services/map/road_map.h"
#include "services/sim/world_types.h"

namespace altpilot::sim {

// The physical shape of a landmark of a given tag: a pole for "street lamp", a plate on a pole
// for "stop sign", a seat with a backrest for "bench", a shelter for "bus stop", ... Tags are
// matched by keywords (documented in the .cc); an unknown tag gets a generic 0.8 × 0.8 × 1.2 m box.
// Markings on the road surface ("crosswalk", "speed bump") have no standing object: empty.
std::vector<Primitive> ShapeForTag(std::string_view tag);

// Landmark objects placed along the roads of a map that has no tagged landmarks (the CARLA
// towns), as the paper's CARLA experiments did.
struct PlacementOptions {
  uint64_t seed = 1;
  // Objects per km of road centerline.
  double density_per_km = 10.0;
  // Tags to draw from, uniformly ("tree" is not one by default: trees are the world's distractors).
  std::vector<std::string> tags = {"bench",     "street lamp", "stop sign", "traffic signals", "bus stop",
                                   "fountain",  "mailbox",     "fire hydrant", "trash can",    "atm",
                                   "information board", "bicycle parking", "telephone booth"};
  // Distance of an object from the road edge onto the sidewalk, meters [min, max].
  double edge_offset_min_m = 0.6;
  double edge_offset_max_m = 2.0;
  // Objects closer than this to each other are re-drawn (meters).
  double min_spacing_m = 6.0;
};

absl::Status ValidatePlacementOptions(const PlacementOptions& options);

// Seeded: the same map and options give the same objects. Objects stand off every road surface;
// invalid options (see ValidatePlacementOptions) give no objects.
std::vector<LandmarkObject> PlaceLandmarkObjects(const map::RoadMap& map, const PlacementOptions& options);

// Objects for the map's own OSM landmarks, at their positions, facing the nearest road. Road
// markings get no object; nodes on a road (crossings, traffic signals) are moved to its sidewalk.
std::vector<LandmarkObject> ObjectsForOsmLandmarks(const map::RoadMap& map);

}  // namespace altpilot::sim

#endif  // ALTPILOT_SERVICES_SIM_LANDMARK_OBJECTS_H_
