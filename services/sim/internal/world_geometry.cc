#include "services/sim/internal/world_geometry.h"

#include <limits>

#include "common/random.h"

namespace altpilot::sim::internal {
namespace {

// Width of an edge without a usable one (the map normally always gives one).
constexpr double kFallbackRoadWidthM = 5.0;

// Calls fn(sources) for every tile overlapping the box [lo, hi] for which accept(tile center)
// holds.
template <typename Accept, typename Fn>
void ForTiles(WorldGeometry& g, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, Accept accept, Fn fn) {
  const auto tx0 = static_cast<int64_t>(std::floor(lo.x() / g.tile_size));
  const auto tx1 = static_cast<int64_t>(std::floor(hi.x() / g.tile_size));
  const auto ty0 = static_cast<int64_t>(std::floor(lo.y() / g.tile_size));
  const auto ty1 = static_cast<int64_t>(std::floor(hi.y() / g.tile_size));
  for (int64_t ty = ty0; ty <= ty1; ++ty) {
    for (int64_t tx = tx0; tx <= tx1; ++tx) {
      const Eigen::Vector2d center((tx + 0.5) * g.tile_size, (ty + 0.5) * g.tile_size);
      if (accept(center)) fn(g.tiles[WorldGeometry::Key(tx, ty)]);
    }
  }
}

// Height of the road-side surface (buildings ignored) at the center of the cell holding xy.
int16_t GroundUnder(const WorldGeometry& g, const Eigen::Vector2d& xy) {
  const Eigen::Vector2d c((std::floor(xy.x() / g.resolution) + 0.5) * g.resolution,
                          (std::floor(xy.y() / g.resolution) + 0.5) * g.resolution);
  const TileSources* src = g.Sources(static_cast<int64_t>(std::floor(c.x() / g.tile_size)),
                                     static_cast<int64_t>(std::floor(c.y() / g.tile_size)));
  if (src == nullptr) return g.profile.ground_cm;
  double margin = std::numeric_limits<double>::infinity();
  int16_t curb = g.profile.curb_cm;
  for (int s : src->segments) {
    double t = 0;
    const double m = SegmentDistance(c, g.segments[s], &t) - g.segments[s].half_width;
    if (m < margin) {
      margin = m;
      curb = g.segments[s].CurbAt(t);
    }
  }
  return g.profile.HeightOf(g.profile.ClassOf(static_cast<float>(margin)), curb);
}

// The curb of one way (see WorldOptions): its height and driveways, from the world seed and the
// way's id, so every edge of a way gets the same curb.
void DrawCurb(const WorldOptions& o, uint64_t way, Segment* s) {
  s->curb_cm = ToCm(o.curb_height_m);
  if (!o.curb_variation) return;
  uint64_t h = random::SplitMix64(o.seed ^ random::SplitMix64(0x6375726bULL + way));  // "curb"
  auto next = [&h]() { return random::Uniform01(h = random::SplitMix64(h)); };
  const double u_none = next(), u_height = next(), u_period = next(), u_phase = next();
  s->curb_cm = u_none < o.no_curb_share
                   ? int16_t{0}
                   : ToCm(o.curb_height_min_m + u_height * (o.curb_height_max_m - o.curb_height_min_m));
  if (o.driveway_spacing_m > 0 && o.driveway_width_m > 0) {
    s->gap_period = o.driveway_spacing_m * (0.6 + 0.8 * u_period);
    s->gap_phase = u_phase * s->gap_period;
    s->gap_width = o.driveway_width_m;
  }
}

}  // namespace

bool InsideRing(const std::vector<Eigen::Vector2d>& ring, const Eigen::Vector2d& p) {
  bool inside = false;
  for (size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
    const Eigen::Vector2d& a = ring[i];
    const Eigen::Vector2d& b = ring[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y())) {
      inside = !inside;
    }
  }
  return inside;
}

