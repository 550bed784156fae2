#ifndef ALTPILOT_SERVICES_SIM_SENSORS_H_
#define ALTPILOT_SERVICES_SIM_SENSORS_H_

#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "absl/status/status.h"
#include "common/geo/se2.h"
#include "services/sim/world.h"

namespace altpilot::sim {

// A sensor's mounting on the vehicle: translation (meters) and roll/pitch/yaw (radians) in the
// vehicle frame (x forward, y left, z up, origin at the rear axle on the ground).
struct Mount {
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double roll = 0.0, pitch = 0.0, yaw = 0.0;
  Eigen::Isometry3d transform() const;
};

// A rotating multi-beam LiDAR; the defaults are a Velodyne VLP-16.
struct LidarOptions {
  int channels = 16;
  double min_elevation_deg = -15.0;  // channels evenly spaced from min to max
  double max_elevation_deg = 15.0;
  double azimuth_step_deg = 0.2;     // 1800 firings per revolution
  double max_range_m = 100.0;
  double min_range_m = 0.5;
  double rate_hz = 10.0;
  double range_noise_m = 0.02;       // Gaussian σ of each range (VLP-16 spec: ±3 cm)
  double dropout_probability = 0.02; // returns lost at random (dark or specular surfaces)
  Mount mount = {Eigen::Vector3d(1.2, 0.0, 1.8), 0.0, 0.0, 0.0};
};

absl::Status ValidateLidarOptions(const LidarOptions& options);

// One return, in the sensor frame, like a driver's output. `label`/`surface` are the truth
// (kept for evaluation only; a real LiDAR has none).
struct LidarPoint {
  Eigen::Vector3f xyz = Eigen::Vector3f::Zero();
  float intensity = 0.0f;  // 0..1, from the incidence angle and the surface
  uint16_t ring = 0;       // 0 = lowest beam
  float azimuth_rad = 0.0f;
  Label label = 0;
  SurfaceClass surface = SurfaceClass::kNone;
};

// `vehicle` is the true pose of the vehicle on the ground plane; the vehicle frame's z = 0 sits
// on the surface height under the rear axle. Sensor frame: x forward, y left, z up; beam k at
// elevation min + k·(max − min)/(channels − 1), azimuth counterclockwise from x in steps of
// azimuth_step over a full turn. Points come firing by firing (azimuth), rings ascending; only
// returns are kept (a hit, not dropped, noisy range within [min_range, max_range]). Intensity =
// surface reflectivity × |cos(incidence)|. Invalid options or pose give no points.
std::vector<LidarPoint> SimulateLidar(const World& world, const geo::Pose2& vehicle, const LidarOptions& options,
                                      std::mt19937_64& rng);

// A pinhole camera rendering a per-pixel semantic label image (like CARLA's segmentation camera).
struct CameraOptions {
  int width = 320;
  int height = 180;
  double horizontal_fov_deg = 90.0;  // fx = fy = width / (2 tan(fov/2)), principal point at the center
  double max_range_m = 120.0;
  // Camera frame: x right, y down, z forward (OpenCV). The default mount looks forward.
  Mount mount = {Eigen::Vector3d(1.5, 0.0, 1.5), 0.0, 0.0, 0.0};
  double fx() const;
  double fy() const;
  double cx() const { return width / 2.0; }
  double cy() const { return height / 2.0; }
};

absl::Status ValidateCameraOptions(const CameraOptions& options);

struct LabelImage {
  int width = 0, height = 0;
  std::vector<Label> labels;  // row-major
  std::vector<float> depth;   // meters along the optical axis; 0 = no hit
  std::vector<float> incidence;  // |cos| of the angle between the ray and the surface normal; 0 = no hit
  Label at(int u, int v) const { return labels[static_cast<size_t>(v) * width + u]; }
};

// Pixel (u, v) looks through its center (u + 0.5, v + 0.5). Invalid options or pose give an
// empty image.
LabelImage RenderCamera(const World& world, const geo::Pose2& vehicle, const CameraOptions& options);

// Transform from the camera frame (x right, y down, z forward) to the vehicle frame.
Eigen::Isometry3d CameraToVehicle(const CameraOptions& options);

}  // namespace altpilot::sim

#endif  // ALTPILOT_SERVICES_SIM_SENSORS_H_
