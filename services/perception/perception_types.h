#ifndef ALTPILOT_SERVICES_PERCEPTION_PERCEPTION_TYPES_H_
#define ALTPILOT_SERVICES_PERCEPTION_PERCEPTION_TYPES_H_

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "common/geo/se2.h"

// Value types of perception. Vehicle frame: x forward, y left, z up, origin at the rear axle on
// the ground; meters.
namespace altpilot::perception {

// One LiDAR return already put into the vehicle frame (the sensor's extrinsics applied).
struct ScanPoint {
  Eigen::Vector3f xyz = Eigen::Vector3f::Zero();
  uint16_t ring = 0;        // 0 = lowest beam
  float azimuth_rad = 0.0f; // sensor azimuth of the firing
  float intensity = 0.0f;
};

enum class PointLabel : uint8_t {
  kUnknown = 0,
  kRoad = 1,      // drivable road surface
  kCurb = 2,      // the step between road and sidewalk
  kOffRoad = 3,   // sidewalk, ground, anything at ground level that is not road
  kObstacle = 4,  // above ground (buildings, objects, vehicles)
};

// A row-major float grid in the vehicle frame. Cell (r, c) covers
// x ∈ [x_min + r·res, x_min + (r+1)·res), y ∈ [y_min + c·res, y_min + (c+1)·res): rows run
// forward, columns run left.
struct Grid {
  double x_min = 0.0, y_min = 0.0;
  double resolution_m = 0.1;
  int rows = 0, cols = 0;
  std::vector<float> data;

  float& at(int r, int c) { return data[static_cast<size_t>(r) * cols + c]; }
  float at(int r, int c) const { return data[static_cast<size_t>(r) * cols + c]; }
  bool Contains(double x, double y) const {
    return x >= x_min && y >= y_min && x < x_min + rows * resolution_m && y < y_min + cols * resolution_m;
  }
  // Cell of a vehicle-frame point (callers check Contains first).
  int Row(double x) const { return static_cast<int>((x - x_min) / resolution_m); }
  int Col(double y) const { return static_cast<int>((y - y_min) / resolution_m); }
  Eigen::Vector2d CellCenter(int r, int c) const {
    return {x_min + (r + 0.5) * resolution_m, y_min + (c + 0.5) * resolution_m};
  }
};

// A point of the set L of Algorithm 1: a LiDAR point that projects into the camera image, with the
// pixel it projects to. Its feature is column `index` of the frame's feature matrix.
struct FeaturePoint {
  Eigen::Vector3f position = Eigen::Vector3f::Zero();  // vehicle frame
  int u = 0, v = 0;                                    // pixel
  int scan_index = 0;                                  // index into the scan
};

// For one landmark text feature: the best-matching point of L.
struct LandmarkMatch {
  int landmark = 0;        // index into the query features
  int point = -1;          // index into the feature points; -1 when L is empty
  // The score c ∈ [0, 1] of the match: the clamped cosine, or the calibrated probability (see
  // LandmarkScoreOptions in landmark_matcher.h).
  float similarity = 0.0f;
  float cosine = 0.0f;     // raw cosine of the landmark and the point's feature
  Eigen::Vector3f position = Eigen::Vector3f::Zero();  // vehicle frame
};

}  // namespace altpilot::perception

#endif  // ALTPILOT_SERVICES_PERCEPTION_PERCEPTION_TYPES_H_
