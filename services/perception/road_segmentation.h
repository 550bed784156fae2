#ifndef ALTPILOT_SERVICES_PERCEPTION_ROAD_SEGMENTATION_H_
#define ALTPILOT_SERVICES_PERCEPTION_ROAD_SEGMENTATION_H_

#include <vector>

#include "absl/status/statusor.h"
#include "services/perception/internal/road_star.h"
#include "services/perception/perception_types.h"

namespace altpilot::perception {

// Road segmentation of one LiDAR scan: which returns lie on the drivable road surface, separated
// from sidewalks and curbs (a plane fit alone would call a sidewalk road; the 15 cm curb step
// must split them). Method and options documented in road_segmentation.cc.
struct RoadSegmentationOptions {
  // Points farther than this (horizontally) are not classified (kUnknown).
  double max_range_m = 40.0;
  // Ground candidates: within this height band around the fitted ground plane (meters).
  double ground_band_m = 0.25;
  // RANSAC plane fit of the ground (PCL): inlier distance and iterations.
  double plane_distance_m = 0.05;
  int plane_iterations = 100;
  // Curb detection within a ring: a height change of at least this much between neighbouring
  // points (meters) ...
  double curb_min_step_m = 0.05;
  // ... over at most this horizontal distance (meters).
  double curb_max_span_m = 0.6;
  // Angle-based curb cue: the direction change between neighbouring segments of a ring (degrees).
  double curb_min_angle_deg = 25.0;
  // Angular sectors for the star-shaped outward search from the vehicle, centered on the LiDAR's
  // horizontal position in the vehicle frame (meters).
  int star_sectors = 360;
  double star_origin_x_m = 1.2;
  double star_origin_y_m = 0.0;
  // Ground-plane prior: RANSAC sees only points within this horizontal range of the star origin
  // and within ±plane_prior_tolerance_m of z = 0 (the vehicle frame's origin is on the ground, so
  // the road passes near z = 0; without the prior a narrow street's sidewalks and verges, which
  // often hold more points than the road, would win the fit).
  double plane_fit_range_m = 15.0;
  double plane_prior_tolerance_m = 0.07;
  // The outward search stops at a ground point more than this above or below the road plane
  // (a level change: sidewalk, verge) ...
  double road_max_height_m = 0.05;
  // ... and at an obstacle point, except those higher than this above the plane (overhangs the
  // car passes under).
  double overhang_clearance_m = 3.0;
};

absl::Status ValidateRoadSegmentationOptions(const RoadSegmentationOptions& options);

// One label per input point (same order). INVALID_ARGUMENT for an empty scan, NaN/Inf points or
// more than `max_points` points. `sectors_out` (may be null) receives the scan's star sectors,
// for BuildRoadMask to reuse.
absl::StatusOr<std::vector<PointLabel>> SegmentRoad(const std::vector<ScanPoint>& scan,
                                                    const RoadSegmentationOptions& options,
                                                    size_t max_points = 500000,
                                                    internal::ScanSectors* sectors_out = nullptr);

}  // namespace altpilot::perception

#endif  // ALTPILOT_SERVICES_PERCEPTION_ROAD_SEGMENTATION_H_
