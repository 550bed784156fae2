#include "services/sim/collision.h"

#include <array>
#include <cmath>

namespace altpilot::sim {

std::optional<Collision> FindCollision(const World& world, const geo::Pose2& pose, const VehicleOptions& vehicle) {
  if (!pose.IsFinite()) return std::nullopt;
  const double c = std::cos(pose.theta()), s = std::sin(pose.theta());
  const Eigen::Vector2d forward(c, s), left(-s, c);
  const Eigen::Vector2d rear = pose.translation() - vehicle.rear_overhang_m * forward;
  const double half_width = vehicle.width_m / 2, length = vehicle.length_m;
  // Under a roof is inside the building (the surface under the axle would be the roof's).
  if (world.ClassAt(pose.translation()) == SurfaceClass::kBuilding) return Collision{-1, "a building"};
  const double base = world.HeightAt(pose.translation());
  World::Caster caster(world);
  // (start, direction, length) of each probe in the ground plane.
  struct Probe {
    Eigen::Vector2d from, dir;
    double length;
  };
  const std::array<Probe, 5> probes = {{
      {rear + half_width * left, forward, length},
      {rear, forward, length},
      {rear - half_width * left, forward, length},
      {rear + half_width * left, -left, vehicle.width_m},
      {rear + length * forward + half_width * left, -left, vehicle.width_m},
  }};
  for (const double height : {0.4, 1.0}) {
    for (const Probe& p : probes) {
      const Eigen::Vector3d origin(p.from.x(), p.from.y(), base + height);
      const RayHit hit = caster.Raycast(origin, Eigen::Vector3d(p.dir.x(), p.dir.y(), 0.0), p.length);
      if (hit.surface == SurfaceClass::kBuilding) return Collision{-1, "a building"};
      if (hit.surface == SurfaceClass::kLandmark && IsLandmarkLabel(hit.label)) {
        const int object = static_cast<int>(hit.label - kFirstLandmarkLabel);
        const auto& objects = world.objects();
        const std::string what =
            object >= 0 && object < static_cast<int>(objects.size()) ? objects[object].tag : "an object";
        return Collision{object, what};
      }
    }
  }
  return std::nullopt;
}

}  // namespace altpilot::sim
