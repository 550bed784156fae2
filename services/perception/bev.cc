// BEV road mask and ESDF.
//
// Mask: a LiDAR's rings are meters apart on the ground and its blind circle around the car holds
// no returns at all, so road points alone leave most road cells empty. The road region seen from
// the sensor is star-shaped (the outward search of road_segmentation.cc ends it at the first curb
// or obstacle), so it is filled as a star polygon: per angular sector the boundary lies past the
// farthest road return that precedes the sector's first non-road return (by half the gap to that
// return, bounded by max_edge_extension_m); sectors without road add no vertex and their
// neighbours are joined by a chord (a straight road edge through the blind circle), or through
// the star origin when the angular gap is too wide. Road points are then drawn in and the mask is
// closed morphologically (OpenCV) to bridge what sector boundaries miss. Last, with
// blind_obstacle_depth_m (off by default), a sector whose first return is an obstacle (no road
// before it: in the blind circle) is cleared from that return to that far beyond, so the chord
// cannot draw road through a parked car beside the car.
//
// ESDF: E = D(x) − D(1 − x) (docs/perception.md), D being OpenCV's exact Euclidean distance transform
// (DIST_L2, DIST_MASK_PRECISE) to the nearest zero cell, scaled to meters.
#include "services/perception/bev.h"

#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "absl/strings/str_cat.h"
#include "services/perception/internal/road_star.h"

