// World::Build with the map's own landmark objects, then the distractors. In its own file so
// that code building worlds from explicit objects does not link the landmark shapes.
#include <iterator>

#include "services/sim/distractors.h"
#include "services/sim/landmark_objects.h"
#include "services/sim/world.h"

namespace altpilot::sim {

absl::StatusOr<std::unique_ptr<World>> World::Build(std::shared_ptr<const map::RoadMap> map,
                                                    const WorldOptions& options) {
  if (map == nullptr) return absl::InvalidArgumentError("world: no map");
  if (auto s = ValidateWorldOptions(options); !s.ok()) return s;
  std::vector<LandmarkObject> objects;
  if (options.landmarks_from_osm) objects = ObjectsForOsmLandmarks(*map);
  if (objects.empty() && options.place_when_no_landmarks) {
    if (auto s = ValidatePlacementOptions(options.placement); !s.ok()) return s;
    objects = PlaceLandmarkObjects(*map, options.placement);
  }
  std::vector<LandmarkObject> distractors = PlaceDistractors(*map, options, objects);
  objects.insert(objects.end(), std::make_move_iterator(distractors.begin()),
                 std::make_move_iterator(distractors.end()));
  return Build(std::move(map), options, std::move(objects));
}

}  // namespace altpilot::sim
