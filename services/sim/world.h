#ifndef ALTPILOT_SERVICES_SIM_WORLD_H_
#define ALTPILOT_SERVICES_SIM_WORLD_H_

#include <memory>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "absl/status/statusor.h"
#include "services/map/road_map.h"
#include "services/sim/landmark_objects.h"
#include "services/sim/world_types.h"

namespace altpilot::sim {

namespace internal {
struct WorldCore;
struct CasterState;
}  // namespace internal

// Every knob of the simulated world. Heights in meters above the road surface (z = 0).
struct WorldOptions {
  // Resolution of the surface height/class raster (meters per cell). The curb face is resolved
  // at this scale, so keep it <= the curb width.
  double resolution_m = 0.1;
  // Side of one lazily built raster tile, in cells (memory per tile ≈ 3 bytes × cells²); a
  // multiple of the 16-cell blocks of the ray caster's coarse grid.
  int tile_cells = 512;
  // Tiles kept in memory (least recently used are dropped and rebuilt on demand).
  int max_cached_tiles = 64;
  // Cross-section beside every road ribbon (of the way's true width): a curb of this width and
  // height, then a sidewalk at curb height.
  double curb_width_m = 0.15;
  double curb_height_m = 0.15;
  // Curbs vary (when curb_variation): per OSM way a height ~ U(curb_height_min_m,
  // curb_height_max_m), or none at all (sidewalk flush with the road) for a share no_curb_share of
  // the ways; and driveways: gaps of driveway_width_m where curb and sidewalk are at road level,
  // one per driveway_spacing_m of curb on average (0 = none). Drawn from `seed`. Without
  // curb_variation every road has curb_height_m everywhere. Off in a default-constructed
  // WorldOptions (the plain world, a building block); on in RealisticWorldOptions(), which a
  // Scenario starts from.
  bool curb_variation = false;
  double curb_height_min_m = 0.0;
  double curb_height_max_m = 0.20;
  double no_curb_share = 0.15;
  double driveway_spacing_m = 40.0;
  double driveway_width_m = 4.0;
  // Distractors: objects of the world that are not landmarks of any map (LandmarkObject::distractor):
  // parked cars (4.5 × 1.8 × 1.5 m boxes on the road at its edge) over parked_car_share of the
  // curb length of roads at least 6 m wide, and poles and trees on the sidewalks (per km of road).
  // Drawn from `seed`. Their tags are "car", "pole", "tree"; a kind that is also a landmark kind
  // of this world is left out (its unmapped objects are already the unmapped share of the map).
  // None in a default-constructed WorldOptions; see RealisticWorldOptions().
  double parked_car_share = 0.0;
  double pole_density_per_km = 0.0;
  double tree_density_per_km = 0.0;
  uint64_t seed = 1;
  double sidewalk_width_m = 2.5;
  // Flat ground beyond the sidewalks (lawn, verge).
  double ground_height_m = 0.10;
  // Buildings whose OSM footprint gives no height.
  double default_building_height_m = 9.0;
  bool buildings = true;
  // Landmark objects: the map's OSM landmarks, or when it has none, objects placed along the
  // roads (PlacementOptions; seeded).
  bool landmarks_from_osm = true;
  bool place_when_no_landmarks = true;
  PlacementOptions placement;
};

absl::Status ValidateWorldOptions(const WorldOptions& options);

// The simulator's default world: WorldOptions{} with curb variation on and distractors (parked
// cars over 25 % of the curb length, 10 poles and 10 trees per km of road).
WorldOptions RealisticWorldOptions();

// The truth the sensors see: a 2.5D surface (road ribbons, curbs, sidewalks, ground, extruded
// buildings) rasterized lazily in tiles, plus 3D landmark objects (cylinders and boxes). Ray
// casting walks nested grids (tiles and 16×16-cell blocks with their maximum height, then fine
// cells) and tests the objects registered in the blocks it crosses; the rays of one vertical
// fan share one walk (Caster::RaycastFan).
// Thread-safety: Raycast may be called from several threads (the tile cache is locked).
class World {
 public:
  // The world of `map` with the landmark objects of its OSM landmarks (or placed along its roads,
  // see WorldOptions), then its distractors (PlaceDistractors): objects() holds the landmark-kind
  // objects first. INVALID_ARGUMENT for bad options or a null map.
  static absl::StatusOr<std::unique_ptr<World>> Build(std::shared_ptr<const map::RoadMap> map,
                                                      const WorldOptions& options);
  // The same with the given objects instead (object i gets LandmarkLabel(i)); every object stands
  // on the road-side surface under its position (sidewalk, ground; never on a roof).
  static absl::StatusOr<std::unique_ptr<World>> Build(std::shared_ptr<const map::RoadMap> map,
                                                      const WorldOptions& options,
                                                      std::vector<LandmarkObject> objects);
  ~World();

  // First surface hit by the ray origin + t·dir, 0 < t <= max_range (dir must be unit length).
  // A ray starting below the surface hits at t = 0; a non-finite ray, or one starting farther
  // than 10^6 m from the map origin, hits nothing.
  RayHit Raycast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double max_range) const;
  // Reference implementation for tests and benchmarks: marches the ray in steps of resolution/4
  // (refined by bisection) and tests every object, with no acceleration structure. Same results
  // as Raycast up to the step size.
  RayHit RaycastBruteForce(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double max_range) const;
  // The same with steps of step_m (> 0) meters.
  RayHit RaycastBruteForce(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double max_range,
                           double step_m) const;

  // Casts the rays of one sensor frame. It keeps the raster tiles it has touched (up to 16) pinned,
  // so only a ray entering a tile it does not hold takes the world's cache lock; World::Raycast
  // is the same with a fresh caster per ray. Not thread-safe: one per thread; the world must
  // outlive it.
  class Caster {
   public:
    explicit Caster(const World& world);
    ~Caster();
    Caster(const Caster&) = delete;
    Caster& operator=(const Caster&) = delete;

    RayHit Raycast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double max_range);
    RayHit RaycastBruteForce(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double max_range);
    double HeightAt(const Eigen::Vector2d& xy);

    // The rays from `origin` along (heading, slopes[i]) / |(heading, slopes[i])| for a unit
    // horizontal heading and slopes (meters up per meter across) in ascending order: a fan in
    // one vertical half-plane, like the beams of one LiDAR firing or the pixels of one column of
    // a level camera. hits[i] is what Raycast gives for ray i, found by one walk along the plane
    // for the whole fan. Slopes out of order are cast one by one. Precondition:
    // hits.size() == slopes.size().
    void RaycastFan(const Eigen::Vector3d& origin, const Eigen::Vector2d& heading, std::span<const double> slopes,
                    double max_range, std::span<RayHit> hits);

   private:
    const internal::WorldCore& core_;
    std::unique_ptr<internal::CasterState> state_;
  };

  // Surface height and class at a world point (what a car's wheels stand on).
  double HeightAt(const Eigen::Vector2d& xy) const;
  SurfaceClass ClassAt(const Eigen::Vector2d& xy) const;

  const std::vector<LandmarkObject>& objects() const;
  const map::RoadMap& map() const;
  const WorldOptions& options() const;

 private:
  struct Impl;
  explicit World(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace altpilot::sim

#endif  // ALTPILOT_SERVICES_SIM_WORLD_H_