namespace altpilot::perception {
namespace {

constexpr double kMaxCells = 4e6;
constexpr int kShiftBits = 4;  // fillPoly sub-pixel precision: 1/16 cell

int Cells(double extent_m, double resolution_m) { return static_cast<int>(std::ceil(extent_m / resolution_m - 1e-9)); }

}  // namespace

absl::Status ValidateBevOptions(const BevOptions& o) {
  if (!(std::isfinite(o.resolution_m) && o.resolution_m > 0)) {
    return absl::InvalidArgumentError(absl::StrCat("bev options: resolution_m = ", o.resolution_m, " must be > 0"));
  }
  if (!(std::isfinite(o.length_m) && o.length_m > 0 && std::isfinite(o.width_m) && o.width_m > 0 &&
        std::isfinite(o.x_min_m))) {
    return absl::InvalidArgumentError(absl::StrCat("bev options: length_m = ", o.length_m, ", width_m = ", o.width_m,
                                                   " must be finite and > 0, x_min_m = ", o.x_min_m, " finite"));
  }
  const double cells = std::ceil(o.length_m / o.resolution_m) * std::ceil(o.width_m / o.resolution_m);
  if (!(cells <= kMaxCells)) {
    return absl::InvalidArgumentError(
        absl::StrCat("bev options: the grid would have ", cells, " cells, more than the limit of ", kMaxCells));
  }
  if (o.star_sectors < 8 || o.star_sectors > 36000) {
    return absl::InvalidArgumentError(absl::StrCat("bev options: star_sectors = ", o.star_sectors, " must be in [8, 36000]"));
  }
  if (!std::isfinite(o.star_origin_x_m) || !std::isfinite(o.star_origin_y_m)) {
    return absl::InvalidArgumentError("bev options: star origin must be finite");
  }
  if (!(std::isfinite(o.max_edge_extension_m) && o.max_edge_extension_m >= 0)) {
    return absl::InvalidArgumentError(absl::StrCat("bev options: max_edge_extension_m = ", o.max_edge_extension_m, " must be >= 0"));
  }
  if (!(o.max_chord_gap_deg > 0 && o.max_chord_gap_deg < 360)) {
    return absl::InvalidArgumentError(absl::StrCat("bev options: max_chord_gap_deg = ", o.max_chord_gap_deg, " must be in (0, 360)"));
  }
  if (!(std::isfinite(o.blind_obstacle_depth_m) && o.blind_obstacle_depth_m >= 0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("bev options: blind_obstacle_depth_m = ", o.blind_obstacle_depth_m, " must be >= 0"));
  }
  if (!(std::isfinite(o.closing_diameter_m) && o.closing_diameter_m >= 0)) {
    return absl::InvalidArgumentError(absl::StrCat("bev options: closing_diameter_m = ", o.closing_diameter_m, " must be >= 0"));
  }
  return absl::OkStatus();
}

absl::StatusOr<Grid> BuildRoadMask(const std::vector<ScanPoint>& scan, const std::vector<PointLabel>& labels,
                                   const BevOptions& options, const internal::ScanSectors* sectors) {
  if (absl::Status s = ValidateBevOptions(options); !s.ok()) return s;
  if (labels.size() != scan.size()) {
    return absl::InvalidArgumentError(
        absl::StrCat("bev: ", labels.size(), " labels for a scan of ", scan.size(), " points (one label per point)"));
  }
  for (size_t i = 0; i < scan.size(); ++i) {
    if (!scan[i].xyz.allFinite()) return absl::InvalidArgumentError(absl::StrCat("bev: point ", i, " is not finite"));
  }
  Grid g;
  g.x_min = options.x_min_m;
  g.y_min = -options.width_m / 2;
  g.resolution_m = options.resolution_m;
  g.rows = Cells(options.length_m, options.resolution_m);
  g.cols = Cells(options.width_m, options.resolution_m);
  cv::Mat mask = cv::Mat::zeros(g.rows, g.cols, CV_8U);

  // Star polygon of the road region, vertices in angular order around the origin.
  const double ox = options.star_origin_x_m, oy = options.star_origin_y_m;
  internal::ScanSectors local;
  const bool reuse = sectors != nullptr && sectors->Fits(scan.size(), ox, oy, options.star_sectors);
  if (!reuse) local = internal::SortIntoSectors(scan, ox, oy, options.star_sectors);
  const internal::ScanSectors& star = reuse ? *sectors : local;
  const std::vector<float>& range = star.range;
  struct Vertex {
    double angle, x, y;
  };
  std::vector<Vertex> vertices;
  // Sectors whose first return is an obstacle, with no road return before it: (sector, range).
  std::vector<std::pair<int, double>> shadows;
  for (int s = 0; s < star.sectors; ++s) {
    const std::span<const int> sector = star.Sector(s);
    int last_road = -1;
    double boundary = 0;
    for (int i : sector) {
      if (labels[i] == PointLabel::kUnknown) continue;
      if (labels[i] != PointLabel::kRoad) {
        if (last_road >= 0) boundary += std::min(options.max_edge_extension_m, 0.5 * (range[i] - range[last_road]));
        if (last_road < 0 && labels[i] == PointLabel::kObstacle) shadows.emplace_back(s, range[i]);
        break;
      }
      last_road = i;
      boundary = range[i];
    }
    if (last_road < 0) continue;
    const double dx = scan[last_road].xyz.x() - ox, dy = scan[last_road].xyz.y() - oy;
    const double angle = std::atan2(dy, dx), r = std::hypot(dx, dy);
    if (r <= 0) continue;
    vertices.push_back({angle, ox + dx * boundary / r, oy + dy * boundary / r});
  }
  auto to_pixel = [&](double x, double y) {
    const double scale = 1 << kShiftBits;
    const double u = std::clamp(((y - g.y_min) / g.resolution_m - 0.5) * scale, -1e6, 1e6);
    const double v = std::clamp(((x - g.x_min) / g.resolution_m - 0.5) * scale, -1e6, 1e6);
    return cv::Point(static_cast<int>(std::lround(u)), static_cast<int>(std::lround(v)));
  };
  if (!vertices.empty()) {
    const double max_gap = options.max_chord_gap_deg * std::numbers::pi / 180;
    std::vector<cv::Point> polygon;
    for (size_t k = 0; k < vertices.size(); ++k) {
      const Vertex& v = vertices[k];
      polygon.push_back(to_pixel(v.x, v.y));
      const Vertex& next = vertices[(k + 1) % vertices.size()];
      double gap = next.angle - v.angle;
      if (gap <= 0) gap += 2 * std::numbers::pi;  // the wrap (and a single vertex: a full turn)
      if (gap > max_gap) polygon.push_back(to_pixel(ox, oy));
    }
    const cv::Point* pts[] = {polygon.data()};
    const int npts[] = {static_cast<int>(polygon.size())};
    cv::fillPoly(mask, pts, npts, 1, cv::Scalar(1), cv::LINE_8, kShiftBits);
  }
  for (size_t i = 0; i < scan.size(); ++i) {
    const Eigen::Vector3f& p = scan[i].xyz;
    if (labels[i] == PointLabel::kRoad && g.Contains(p.x(), p.y())) mask.at<uint8_t>(g.Row(p.x()), g.Col(p.y())) = 1;
  }
  const int k = static_cast<int>(std::lround(options.closing_diameter_m / options.resolution_m)) | 1;
  if (k >= 3) {
    cv::morphologyEx(mask, mask, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(k, k)));
  }
  // An obstacle in the blind circle (a parked car beside the car, a pole at the corner) has no
  // road return before it, so its sector adds no vertex and the chord of its neighbours would
  // draw road through it: from its nearest return to blind_obstacle_depth_m beyond, not road.
  const double width = 2 * std::numbers::pi / star.sectors;
  for (const auto& [s, r] : options.blind_obstacle_depth_m > 0 ? shadows : decltype(shadows){}) {
    const double a0 = -std::numbers::pi + s * width, a1 = a0 + width, far = r + options.blind_obstacle_depth_m;
    const cv::Point wedge[] = {to_pixel(ox + r * std::cos(a0), oy + r * std::sin(a0)),
                               to_pixel(ox + far * std::cos(a0), oy + far * std::sin(a0)),
                               to_pixel(ox + far * std::cos(a1), oy + far * std::sin(a1)),
                               to_pixel(ox + r * std::cos(a1), oy + r * std::sin(a1))};
    cv::fillConvexPoly(mask, wedge, 4, cv::Scalar(0), cv::LINE_8, kShiftBits);
  }
  g.data.resize(static_cast<size_t>(g.rows) * g.cols);
  for (int r = 0; r < g.rows; ++r) {
    for (int c = 0; c < g.cols; ++c) g.at(r, c) = mask.at<uint8_t>(r, c) ? 1.0f : 0.0f;
  }
  return g;
}