WorldGeometry BuildGeometry(const map::RoadMap& map, const WorldOptions& options,
                            const std::vector<LandmarkObject>& objects) {
  WorldGeometry g;
  g.options = options;
  g.resolution = options.resolution_m;
  g.tile_cells = options.tile_cells;
  g.tile_size = options.resolution_m * options.tile_cells;
  g.block_size = options.resolution_m * kBlockCells;
  g.inv_resolution = 1.0 / g.resolution;
  g.inv_block_size = 1.0 / g.block_size;
  g.inv_tile_size = 1.0 / g.tile_size;
  g.profile.curb_width = options.curb_width_m;
  g.profile.reach = options.curb_width_m + options.sidewalk_width_m;
  g.profile.ground_cm = ToCm(options.ground_height_m);
  const double tile_half_diagonal = g.tile_size * M_SQRT1_2;

  const auto& edges = map.graph().edges;
  g.profile.curb_cm = 0;
  for (size_t k_edge = 0; k_edge < edges.size(); ++k_edge) {
    const map::RoadEdge& e = edges[k_edge];
    const double width = std::isfinite(e.width_m) && e.width_m > 0 ? e.width_m : kFallbackRoadWidthM;
    Segment proto;
    DrawCurb(options, e.osm_way_id != 0 ? static_cast<uint64_t>(e.osm_way_id) : k_edge + 1, &proto);
    g.profile.curb_cm = std::max(g.profile.curb_cm, proto.curb_cm);
    double station = 0;
    for (size_t k = 0; k + 1 < e.polyline.size(); ++k) {
      Segment s = proto;
      s.a = e.polyline[k];
      s.b = e.polyline[k + 1];
      s.half_width = width / 2;
      s.station0 = station;
      station += (s.b - s.a).norm();
      g.segments.push_back(s);
    }
  }
  for (int i = 0; i < static_cast<int>(g.segments.size()); ++i) {
    const Segment& s = g.segments[i];
    const double r = s.half_width + g.profile.reach;
    const Eigen::Vector2d lo = s.a.cwiseMin(s.b).array() - r, hi = s.a.cwiseMax(s.b).array() + r;
    ForTiles(
        g, lo, hi, [&](const Eigen::Vector2d& c) { return SegmentDistance(c, s) <= r + tile_half_diagonal; },
        [&](TileSources& t) { t.segments.push_back(i); });
  }

  if (options.buildings) {
    for (const map::Building& b : map.buildings()) {
      BuildingShape shape;
      shape.ring = b.footprint;
      if (shape.ring.size() >= 2 && shape.ring.front() == shape.ring.back()) shape.ring.pop_back();
      if (shape.ring.size() < 3) continue;
      const double h = std::isfinite(b.height_m) && b.height_m > 0 ? b.height_m : options.default_building_height_m;
      shape.height_cm = ToCm(h);
      Eigen::Vector2d lo = shape.ring[0], hi = shape.ring[0];
      for (const auto& p : shape.ring) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
      const int index = static_cast<int>(g.buildings.size());
      g.buildings.push_back(std::move(shape));
      ForTiles(
          g, lo, hi, [](const Eigen::Vector2d&) { return true; }, [&](TileSources& t) { t.buildings.push_back(index); });
    }
  }

  // Objects stand on the road-side surface; their bases need the road segments bucketed first.
  std::vector<int16_t> base_cm;
  for (const LandmarkObject& o : objects) base_cm.push_back(GroundUnder(g, o.position));
  for (int i = 0; i < static_cast<int>(objects.size()); ++i) {
    for (const Primitive& part : objects[i].parts) {
      const int index = static_cast<int>(g.primitives.size());
      g.primitives.push_back(PlacePrimitive(objects[i], i, part, FromCm(base_cm[i])));
      const WorldPrimitive& p = g.primitives.back();
      ForTiles(
          g, p.lo, p.hi, [](const Eigen::Vector2d&) { return true; }, [&](TileSources& t) { t.primitives.push_back(index); });
    }
  }

  g.max_height = FromCm(g.profile.ground_cm);
  g.low_cm = std::max<int16_t>({0, g.profile.curb_cm, g.profile.ground_cm});
  bool first = true;
  for (auto& [key, t] : g.tiles) {
    const int64_t tx = key >> 32, ty = static_cast<int32_t>(key & 0xffffffff);
    g.tile_lo_x = first ? tx : std::min(g.tile_lo_x, tx);
    g.tile_hi_x = first ? tx : std::max(g.tile_hi_x, tx);
    g.tile_lo_y = first ? ty : std::min(g.tile_lo_y, ty);
    g.tile_hi_y = first ? ty : std::max(g.tile_hi_y, ty);
    first = false;
    int16_t top = std::max<int16_t>(g.profile.ground_cm, 0);
    for (int s : t.segments) top = std::max(top, g.segments[s].curb_cm);
    for (int b : t.buildings) top = std::max(top, g.buildings[b].height_cm);
    t.max_height = FromCm(top);
    for (int p : t.primitives) t.max_height = std::max(t.max_height, g.primitives[p].z_max);
    g.max_height = std::max(g.max_height, t.max_height);
  }
  return g;
}

}  // namespace altpilot::sim::internal
