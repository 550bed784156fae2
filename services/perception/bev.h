#ifndef ALTPILOT_SERVICES_PERCEPTION_BEV_H_
#define ALTPILOT_SERVICES_PERCEPTION_BEV_H_

#include <vector>

#include "absl/status/statusor.h"
#include "services/perception/internal/road_star.h"
#include "services/perception/perception_types.h"

namespace altpilot::perception {

// The bird's-eye-view road grid around the car and its signed distance field.
struct BevOptions {
  // Extent in the vehicle frame: x ∈ [x_min, x_min + length), y ∈ [-width/2, width/2).
  double length_m = 30.0;
  double width_m = 15.0;
  double x_min_m = -10.0;
  double resolution_m = 0.1;
  // Star-shaped road region: sectors around the LiDAR's horizontal position (vehicle frame,
  // meters), as in RoadSegmentationOptions.
  int star_sectors = 360;
  double star_origin_x_m = 1.2;
  double star_origin_y_m = 0.0;
  // A sector's road boundary lies past its farthest road return by half the gap to the first
  // non-road return behind it, at most this far (meters).
  double max_edge_extension_m = 0.5;
  // Neighbouring boundary points more than this far apart in angle (degrees) are joined through
  // the star origin instead of by a straight chord.
  double max_chord_gap_deg = 170.0;
  // Morphological closing of the mask with an elliptic kernel of this diameter (meters; 0 = none).
  double closing_diameter_m = 0.5;
  // A sector whose first return is an obstacle, with no road return before it (an obstacle in
  // the blind circle: a parked car beside the car), is not road from that return to this far
  // beyond it (meters; 0 = off): the obstacle's body. What it hides farther out is left to the
  // neighbouring sectors (a whole shadow would draw a pole's as a thin wall across the road).
  // Off: this grid is localization's road geometry, and at 1 m the kidnapped-car test went LOST
  // 270 m after the kidnap instead of 98 m; the car drives by the pilot's obstacle memory instead
  // (services/pilot/obstacle_memory.h), which keeps the obstacles out of this grid.
  double blind_obstacle_depth_m = 0.0;
};

absl::Status ValidateBevOptions(const BevOptions& options);

// Binary road mask (1 = road, 0 = not) from the segmented scan: road points fill their cells and
// the gaps between neighbouring road returns (rings are meters apart at range) are closed along
// the star-shaped road region seen from the vehicle. Documented in bev.cc.
// `sectors`: the scan's star sectors from SegmentRoad, used when they were built around this
// star origin with this sector count (else, or null, sorted here).
absl::StatusOr<Grid> BuildRoadMask(const std::vector<ScanPoint>& scan, const std::vector<PointLabel>& labels,
                                   const BevOptions& options, const internal::ScanSectors* sectors = nullptr);

// E(x) = D(x) − D(1 − x) in meters (OpenCV's exact Euclidean distance transform): positive on the
// road (distance to the nearest non-road cell), negative off it.
Grid ComputeEsdf(const Grid& road_mask);

}  // namespace altpilot::perception

#endif  // ALTPILOT_SERVICES_PERCEPTION_BEV_H_
