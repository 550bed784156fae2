#include "services/map/road_map.h"

#include <algorithm>
#include <chrono>
#include <limits>
#include <random>
#include <set>

#include "absl/strings/str_cat.h"
#include "common/random.h"

namespace altpilot::map {
namespace {


}  // namespace

absl::Status ValidateMapOptions(const MapOptions& options) {
  if (!(options.sample_spacing_m >= 0.1 && options.sample_spacing_m <= 50)) {
    return absl::InvalidArgumentError("map options: sample_spacing_m must be in [0.1, 50] meters");
  }
  if (!(options.max_extent_km > 0 && options.max_extent_km <= 20000)) {
    return absl::InvalidArgumentError("map options: max_extent_km must be in (0, 20000]");
  }
  if (!(options.max_segment_km > 0 && options.max_segment_km <= options.max_extent_km)) {
    return absl::InvalidArgumentError("map options: max_segment_km must be in (0, max_extent_km]");
  }
  return ValidateRoadOptions(options.roads);
}

absl::StatusOr<std::shared_ptr<const RoadMap>> RoadMap::Load(const std::string& path, const MapOptions& options) {
  if (auto s = ValidateMapOptions(options); !s.ok()) return s;
  const auto start = std::chrono::steady_clock::now();
  auto extract = ReadOsmFile(path);
  if (!extract.ok()) return extract.status();

  // The frame's origin is the center of the drivable network's lat/lon box.
  std::set<std::string> drivable(options.roads.drivable_highways.begin(), options.roads.drivable_highways.end());
  drivable.insert(options.roads.extra_highways.begin(), options.roads.extra_highways.end());
  LatLonBox box{{90, 180}, {-90, -180}};
  for (const auto& w : extract->highway_ways) {
    if (!drivable.count(w.highway) || w.area == "yes") continue;
    for (const auto& ll : w.coords) {
      box.min.lat = std::min(box.min.lat, ll.lat);
      box.min.lon = std::min(box.min.lon, ll.lon);
      box.max.lat = std::max(box.max.lat, ll.lat);
      box.max.lon = std::max(box.max.lon, ll.lon);
    }
  }
  if (box.min.lat > box.max.lat) {
    return absl::FailedPreconditionError(absl::StrCat("map file '", path, "' has no drivable road with located nodes"));
  }
  if (box.max.lon - box.min.lon > 180) {
    return absl::InvalidArgumentError(absl::StrCat(
        "map file '", path, "': the drivable roads span ", absl::SixDigits(box.max.lon - box.min.lon),
        " degrees of longitude (across the antimeridian, or half the earth); one map frame cannot hold them"));
  }
  if (const double km = geo::GeodesicDistanceM(box.min, box.max) / 1000.0; km > options.max_extent_km) {
    return absl::InvalidArgumentError(absl::StrCat("map file '", path, "': the drivable roads span ", absl::SixDigits(km),
                                                   " km corner to corner, more than max_extent_km (",
                                                   options.max_extent_km, "); cut the extract to one region"));
  }
  auto projection = geo::MapProjection::ForCenter({(box.min.lat + box.max.lat) / 2, (box.min.lon + box.max.lon) / 2});
  if (!projection.ok()) return projection.status();

  std::shared_ptr<RoadMap> m(new RoadMap(*projection));
  m->path_ = path;
  RoadBuildStats build_stats;
  auto graph = BuildRoadGraph(extract->highway_ways, m->projection_, options.roads, &build_stats);
  if (!graph.ok()) return absl::Status(graph.status().code(), absl::StrCat("map file '", path, "': ", graph.status().message()));
  m->graph_ = std::move(*graph);
  // Checked in the map frame, where the samples are drawn: this also catches a way across the
  // antimeridian, whose nodes are close on the earth but half a world apart in any one frame.
  for (const RoadEdge& edge : m->graph_.edges) {
    for (size_t i = 1; i < edge.polyline.size(); ++i) {
      const double km = (edge.polyline[i] - edge.polyline[i - 1]).norm() / 1000.0;
      if (!(km <= options.max_segment_km)) {
        return absl::InvalidArgumentError(absl::StrCat(
            "map file '", path, "': way ", edge.osm_way_id, " has two consecutive nodes ", absl::SixDigits(km),
            " km apart, more than max_segment_km (", options.max_segment_km, "); is a node misplaced?"));
      }
    }
  }
  m->index_ = std::make_unique<RoadIndex>(m->graph_, options.sample_spacing_m);

  for (const auto& b : extract->buildings) {
    Building out;
    out.height_m = b.height_m;
    for (const auto& ll : b.ring) out.footprint.push_back(m->projection_.ToMap(ll));
    m->buildings_.push_back(std::move(out));
  }
  MapStats& st = m->stats_;
  for (const auto& l : extract->landmarks) {
    Landmark lm;
    lm.position = l.position;
    lm.tag = l.tag;
    lm.source = LandmarkSource::kOsm;
    lm.osm_ref = absl::StrCat("node/", l.node_id);
    m->osm_landmarks_.push_back(std::move(lm));
    st.landmark_tags[l.tag]++;
  }
  m->walks_ = WalkNetwork::Build(extract->highway_ways, m->projection_, drivable);
  st.ways = build_stats.drivable_ways;
  st.edges = static_cast<int>(m->graph_.edges.size());
  st.nodes = static_cast<int>(m->graph_.nodes.size());
  st.intersections = m->graph_.IntersectionCount();
  st.road_km = m->graph_.TotalLengthM() / 1000.0;
  st.bbox = box;
  st.bbox_map = {m->projection_.ToMap(box.min), m->projection_.ToMap(box.max)};
  st.osm_landmarks = static_cast<int>(m->osm_landmarks_.size());
  st.buildings = static_cast<int>(m->buildings_.size());
  st.missing_locations = extract->missing_locations;
  st.place_nodes = extract->place_nodes;
  st.place_nodes_imported = extract->place_nodes_imported;
  st.unmapped_place_kinds = std::move(extract->unmapped_place_kinds);
  st.load_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return std::shared_ptr<const RoadMap>(std::move(m));
}

std::vector<geo::Pose2> RoadMap::SamplePoses(int count, uint64_t seed, bool both_directions) const {
  std::mt19937_64 rng(seed);
  std::vector<geo::Pose2> out;
  out.reserve(std::max(count, 0));
  for (int i = 0; i < count; ++i) {
    out.push_back(index_->SamplePose({random::Uniform01(rng), random::Uniform01(rng), random::Uniform01(rng), random::Uniform01(rng)},
                                      both_directions));
  }
  return out;
}

}  // namespace altpilot::map
