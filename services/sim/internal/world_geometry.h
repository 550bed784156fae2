#ifndef ALTPILOT_SERVICES_SIM_INTERNAL_WORLD_GEOMETRY_H_
#define ALTPILOT_SERVICES_SIM_INTERNAL_WORLD_GEOMETRY_H_

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "absl/status/statusor.h"
#include "services/map/road_map.h"
#include "services/sim/internal/world_primitives.h"
#include "services/sim/world.h"

namespace altpilot::sim::internal {

// Cells per side of a coarse block of the ray caster (the block stores its min/max height).
inline constexpr int kBlockCells = 16;

// Heights are stored as int16 centimeters (±327 m) in the raster.
inline int16_t ToCm(double h) { return static_cast<int16_t>(std::clamp(std::lround(h * 100.0), -32767L, 32767L)); }
inline double FromCm(int16_t cm) { return cm * 0.01; }

inline int64_t FloorDiv(int64_t a, int64_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

// One straight piece of a road centerline and the road's half width (meters, world frame), with
// the height of its curb and sidewalk, and its driveways: along the edge, the stations s with
// (s + gap_phase) mod gap_period < gap_width are at road level (gap_period 0: no driveways).
struct Segment {
  Eigen::Vector2d a = Eigen::Vector2d::Zero(), b = Eigen::Vector2d::Zero();
  double half_width = 0.0;
  int16_t curb_cm = 0;
  double station0 = 0.0;  // edge station at a
  double gap_period = 0.0, gap_phase = 0.0, gap_width = 0.0;

  // Curb/sidewalk height beside the point at distance t from a along the segment.
  int16_t CurbAt(double t) const {
    if (gap_period <= 0) return curb_cm;
    return std::fmod(station0 + t + gap_phase, gap_period) < gap_width ? int16_t{0} : curb_cm;
  }
};

struct BuildingShape {
  std::vector<Eigen::Vector2d> ring;  // open ring (the closing vertex dropped)
  int16_t height_cm = 0;
};

// The road-side cross-section as a function of the margin m = min over road segments of
// (distance to the centerline − half width): road for m <= 0, then curb, sidewalk, ground. Curb
// and sidewalk are at the height of the segment that gives the minimum (Segment::CurbAt).
struct SurfaceProfile {
  double curb_width = 0.0;
  double reach = 0.0;  // curb + sidewalk width: beyond it the ground
  int16_t curb_cm = 0, ground_cm = 0;  // curb_cm: the highest curb of any segment

  SurfaceClass ClassOf(float margin) const {
    if (margin <= 0.0f) return SurfaceClass::kRoad;
    if (margin <= curb_width) return SurfaceClass::kCurb;
    if (margin <= reach) return SurfaceClass::kSidewalk;
    return SurfaceClass::kGround;
  }
  int16_t HeightOf(SurfaceClass c, int16_t segment_curb_cm) const {
    switch (c) {
      case SurfaceClass::kRoad: return 0;
      case SurfaceClass::kCurb:
      case SurfaceClass::kSidewalk: return segment_curb_cm;
      default: return ground_cm;
    }
  }
};

// Distance from p to the segment a-b (and, when `along` is set, the distance from a of the
// nearest point).
inline double SegmentDistance(const Eigen::Vector2d& p, const Segment& s, double* along = nullptr) {
  const Eigen::Vector2d ab = s.b - s.a, ap = p - s.a;
  const double l2 = ab.squaredNorm();
  const double t = l2 > 0 ? std::clamp(ap.dot(ab) / l2, 0.0, 1.0) : 0.0;
  if (along != nullptr) *along = t * std::sqrt(l2);
  return (ap - t * ab).norm();
}

// Everything that may touch one raster tile, gathered at build time.
struct TileSources {
  std::vector<int> segments;    // into WorldGeometry::segments
  std::vector<int> buildings;   // into WorldGeometry::buildings
  std::vector<int> primitives;  // into WorldGeometry::primitives
  // Upper bound of every cell height and object top in the tile (meters).
  double max_height = 0.0;
};

// Tiles are squares of tile_cells × resolution meters; tile (tx, ty) spans
// [tx·size, (tx + 1)·size) × [ty·size, (ty + 1)·size) of the world frame, cell (i, j) of a tile
// the square of side `resolution` at (i, j) from the tile's corner. Immutable after
// BuildGeometry, so it is read by every thread without locking.
struct WorldGeometry {
  WorldOptions options;
  double resolution = 0.1;
  int tile_cells = 512;
  double tile_size = 51.2;
  double block_size = 1.6;  // resolution × kBlockCells
  double inv_resolution = 10.0, inv_block_size = 0.625, inv_tile_size = 1.0 / 51.2;
  SurfaceProfile profile;
  std::vector<Segment> segments;
  std::vector<BuildingShape> buildings;
  std::vector<WorldPrimitive> primitives;
  // Tiles that hold anything but flat ground; the others are ground at profile.ground_cm.
  std::unordered_map<int64_t, TileSources> tiles;
  // Above every surface and object of the world (meters).
  double max_height = 0.0;
  // The road-side profile's top (road, curb, sidewalk, ground): blocks no higher are "open".
  int16_t low_cm = 0;
  // Tiles outside [tile_lo, tile_hi] (inclusive, tile indices) are all flat ground.
  int64_t tile_lo_x = 0, tile_lo_y = 0, tile_hi_x = -1, tile_hi_y = -1;

  static int64_t Key(int64_t tx, int64_t ty) { return (tx << 32) ^ (ty & 0xffffffff); }
  // nullptr for a tile of flat ground.
  const TileSources* Sources(int64_t tx, int64_t ty) const {
    const auto it = tiles.find(Key(tx, ty));
    return it == tiles.end() ? nullptr : &it->second;
  }
};

// Validated options and objects (World::Build checks them) → the world's geometry.
WorldGeometry BuildGeometry(const map::RoadMap& map, const WorldOptions& options,
                            const std::vector<LandmarkObject>& objects);

// Even-odd point-in-polygon test (the rasterizer's scanline rule for one point).
bool InsideRing(const std::vector<Eigen::Vector2d>& ring, const Eigen::Vector2d& p);

}  // namespace altpilot::sim::internal

#endif  // ALTPILOT_SERVICES_SIM_INTERNAL_WORLD_GEOMETRY_H_
