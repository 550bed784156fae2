#include "services/sim/world.h"

#include <cmath>
#include <limits>

#include "absl/strings/str_cat.h"
#include "services/sim/internal/world_fan.h"
#include "services/sim/internal/world_geometry.h"
#include "services/sim/internal/world_raycast.h"
#include "services/sim/internal/world_tile_cache.h"

namespace altpilot::sim {
namespace {

// Heights are stored in int16 centimeters.
constexpr double kMaxHeightM = 320.0;

bool InRange(double v, double lo, double hi) { return v >= lo && v <= hi; }

absl::Status ValidateObject(const LandmarkObject& o, int index) {
  const std::string where = absl::StrCat("landmark object ", index, " (", o.tag, "): ");
  if (!o.position.allFinite() || !std::isfinite(o.yaw)) {
    return absl::InvalidArgumentError(absl::StrCat(where, "position and yaw must be finite"));
  }
  if (o.parts.empty()) return absl::InvalidArgumentError(absl::StrCat(where, "has no parts"));
  for (const Primitive& p : o.parts) {
    if (!p.offset.allFinite() || !(p.z_min >= -kMaxHeightM && p.z_min < p.z_max && p.z_max <= kMaxHeightM)) {
      return absl::InvalidArgumentError(absl::StrCat(where, "a part needs a finite offset and z_min < z_max"));
    }
    if (p.shape == Primitive::Shape::kCylinder && !(p.radius > 0 && p.radius < 100)) {
      return absl::InvalidArgumentError(absl::StrCat(where, "a cylinder needs a radius in (0, 100) m"));
    }
    if (p.shape == Primitive::Shape::kBox &&
        !(p.half_extent.x() > 0 && p.half_extent.y() > 0 && p.half_extent.maxCoeff() < 100)) {
      return absl::InvalidArgumentError(absl::StrCat(where, "a box needs half extents in (0, 100) m"));
    }
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status ValidateWorldOptions(const WorldOptions& o) {
  if (!InRange(o.resolution_m, 0.01, 1.0)) {
    return absl::InvalidArgumentError("world options: resolution_m must be in [0.01, 1] meters");
  }
  if (o.tile_cells < internal::kBlockCells || o.tile_cells > 4096 || o.tile_cells % internal::kBlockCells != 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("world options: tile_cells must be a multiple of ", internal::kBlockCells, " in [16, 4096]"));
  }
  if (o.max_cached_tiles < 1) return absl::InvalidArgumentError("world options: max_cached_tiles must be >= 1");
  if (!InRange(o.curb_width_m, 0.0, 5.0) || !InRange(o.curb_height_m, 0.0, 2.0)) {
    return absl::InvalidArgumentError("world options: curb_width_m must be in [0, 5] m and curb_height_m in [0, 2] m");
  }
  if (!InRange(o.curb_height_min_m, 0.0, 2.0) || !InRange(o.curb_height_max_m, o.curb_height_min_m, 2.0)) {
    return absl::InvalidArgumentError(absl::StrCat("world options: curb heights need 0 <= curb_height_min_m (",
                                                   o.curb_height_min_m, ") <= curb_height_max_m (",
                                                   o.curb_height_max_m, ") <= 2 m"));
  }
  if (!InRange(o.no_curb_share, 0.0, 1.0) || !InRange(o.parked_car_share, 0.0, 1.0)) {
    return absl::InvalidArgumentError("world options: no_curb_share and parked_car_share must be in [0, 1]");
  }
  if (!InRange(o.driveway_spacing_m, 0.0, 10000.0) || !InRange(o.driveway_width_m, 0.0, 50.0) ||
      (o.driveway_spacing_m > 0 && o.driveway_spacing_m < 2 * o.driveway_width_m)) {
    return absl::InvalidArgumentError(
        "world options: driveway_spacing_m must be 0 or in [2 × driveway_width_m, 10000] m, driveway_width_m in "
        "[0, 50] m");
  }
  if (!InRange(o.pole_density_per_km, 0.0, 1000.0) || !InRange(o.tree_density_per_km, 0.0, 1000.0)) {
    return absl::InvalidArgumentError("world options: pole and tree densities must be in [0, 1000] per km");
  }
  if (!InRange(o.sidewalk_width_m, 0.0, 50.0)) {
    return absl::InvalidArgumentError("world options: sidewalk_width_m must be in [0, 50] m");
  }
  if (!InRange(o.ground_height_m, -5.0, 5.0)) {
    return absl::InvalidArgumentError("world options: ground_height_m must be in [-5, 5] m");
  }
  if (!(o.default_building_height_m > 0 && o.default_building_height_m <= kMaxHeightM)) {
    return absl::InvalidArgumentError(
        absl::StrCat("world options: default_building_height_m must be in (0, ", kMaxHeightM, "] m"));
  }
  return absl::OkStatus();
}

WorldOptions RealisticWorldOptions() {
  WorldOptions o;
  o.curb_variation = true;
  o.parked_car_share = 0.25;
  o.pole_density_per_km = 10.0;
  o.tree_density_per_km = 10.0;
  return o;
}

struct World::Impl {
  Impl(std::shared_ptr<const map::RoadMap> map_in, std::vector<LandmarkObject> objects_in,
       internal::WorldGeometry geometry)
      : map(std::move(map_in)), objects(std::move(objects_in)),
        core(std::move(geometry)) {}

  std::shared_ptr<const map::RoadMap> map;
  std::vector<LandmarkObject> objects;
  internal::WorldCore core;
};

absl::StatusOr<std::unique_ptr<World>> World::Build(std::shared_ptr<const map::RoadMap> map,
                                                    const WorldOptions& options, std::vector<LandmarkObject> objects) {
  if (map == nullptr) return absl::InvalidArgumentError("world: no map");
  if (auto s = ValidateWorldOptions(options); !s.ok()) return s;
  if (objects.size() > static_cast<size_t>(std::numeric_limits<Label>::max() - kFirstLandmarkLabel)) {
    return absl::InvalidArgumentError(absl::StrCat("world: too many landmark objects (", objects.size(), ")"));
  }
  for (int i = 0; i < static_cast<int>(objects.size()); ++i) {
    if (auto s = ValidateObject(objects[i], i); !s.ok()) return s;
  }
  internal::WorldGeometry geometry = internal::BuildGeometry(*map, options, objects);
  return std::unique_ptr<World>(
      new World(std::make_unique<Impl>(std::move(map), std::move(objects), std::move(geometry))));
}

World::World(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
World::~World() = default;

RayHit World::Raycast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double max_range) const {
  internal::TilePins pins(impl_->core);
  return internal::CastRay(pins, origin, dir, max_range);
}

RayHit World::RaycastBruteForce(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double max_range) const {
  return RaycastBruteForce(origin, dir, max_range, impl_->core.geometry.resolution / 4);
}

RayHit World::RaycastBruteForce(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double max_range,
                                double step_m) const {
  internal::TilePins pins(impl_->core);
  return internal::CastRayBruteForce(pins, origin, dir, max_range, step_m);
}

double World::HeightAt(const Eigen::Vector2d& xy) const {
  internal::TilePins pins(impl_->core);
  return internal::FromCm(pins.CellAt(xy).height_cm);
}

SurfaceClass World::ClassAt(const Eigen::Vector2d& xy) const {
  internal::TilePins pins(impl_->core);
  return pins.CellAt(xy).surface;
}

const std::vector<LandmarkObject>& World::objects() const { return impl_->objects; }
const map::RoadMap& World::map() const { return *impl_->map; }
const WorldOptions& World::options() const { return impl_->core.geometry.options; }

World::Caster::Caster(const World& world)
    : core_(world.impl_->core), state_(std::make_unique<internal::CasterState>(core_)) {}
World::Caster::~Caster() = default;

RayHit World::Caster::Raycast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double max_range) {
  return internal::CastRay(state_->pins, origin, dir, max_range);
}

RayHit World::Caster::RaycastBruteForce(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double max_range) {
  return internal::CastRayBruteForce(state_->pins, origin, dir, max_range, core_.geometry.resolution / 4);
}

double World::Caster::HeightAt(const Eigen::Vector2d& xy) {
  return internal::FromCm(state_->pins.CellAt(xy).height_cm);
}

void World::Caster::RaycastFan(const Eigen::Vector3d& origin, const Eigen::Vector2d& heading,
                               std::span<const double> slopes, double max_range, std::span<RayHit> hits) {
  const size_t n = std::min(slopes.size(), hits.size());
  bool ascending = heading.allFinite() && std::abs(heading.squaredNorm() - 1.0) < 1e-6 &&
                   internal::ValidRay(origin, Eigen::Vector3d(heading.x(), heading.y(), 0), max_range);
  for (size_t i = 0; ascending && i < n; ++i) {
    ascending = std::isfinite(slopes[i]) && std::abs(slopes[i]) < 1e6 && (i == 0 || slopes[i - 1] <= slopes[i]);
  }
  if (!ascending) {
    for (size_t i = 0; i < n; ++i) {
      hits[i] = Raycast(origin, Eigen::Vector3d(heading.x(), heading.y(), slopes[i]).normalized(), max_range);
    }
    return;
  }
  if (state_->beams.size() < n) state_->beams.resize(n);
  internal::CastFan(state_->pins, origin, heading, slopes.first(n), max_range,
                    std::span<internal::FanBeam>(state_->beams.data(), n), hits.first(n));
}

}  // namespace altpilot::sim
