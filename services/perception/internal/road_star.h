#ifndef ALTPILOT_SERVICES_PERCEPTION_INTERNAL_ROAD_STAR_H_
#define ALTPILOT_SERVICES_PERCEPTION_INTERNAL_ROAD_STAR_H_

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "services/perception/perception_types.h"

namespace altpilot::perception::internal {

// Angular sector of a vehicle-frame point seen from (ox, oy): [0, sectors), sector 0 starting at
// the +x axis, counter-clockwise.
inline int SectorOf(float x, float y, double ox, double oy, int sectors) {
  const double a = std::atan2(y - oy, x - ox) + std::numbers::pi;  // [0, 2π]
  const int s = static_cast<int>(a * sectors / (2.0 * std::numbers::pi));
  return std::clamp(s, 0, sectors - 1);
}

// Point indices grouped by sector, each sorted by ascending horizontal range from (ox, oy);
// `range` receives that range per point.
inline std::vector<std::vector<int>> SortIntoSectors(const std::vector<ScanPoint>& scan, double ox, double oy,
                                                     int sectors, std::vector<float>& range) {
  std::vector<std::vector<int>> by_sector(sectors);
  range.resize(scan.size());
  for (size_t i = 0; i < scan.size(); ++i) {
    const Eigen::Vector3f& p = scan[i].xyz;
    const double dx = p.x() - ox, dy = p.y() - oy;
    range[i] = static_cast<float>(std::sqrt(dx * dx + dy * dy));  // meters: no overflow to guard as hypot does
    by_sector[SectorOf(p.x(), p.y(), ox, oy, sectors)].push_back(static_cast<int>(i));
  }
  for (auto& s : by_sector) {
    std::sort(s.begin(), s.end(), [&](int a, int b) { return range[a] < range[b]; });
  }
  return by_sector;
}

}  // namespace altpilot::perception::internal

#endif  // ALTPILOT_SERVICES_PERCEPTION_INTERNAL_ROAD_STAR_H_
