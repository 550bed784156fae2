#ifndef ALTPILOT_SERVICES_PERCEPTION_INTERNAL_ROAD_STAR_H_
#define ALTPILOT_SERVICES_PERCEPTION_INTERNAL_ROAD_STAR_H_

#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>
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

// A scan's point indices grouped by angular sector around (ox, oy), each sector sorted by
// ascending horizontal range from there; `range` holds that range per point. One flat array
// (sector s is order[start[s] .. start[s + 1])), built once per frame and read by both the road
// segmentation and the BEV mask when their star origins and sector counts agree.
struct ScanSectors {
  double ox = 0.0, oy = 0.0;
  int sectors = 0;
  std::vector<int> start;  // sectors + 1 offsets into `order`
  std::vector<int> order;
  std::vector<float> range;

  std::span<const int> Sector(int s) const {
    return std::span<const int>(order.data() + start[s], static_cast<size_t>(start[s + 1] - start[s]));
  }
  // Built for this scan size, origin and sector count.
  bool Fits(size_t points, double x, double y, int count) const {
    return sectors == count && ox == x && oy == y && range.size() == points && order.size() == points;
  }
};

// The points of a finite scan sorted into sectors: each sector's indices in scan order, then
// sorted by range (ties keep the order std::sort gives that sequence: the same as sorting each
// sector's own list, as this did before it was flat).
inline ScanSectors SortIntoSectors(const std::vector<ScanPoint>& scan, double ox, double oy, int sectors) {
  ScanSectors out;
  out.ox = ox, out.oy = oy, out.sectors = sectors;
  out.range.resize(scan.size());
  out.start.assign(static_cast<size_t>(sectors) + 1, 0);
  std::vector<int> sector_of(scan.size());
  for (size_t i = 0; i < scan.size(); ++i) {
    const Eigen::Vector3f& p = scan[i].xyz;
    const double dx = p.x() - ox, dy = p.y() - oy;
    out.range[i] = static_cast<float>(std::sqrt(dx * dx + dy * dy));  // meters: no overflow to guard as hypot does
    sector_of[i] = SectorOf(p.x(), p.y(), ox, oy, sectors);
    ++out.start[sector_of[i] + 1];
  }
  for (int s = 0; s < sectors; ++s) out.start[s + 1] += out.start[s];
  out.order.resize(scan.size());
  std::vector<int> fill(out.start.begin(), out.start.end() - 1);
  for (size_t i = 0; i < scan.size(); ++i) out.order[fill[sector_of[i]]++] = static_cast<int>(i);
  const std::vector<float>& range = out.range;
  for (int s = 0; s < sectors; ++s) {
    std::sort(out.order.begin() + out.start[s], out.order.begin() + out.start[s + 1],
              [&](int a, int b) { return range[a] < range[b]; });
  }
  return out;
}

}  // namespace altpilot::perception::internal

#endif  // ALTPILOT_SERVICES_PERCEPTION_INTERNAL_ROAD_STAR_H_
