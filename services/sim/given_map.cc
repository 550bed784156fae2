#include "services/sim/given_map.h"

#include <cstdio>
#include <fstream>
#include <sstream>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "common/atomic_file.h"
#include "services/map/geojson.h"
#include "services/map/osm_xml.h"

namespace altpilot::sim {
absl::Status WriteGivenMap(const map::RoadMap& world_map, const CorruptionTransform& transform,
                           const CorruptedLandmarks& landmarks, const std::string& osm_path,
                           const std::string& geojson_path) {
  const auto& proj = world_map.projection();
  const map::RoadGraph& g = world_map.graph();
  std::ostringstream nodes, ways;
  int64_t next_id = 1;
  auto node = [&](const Eigen::Vector2d& xy) {
    const geo::LatLon ll = proj.ToLatLon(transform.Apply(xy));
    nodes << absl::StrFormat("  <node id=\"%d\" version=\"1\" lat=\"%.9f\" lon=\"%.9f\"/>\n", next_id, ll.lat, ll.lon);
    return next_id++;
  };
  std::vector<int64_t> graph_ids(g.nodes.size());
  for (size_t n = 0; n < g.nodes.size(); ++n) graph_ids[n] = node(g.nodes[n].position);
  int64_t way_id = 1;
  for (const map::RoadEdge& e : g.edges) {
    ways << "  <way id=\"" << way_id++ << "\" version=\"1\">\n    <nd ref=\"" << graph_ids[e.from] << "\"/>\n";
    for (size_t i = 1; i + 1 < e.polyline.size(); ++i) ways << "    <nd ref=\"" << node(e.polyline[i]) << "\"/>\n";
    ways << "    <nd ref=\"" << graph_ids[e.to] << "\"/>\n";
    ways << "    <tag k=\"highway\" v=\"" << map::EscapeXml(e.highway) << "\"/>\n";
    ways << absl::StrFormat("    <tag k=\"width\" v=\"%.2f\"/>\n", e.width_m);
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
    lm.position = proj.ToLatLon(l.position);
    lm.source = map::LandmarkSource::kFleet;
    given.push_back(std::move(lm));
  }
  return WriteFileAtomically(geojson_path, map::LandmarksToGeoJson(given));
}

}  // namespace altpilot::sim
