#ifndef ALTPILOT_SERVICES_PLANNER_TESTING_PLANNER_FIXTURES_H_
#define ALTPILOT_SERVICES_PLANNER_TESTING_PLANNER_FIXTURES_H_

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "common/geo/geodesy.h"
#include "services/map/road_graph.h"
#include "services/map/road_map.h"
#include "services/map/testing/osm_fixtures.h"

// Helpers for the planner's tests: hand-built road graphs and OSM fixture maps.
namespace altpilot::planner::testing {

struct EdgeSpec {
  int from = 0;
  int to = 0;
  std::vector<Eigen::Vector2d> interior = {};  // polyline points between the two nodes
  bool forward = true;
  bool backward = true;
};

// A RoadGraph with straight-or-bent edges between `nodes`, stations, degrees and out_edges filled
// in as the map's builder does.
inline map::RoadGraph MakeGraph(const std::vector<Eigen::Vector2d>& nodes, const std::vector<EdgeSpec>& edges,
                                double width_m = 6.0) {
  map::RoadGraph g;
  for (const auto& p : nodes) g.nodes.push_back({0, p, 0});
  g.out_edges.resize(nodes.size());
  for (const EdgeSpec& s : edges) {
    map::RoadEdge e;
    e.from = s.from;
    e.to = s.to;
    e.polyline.push_back(nodes[s.from]);
    for (const auto& p : s.interior) e.polyline.push_back(p);
    e.polyline.push_back(nodes[s.to]);
    double len = 0.0;
    for (size_t i = 0; i < e.polyline.size(); ++i) {
      if (i > 0) len += (e.polyline[i] - e.polyline[i - 1]).norm();
      e.stations.push_back(len);
    }
    e.length_m = len;
    e.width_m = width_m;
    e.highway = "residential";
    e.forward = s.forward;
    e.backward = s.backward;
    const int id = static_cast<int>(g.edges.size());
    g.nodes[s.from].degree += 1;
    g.nodes[s.to].degree += 1;
    if (s.forward) g.out_edges[s.from].push_back({id, true});
    if (s.backward) g.out_edges[s.to].push_back({id, false});
    g.edges.push_back(std::move(e));
  }
  return g;
}

// Writes the fixture to a per-process temp file, loads it, removes the file.
inline std::shared_ptr<const map::RoadMap> LoadFixture(const map::testing::OsmFixture& f, const std::string& name) {
  const std::string path = map::testing::TempPath(name);
  EXPECT_TRUE(f.Write(path).ok());
  auto m = map::RoadMap::Load(path);
  EXPECT_TRUE(m.ok()) << m.status();
  std::remove(path.c_str());
  return m.ok() ? *m : nullptr;
}

// Map-frame position of a fixture point given in meters east/north of the fixture's base.
inline Eigen::Vector2d FixtureToMap(const map::RoadMap& m, const map::testing::OsmFixture& f, double east_m,
                                    double north_m) {
  constexpr double kMetersPerDegLat = 111320.0;
  const double lat = f.base_lat() + north_m / kMetersPerDegLat;
  const double lon = f.base_lon() + east_m / (kMetersPerDegLat * std::cos(f.base_lat() * M_PI / 180.0));
  return m.projection().ToMap(geo::LatLon{lat, lon});
}

}  // namespace altpilot::planner::testing

#endif  // ALTPILOT_SERVICES_PLANNER_TESTING_PLANNER_FIXTURES_H_
