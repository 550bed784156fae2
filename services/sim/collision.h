#ifndef ALTPILOT_SERVICES_SIM_COLLISION_H_
#define ALTPILOT_SERVICES_SIM_COLLISION_H_

#include <optional>
#include <string>

#include "common/geo/se2.h"
#include "services/sim/vehicle_model.h"
#include "services/sim/world.h"

namespace altpilot::sim {

// What the vehicle's body ran into: a world object (landmark or distractor) or a building.
struct Collision {
  int object = -1;   // World::objects() index; -1 for a building
  std::string what;  // "a building", or the object's kind text ("bench", "tree")
};

// Whether the body's footprint (VehicleOptions::length_m × width_m, rear_overhang_m behind the
// rear axle) at `pose` touches an object or a building. The footprint is probed by horizontal rays
// at 0.4 m and 1.0 m above the surface under the rear axle: along its left edge, centerline and
// right edge from the rear end to the front, and across its front and rear ends. Curbs and
// sidewalks (at most a few decimeters) are below the rays; a pole thinner than the gap between the
// probes (0.9 m across) can pass between the edge and the centerline. A step shorter than the
// body cannot jump over an object: the probes at the new pose cover the path since the last one.
std::optional<Collision> FindCollision(const World& world, const geo::Pose2& pose, const VehicleOptions& vehicle);

}  // namespace altpilot::sim

#endif  // ALTPILOT_SERVICES_SIM_COLLISION_H_
