// Road segmentation of one LiDAR scan, after the urban road filter of Horváth, Pozna and Unger,
// "Real-Time LIDAR-Based Urban Road and Sidewalk Detection for Autonomous Vehicles", Sensors 22(1)
// 194, 2022: a ground estimate, curb cues inside each ring, then a star-shaped search outward
// from the sensor that ends the road in every direction at the first curb or obstacle.
//
//  1. Ground plane n·p + d = 0 by RANSAC (PCL) over points near the car and near z = 0 (the
//     vehicle frame's origin is on the ground; see plane_prior_*), refined by least squares.
//     h = n·p + d is each point's height above the road plane. h > ground_band: kObstacle.
//  2. Curb cues per ring, walking the ring's points in azimuth order (the paper's "X-zero" and
//     "Z-zero" cues, reduced to what a level-mounted scanner needs):
//     - height step: two points of the ring at most curb_max_span apart horizontally whose
//       heights differ by at least curb_min_step; the higher one is a curb point;
//     - angle: the slope of the ring, looked at curb_max_span/4 behind and ahead of a point,
//       turns by at least curb_min_angle while the point stands above the lower side.
//  3. Star search (the paper's "star-shaped search"): points are split into star_sectors angular
//     sectors around the sensor and walked by increasing range. Ground points are road until the
//     first curb point, obstacle (below overhang_clearance), ground point curb_min_step above or
//     below the sector's last road point (the radial step: a curb crossed between two rings) or
//     ground point more than road_max_height off the road plane; ground after it is kOffRoad.
// The curb cues keep the result right where the road is not planar (crown, slopes), where a level
// test alone would fail; the level test catches the curbs a ring crosses almost tangentially.
#include "services/perception/road_segmentation.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "absl/strings/str_cat.h"
#include "services/perception/internal/road_ground_plane.h"
#include "services/perception/internal/road_star.h"