Grid ComputeEsdf(const Grid& road_mask) {
  Grid e = road_mask;
  if (e.rows <= 0 || e.cols <= 0 || e.data.size() != static_cast<size_t>(e.rows) * e.cols) return e;
  cv::Mat road(e.rows, e.cols, CV_8U), off(e.rows, e.cols, CV_8U);
  int road_cells = 0;
  for (int r = 0; r < e.rows; ++r) {
    for (int c = 0; c < e.cols; ++c) {
      const bool on = road_mask.at(r, c) > 0.5f;
      road.at<uint8_t>(r, c) = on;
      off.at<uint8_t>(r, c) = !on;
      road_cells += on;
    }
  }
  // With only one class there is no edge: every cell is as far as the grid's diagonal.
  const float diagonal = static_cast<float>(std::hypot(e.rows, e.cols) * e.resolution_m);
  if (road_cells == 0 || road_cells == e.rows * e.cols) {
    std::fill(e.data.begin(), e.data.end(), road_cells ? diagonal : -diagonal);
    return e;
  }
  cv::Mat d_road, d_off;
  cv::distanceTransform(road, d_road, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  cv::distanceTransform(off, d_off, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  const float res = static_cast<float>(e.resolution_m);
  for (int r = 0; r < e.rows; ++r) {
    for (int c = 0; c < e.cols; ++c) e.at(r, c) = (d_road.at<float>(r, c) - d_off.at<float>(r, c)) * res;
  }
  return e;
}

}  // namespace altpilot::perception
