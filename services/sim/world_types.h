#ifndef ALTPILOT_SERVICES_SIM_WORLD_TYPES_H_
#define ALTPILOT_SERVICES_SIM_WORLD_TYPES_H_

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

// Value types of the simulated world (the truth). World frame = the true map frame: meters,
// x east, y north, z up, z = 0 at the road surface.
namespace altpilot::sim {

// What a ray hit. Stored per LiDAR point (evaluation only) and per camera pixel.
enum class SurfaceClass : uint8_t {
  kNone = 0,  // no return (sky, out of range, dropout)
  kRoad = 1,
  kSidewalk = 2,
  kCurb = 3,
  kBuilding = 4,
  kGround = 5,
  kLandmark = 6,
};

const char* SurfaceClassName(SurfaceClass c);

// Per-pixel / per-point label: the class for surfaces, kFirstLandmarkLabel + object index for
// landmark objects (so every landmark instance has its own label).
using Label = uint16_t;
inline constexpr Label kFirstLandmarkLabel = 256;
inline Label LabelOf(SurfaceClass c) { return static_cast<Label>(c); }
inline Label LandmarkLabel(int object_index) { return static_cast<Label>(kFirstLandmarkLabel + object_index); }
inline bool IsLandmarkLabel(Label l) { return l >= kFirstLandmarkLabel; }

// A solid part of a landmark object, in the object's frame (origin on the ground at the object's
// position, x along the object's yaw). Cylinders are vertical.
struct Primitive {
  enum class Shape : uint8_t { kCylinder, kBox };
  Shape shape = Shape::kBox;
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();  // center in the object frame, meters
  double z_min = 0.0, z_max = 1.0;                    // vertical extent above the ground, meters
  double radius = 0.1;                                // kCylinder
  Eigen::Vector2d half_extent = {0.5, 0.5};           // kBox: half sizes along object x / y
};

// A physical object standing for a language landmark ("bench", "stop sign"), or a distractor.
struct LandmarkObject {
  std::string tag;                                   // the landmark's text ("bench")
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // world frame
  double yaw = 0.0;                                  // radians; objects face the road
  std::vector<Primitive> parts;
  std::string osm_ref;                               // "node/<id>" when it came from the map file
  // Not of a landmark kind (a parked car, a pole, a tree): never in any map, `tag` is its kind
  // text ("car", "pole", "tree"), what a camera's vision-language model would see in it.
  bool distractor = false;
};

// One ray's result.
struct RayHit {
  double range = 0.0;  // meters along the (unit) ray; meaningless when label == kNone
  Label label = 0;
  SurfaceClass surface = SurfaceClass::kNone;
  // Unit normal of the surface at the hit (world frame), for intensity models.
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();
};

}  // namespace altpilot::sim

#endif  // ALTPILOT_SERVICES_SIM_WORLD_TYPES_H_
