#include "services/sim/given_map.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "common/atomic_file.h"
#include "common/random.h"
#include "services/map/geojson.h"
#include "services/map/osm_xml.h"

namespace altpilot::sim {
namespace {

constexpr double kVertexSpacingM = 10.0;
constexpr double kFitSpacingM = 20.0;
constexpr uint64_t kWarpSalt = 0x77617270ULL;    // "warp"
constexpr uint64_t kTraceSalt = 0x7472616365ULL;  // "trace"
constexpr uint64_t kWidthSalt = 0x7769647468ULL;  // "width"

// The polyline with extra vertices so that consecutive ones are at most `spacing` apart.
std::vector<Eigen::Vector2d> Densify(const std::vector<Eigen::Vector2d>& line, double spacing) {
  std::vector<Eigen::Vector2d> out;
  for (size_t i = 0; i + 1 < line.size(); ++i) {
    const int pieces = std::max(1, static_cast<int>(std::ceil((line[i + 1] - line[i]).norm() / spacing)));
    for (int k = 0; k < pieces; ++k) out.push_back(line[i] + (line[i + 1] - line[i]) * (double(k) / pieces));
  }
  if (!line.empty()) out.push_back(line.back());
  return out;
}

}  // namespace

std::vector<Eigen::Vector2d> NetworkSamples(const map::RoadGraph& graph, double spacing_m) {
  std::vector<Eigen::Vector2d> out;
  for (const map::RoadEdge& e : graph.edges) {
    const auto dense = Densify(e.polyline, spacing_m);
    out.insert(out.end(), dense.begin(), dense.end());
  }
  return out;
}

CorruptionTransform MakeTruthTransform(const map::RoadMap& world_map, const CorruptionOptions& options) {
  CorruptionTransform t;
  t.center = Eigen::Vector2d::Zero();  // the map frame's origin: the center of the network's lat/lon box
  t.scale = 1.0 + options.scale_pct / 100.0;
  if (options.warp_m > 0) {
    t.warp = SmoothField::Make(options.warp_m, options.warp_correlation_m, options.seed ^ kWarpSalt,
                               NetworkSamples(world_map.graph(), kFitSpacingM));
  }
  return t;
}

GivenRoads BuildGivenRoads(const map::RoadMap& world_map, const CorruptionOptions& raw_options,
                           CorruptionTransform* transform) {
  const CorruptionOptions options = Effective(raw_options);
  const map::RoadGraph& g = world_map.graph();
  GivenRoads roads;
  SmoothField& trace = roads.trace;
  if (options.trace_offset_m > 0) {
    trace = SmoothField::Make(options.trace_offset_m, options.trace_correlation_m, options.seed ^ kTraceSalt,
                              NetworkSamples(g, kFitSpacingM));
  }
  const auto given = [&](const Eigen::Vector2d& p) -> Eigen::Vector2d { return transform->Apply(p) + trace.At(p); };
  for (const map::RoadNode& n : g.nodes) roads.nodes.push_back(given(n.position));
  for (const map::RoadEdge& e : g.edges) {
    GivenRoads::Edge out;
    const auto dense = Densify(e.polyline, kVertexSpacingM);
    out.polyline.reserve(dense.size());
    for (const auto& p : dense) out.polyline.push_back(given(p));
    out.polyline.front() = roads.nodes[e.from];
    out.polyline.back() = roads.nodes[e.to];
    const uint64_t way = e.osm_way_id != 0 ? static_cast<uint64_t>(e.osm_way_id) : (&e - g.edges.data()) + 1;
    const double u = random::Uniform01(random::SplitMix64(options.seed ^ random::SplitMix64(kWidthSalt + way)));
    out.width_m = e.width_m * (1.0 + options.width_error_pct / 100.0 * (2.0 * u - 1.0));
    roads.edges.push_back(std::move(out));
  }
  // The given map's frame origin is the center of its drivable network's lat/lon box (as
  // RoadMap::Load computes it): a given-frame coordinate is this frame's minus that center.
  const auto& proj = world_map.projection();
  geo::LatLon lo{90, 180}, hi{-90, -180};
  for (const auto& e : roads.edges) {
    for (const auto& p : e.polyline) {
      const geo::LatLon ll = proj.ToLatLon(p);
      lo = {std::min(lo.lat, ll.lat), std::min(lo.lon, ll.lon)};
      hi = {std::max(hi.lat, ll.lat), std::max(hi.lon, ll.lon)};
    }
  }
  transform->shift = Eigen::Vector2d::Zero();
  if (lo.lat <= hi.lat) transform->shift = -proj.ToMap({(lo.lat + hi.lat) / 2, (lo.lon + hi.lon) / 2});
  return roads;
}

absl::Status WriteGivenMap(const map::RoadMap& world_map, const GivenRoads& roads,
                           const CorruptionTransform& transform, const CorruptedLandmarks& landmarks,
                           const std::string& osm_path, const std::string& geojson_path) {
  const auto& proj = world_map.projection();
  const map::RoadGraph& g = world_map.graph();
  if (roads.nodes.size() != g.nodes.size() || roads.edges.size() != g.edges.size()) {
    return absl::InvalidArgumentError("given roads do not match the world map's graph");
  }
  std::ostringstream nodes, ways;
  int64_t next_id = 1;
  auto node = [&](const Eigen::Vector2d& xy) {
    const geo::LatLon ll = proj.ToLatLon(xy);
    nodes << absl::StrFormat("  <node id=\"%d\" version=\"1\" lat=\"%.9f\" lon=\"%.9f\"/>\n", next_id, ll.lat, ll.lon);
    return next_id++;
  };
  std::vector<int64_t> graph_ids(g.nodes.size());
  for (size_t n = 0; n < g.nodes.size(); ++n) graph_ids[n] = node(roads.nodes[n]);
  int64_t way_id = 1;
  for (size_t k = 0; k < g.edges.size(); ++k) {
    const map::RoadEdge& e = g.edges[k];
    const auto& line = roads.edges[k].polyline;
    ways << "  <way id=\"" << way_id++ << "\" version=\"1\">\n    <nd ref=\"" << graph_ids[e.from] << "\"/>\n";
    for (size_t i = 1; i + 1 < line.size(); ++i) ways << "    <nd ref=\"" << node(line[i]) << "\"/>\n";
    ways << "    <nd ref=\"" << graph_ids[e.to] << "\"/>\n";
    ways << "    <tag k=\"highway\" v=\"" << map::EscapeXml(e.highway) << "\"/>\n";
    ways << absl::StrFormat("    <tag k=\"width\" v=\"%.2f\"/>\n", roads.edges[k].width_m);
    if (!e.name.empty()) ways << "    <tag k=\"name\" v=\"" << map::EscapeXml(e.name) << "\"/>\n";
    if (e.roundabout) ways << "    <tag k=\"junction\" v=\"roundabout\"/>\n";
    if (e.forward && !e.backward) ways << "    <tag k=\"oneway\" v=\"yes\"/>\n";
    if (!e.forward && e.backward) ways << "    <tag k=\"oneway\" v=\"-1\"/>\n";
    if (e.forward && e.backward) ways << "    <tag k=\"oneway\" v=\"no\"/>\n";
    ways << "  </way>\n";
  }
  const std::string osm = absl::StrCat("<?xml version='1.0' encoding='UTF-8'?>\n",
                                       "<osm version=\"0.6\" generator=\"altpilot sim given map\">\n", nodes.str(),
                                       ways.str(), "</osm>\n");
  if (auto s = WriteFileAtomically(osm_path, osm); !s.ok()) return s;

  std::vector<map::Landmark> given;
  for (size_t i = 0; i < landmarks.landmarks.size(); ++i) {
    const GivenLandmark& l = landmarks.landmarks[i];
    map::Landmark lm;
    lm.id = absl::StrCat("given_", i);
    lm.tag = l.tag;
    lm.position = proj.ToLatLon(l.position - transform.shift);
    lm.source = map::LandmarkSource::kFleet;
    given.push_back(std::move(lm));
  }
  return WriteFileAtomically(geojson_path, map::LandmarksToGeoJson(given));
}

}  // namespace altpilot::sim
