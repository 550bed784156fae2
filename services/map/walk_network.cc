#include "services/map/walk_network.h"

#include <cmath>
#include <functional>
#include <queue>

namespace altpilot::map {
namespace {

// Ways no one walks along.
const std::set<std::string> kNotWalkable = {"motorway", "motorway_link", "trunk", "trunk_link", "construction",
                                            "proposed", "raceway", "bus_guideway", "abandoned", "razed"};
// Points are added along long segments so that a walk can enter the network anywhere.
constexpr double kSpacingM = 10.0;
constexpr double kCellM = 25.0;
// A walk this far from where it could start is not looked at (bounded work per query).
constexpr double kMaxSearchM = 5000.0;
// No one walks a 2 km segment without a node: a longer one is a tagging error (or a hostile file
// asking for points along half the earth) and is left out.
constexpr double kMaxSegmentM = 2000.0;

}  // namespace

int64_t WalkNetwork::Cell(const Eigen::Vector2d& p) const {
  const int64_t cx = static_cast<int64_t>(std::floor(p.x() / kCellM));
  const int64_t cy = static_cast<int64_t>(std::floor(p.y() / kCellM));
  return (cx << 32) ^ (cy & 0xffffffff);
}

WalkNetwork WalkNetwork::Build(const std::vector<OsmWay>& ways, const geo::MapProjection& projection,
                               const std::set<std::string>& drivable) {
  WalkNetwork n;
  std::unordered_map<int64_t, int> by_osm_node;
  const auto add = [&](const Eigen::Vector2d& p, bool road) {
    n.points_.push_back(p);
    n.on_road_.push_back(road);
    n.next_.emplace_back();
    return static_cast<int>(n.points_.size() - 1);
  };
  const auto link = [&](int a, int b) {
    const float d = static_cast<float>((n.points_[a] - n.points_[b]).norm());
    n.next_[a].push_back({b, d});
    n.next_[b].push_back({a, d});
  };
  for (const OsmWay& w : ways) {
    if (kNotWalkable.count(w.highway) || w.node_ids.size() != w.coords.size() || w.node_ids.size() < 2) continue;
    const bool road = drivable.count(w.highway) > 0 && w.area != "yes";
    int prev = -1;
    for (size_t i = 0; i < w.node_ids.size(); ++i) {
      const Eigen::Vector2d p = projection.ToMap(w.coords[i]);
      if (!p.allFinite()) {
        prev = -1;
        continue;
      }
      int id;
      if (auto it = by_osm_node.find(w.node_ids[i]); it != by_osm_node.end()) {
        id = it->second;
        if (road) n.on_road_[id] = true;
      } else {
        id = add(p, road);
        by_osm_node.emplace(w.node_ids[i], id);
      }
      if (prev >= 0) {
        const Eigen::Vector2d a = n.points_[prev];
        const double length = (p - a).norm();
        if (!(length <= kMaxSegmentM)) {
          prev = id;
          continue;
        }
        // Points along a long segment (not OSM nodes: nothing else joins there).
        const int pieces = static_cast<int>(std::ceil(length / kSpacingM));
        int last = prev;
        for (int k = 1; k < pieces; ++k) {
          const int mid = add(a + (p - a) * (static_cast<double>(k) / pieces), road);
          link(last, mid);
          last = mid;
        }
        link(last, id);
      }
      prev = id;
    }
  }
  for (size_t i = 0; i < n.points_.size(); ++i) n.cells_[n.Cell(n.points_[i])].push_back(static_cast<int>(i));
  return n;
}

std::optional<WalkNetwork::Walk> WalkNetwork::WalkToRoad(const Eigen::Vector2d& place, double max_entry_m,
                                                        double max_walk_m) const {
  if (points_.empty() || !place.allFinite() || !(max_entry_m >= 0) || !(max_walk_m >= 0)) return std::nullopt;
  max_walk_m = std::min(max_walk_m, kMaxSearchM);
  using Item = std::pair<double, int>;  // cost, point
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  std::unordered_map<int, double> cost;
  const int reach = static_cast<int>(std::ceil(max_entry_m / kCellM));
  const int64_t cx = static_cast<int64_t>(std::floor(place.x() / kCellM));
  const int64_t cy = static_cast<int64_t>(std::floor(place.y() / kCellM));
  for (int64_t dx = -reach; dx <= reach; ++dx) {
    for (int64_t dy = -reach; dy <= reach; ++dy) {
      auto it = cells_.find(((cx + dx) << 32) ^ ((cy + dy) & 0xffffffff));
      if (it == cells_.end()) continue;
      for (int i : it->second) {
        const double d = (points_[i] - place).norm();
        if (d > max_entry_m) continue;
        if (auto c = cost.find(i); c == cost.end() || d < c->second) {
          cost[i] = d;
          open.push({d, i});
        }
      }
    }
  }
  while (!open.empty()) {
    const auto [c, i] = open.top();
    open.pop();
    if (c > cost[i]) continue;
    if (c > max_walk_m) return std::nullopt;
    if (on_road_[i]) return Walk{points_[i], c};
    for (const auto& [j, d] : next_[i]) {
      const double nc = c + d;
      if (nc > max_walk_m) continue;
      if (auto it = cost.find(j); it == cost.end() || nc < it->second) {
        cost[j] = nc;
        open.push({nc, j});
      }
    }
  }
  return std::nullopt;
}

}  // namespace altpilot::map