namespace altpilot::perception {
namespace {

bool Positive(double v) { return std::isfinite(v) && v > 0; }

// sqrt of the sum of squares, not std::hypot: the points are meters from the sensor, far from
// overflow, and hypot's guarded form was the segmentation's largest single cost.
float HorizontalDistance(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  const float dx = a.x() - b.x(), dy = a.y() - b.y();
  return std::sqrt(dx * dx + dy * dy);
}

// Slope angle (radians) of the segment a → b: rise over horizontal run.
double SlopeAngle(const Eigen::Vector3f& a, float ha, const Eigen::Vector3f& b, float hb) {
  return std::atan2(static_cast<double>(hb - ha), std::max(1e-3f, HorizontalDistance(a, b)));
}

// Marks curb points of one ring (indices in azimuth order) by the height-step and angle cues.
void MarkCurbsInRing(const std::vector<ScanPoint>& scan, const std::vector<float>& h, const std::vector<int>& ring,
                     const RoadSegmentationOptions& o, std::vector<PointLabel>& labels) {
  const size_t n = ring.size();
  const float span = static_cast<float>(o.curb_max_span_m);
  const float step = static_cast<float>(o.curb_min_step_m);
  const double min_angle = o.curb_min_angle_deg * std::numbers::pi / 180.0;
  auto ground = [&](int i) { return labels[i] == PointLabel::kRoad; };  // still a ground candidate
  std::vector<char> curb(n, 0);
  for (size_t i = 0; i < n; ++i) {
    const int a = ring[i];
    if (!ground(a)) continue;
    for (size_t j = i + 1; j < n; ++j) {
      const int b = ring[j];
      if (HorizontalDistance(scan[a].xyz, scan[b].xyz) > span) break;
      if (!ground(b) || std::abs(h[b] - h[a]) < step) continue;
      curb[h[b] > h[a] ? j : i] = 1;
    }
  }
  // Angle cue: the nearest neighbours at least a quarter of the span away on each side.
  const float look = span / 4;
  for (size_t i = 1; i + 1 < n; ++i) {
    const int p = ring[i];
    if (!ground(p)) continue;
    size_t back = i - 1, ahead = i + 1;
    while (back > 0 && HorizontalDistance(scan[ring[back]].xyz, scan[p].xyz) < look) --back;
    while (ahead + 1 < n && HorizontalDistance(scan[ring[ahead]].xyz, scan[p].xyz) < look) ++ahead;
    const int a = ring[back], b = ring[ahead];
    const float da = HorizontalDistance(scan[a].xyz, scan[p].xyz), db = HorizontalDistance(scan[b].xyz, scan[p].xyz);
    // A neighbour too close (ring end) or too far (dropouts, an occluder): no local shape to judge.
    if (da < look || db < look || da > span || db > span || !ground(a) || !ground(b)) continue;
    const double turn = std::abs(SlopeAngle(scan[p].xyz, h[p], scan[b].xyz, h[b]) -
                                 SlopeAngle(scan[a].xyz, h[a], scan[p].xyz, h[p]));
    if (turn >= min_angle && h[p] >= std::min(h[a], h[b]) + step / 4) curb[i] = 1;
  }
  for (size_t i = 0; i < n; ++i) {
    if (curb[i]) labels[ring[i]] = PointLabel::kCurb;
  }
}

}  // namespace

absl::Status ValidateRoadSegmentationOptions(const RoadSegmentationOptions& o) {
  auto bad = [](const char* field, double v, const char* rule) {
    return absl::InvalidArgumentError(absl::StrCat("road segmentation options: ", field, " = ", v, " must be ", rule));
  };
  if (!Positive(o.max_range_m)) return bad("max_range_m", o.max_range_m, "> 0");
  if (!Positive(o.ground_band_m)) return bad("ground_band_m", o.ground_band_m, "> 0");
  if (!Positive(o.plane_distance_m)) return bad("plane_distance_m", o.plane_distance_m, "> 0");
  if (o.plane_iterations < 1 || o.plane_iterations > 100000) {
    return bad("plane_iterations", o.plane_iterations, "in [1, 100000]");
  }
  if (!Positive(o.curb_min_step_m)) return bad("curb_min_step_m", o.curb_min_step_m, "> 0");
  if (!Positive(o.curb_max_span_m)) return bad("curb_max_span_m", o.curb_max_span_m, "> 0");
  if (!(o.curb_min_angle_deg > 0 && o.curb_min_angle_deg < 180)) {
    return bad("curb_min_angle_deg", o.curb_min_angle_deg, "in (0, 180)");
  }
  if (o.star_sectors < 8 || o.star_sectors > 36000) return bad("star_sectors", o.star_sectors, "in [8, 36000]");
  if (!std::isfinite(o.star_origin_x_m) || !std::isfinite(o.star_origin_y_m)) {
    return absl::InvalidArgumentError("road segmentation options: star origin must be finite");
  }
  if (!Positive(o.plane_fit_range_m)) return bad("plane_fit_range_m", o.plane_fit_range_m, "> 0");
  if (!Positive(o.plane_prior_tolerance_m)) return bad("plane_prior_tolerance_m", o.plane_prior_tolerance_m, "> 0");
  if (!Positive(o.road_max_height_m)) return bad("road_max_height_m", o.road_max_height_m, "> 0");
  if (!Positive(o.overhang_clearance_m)) return bad("overhang_clearance_m", o.overhang_clearance_m, "> 0");
  return absl::OkStatus();
}

absl::StatusOr<std::vector<PointLabel>> SegmentRoad(const std::vector<ScanPoint>& scan,
                                                    const RoadSegmentationOptions& options, size_t max_points,
                                                    internal::ScanSectors* sectors_out) {
  if (absl::Status s = ValidateRoadSegmentationOptions(options); !s.ok()) return s;
  if (scan.empty()) return absl::InvalidArgumentError("road segmentation: the scan is empty");
  if (scan.size() > max_points) {
    return absl::InvalidArgumentError(
        absl::StrCat("road segmentation: the scan has ", scan.size(), " points, more than the limit of ", max_points));
  }
  for (size_t i = 0; i < scan.size(); ++i) {
    if (!scan[i].xyz.allFinite() || !std::isfinite(scan[i].azimuth_rad)) {
      return absl::InvalidArgumentError(absl::StrCat("road segmentation: point ", i, " is not finite (NaN or Inf)"));
    }
  }
  const double ox = options.star_origin_x_m, oy = options.star_origin_y_m;
  internal::ScanSectors local;
  internal::ScanSectors& star = sectors_out != nullptr ? *sectors_out : local;
  star = internal::SortIntoSectors(scan, ox, oy, options.star_sectors);
  const std::vector<float>& range = star.range;

  // 1. Ground plane (default: z = 0 when too few points support a fit).
  std::vector<Eigen::Vector3f> candidates;
  const double fit_range = std::min(options.plane_fit_range_m, options.max_range_m);
  for (size_t i = 0; i < scan.size(); ++i) {
    if (range[i] <= fit_range && std::abs(scan[i].xyz.z()) <= options.plane_prior_tolerance_m) {
      candidates.push_back(scan[i].xyz);
    }
  }
  Eigen::Vector4f plane(0, 0, 1, 0);
  internal::FitGroundPlane(candidates, options.plane_distance_m, options.plane_iterations, plane);
  std::vector<float> h(scan.size());
  std::vector<PointLabel> labels(scan.size(), PointLabel::kRoad);  // kRoad = ground candidate for now
  for (size_t i = 0; i < scan.size(); ++i) {
    h[i] = plane.head<3>().dot(scan[i].xyz) + plane.w();
    if (range[i] > options.max_range_m) {
      labels[i] = PointLabel::kUnknown;
    } else if (h[i] > options.ground_band_m) {
      labels[i] = PointLabel::kObstacle;
    } else if (h[i] < -options.ground_band_m) {
      labels[i] = PointLabel::kOffRoad;
    }
  }

  // 2. Curb cues per ring, in azimuth order.
  int max_ring = 0;
  for (const auto& p : scan) max_ring = std::max<int>(max_ring, p.ring);
  std::vector<std::vector<int>> rings(max_ring + 1);
  for (size_t i = 0; i < scan.size(); ++i) rings[scan[i].ring].push_back(static_cast<int>(i));
  for (auto& ring : rings) {
    std::stable_sort(ring.begin(), ring.end(),
                     [&](int a, int b) { return scan[a].azimuth_rad < scan[b].azimuth_rad; });
    MarkCurbsInRing(scan, h, ring, options, labels);
  }

  // 3. Star-shaped search outward from the sensor.
  for (int s = 0; s < star.sectors; ++s) {
    const std::span<const int> sector = star.Sector(s);
    bool blocked = false;
    float last_road_h = 0.0f;  // the car stands on the road plane
    for (int i : sector) {
      PointLabel& l = labels[i];
      if (l == PointLabel::kUnknown) break;  // sorted by range: the rest is beyond max_range
      if (l == PointLabel::kCurb) {
        blocked = true;
      } else if (l == PointLabel::kObstacle) {
        blocked = blocked || h[i] < options.overhang_clearance_m;
      } else if (l == PointLabel::kOffRoad) {
        blocked = true;
      } else if (blocked || std::abs(h[i]) > options.road_max_height_m ||
                 std::abs(h[i] - last_road_h) >= options.curb_min_step_m) {
        blocked = true;
        l = PointLabel::kOffRoad;
      } else {
        last_road_h = h[i];
      }
    }
  }
  return labels;
}

}  // namespace altpilot::perception
