#ifndef ALTPILOT_SERVICES_SIM_DISTRACTORS_H_
#define ALTPILOT_SERVICES_SIM_DISTRACTORS_H_

#include <vector>

#include "services/map/road_map.h"
#include "services/sim/world.h"
#include "services/sim/world_types.h"

namespace altpilot::sim {

// The world's distractors (WorldOptions: parked cars, poles, trees), seeded by options.seed;
// every one has distractor = true and its kind text as tag ("car", "pole", "tree"). A kind whose
// shape is that of one of `landmarks`' tags is left out.
// Parked cars: on edges at least 6 m wide, on both sides where two rows of cars leave a 3 m
// through lane (6.9 m), else on one side drawn per edge; slots of 6.5 m from 12 m after the
// edge's start to 12 m before its end (clear of intersections), each holding a car with
// probability parked_car_share, its long side 0.15 m inside the road edge. None where the road
// turns more than 0.1 rad under the car, none whose corner comes within 0.5 m of another road's
// surface.
// Poles and trees: PlaceLandmarkObjects with their density, on sidewalks.
// Precondition: `options` valid.
std::vector<LandmarkObject> PlaceDistractors(const map::RoadMap& map, const WorldOptions& options,
                                             const std::vector<LandmarkObject>& landmarks);

}  // namespace altpilot::sim

#endif  // ALTPILOT_SERVICES_SIM_DISTRACTORS_H_
