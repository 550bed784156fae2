#include "services/sim/sensors.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "common/random.h"

namespace altpilot::sim {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

// Diffuse reflectivity per surface (0..1) of the LiDAR intensity model: asphalt is dark, concrete
// curbs and plaster walls bright, painted landmark metal brighter still.
float Reflectivity(SurfaceClass c) {
  switch (c) {
    case SurfaceClass::kRoad: return 0.12f;
    case SurfaceClass::kCurb: return 0.40f;
    case SurfaceClass::kSidewalk: return 0.30f;
    case SurfaceClass::kGround: return 0.22f;
    case SurfaceClass::kBuilding: return 0.45f;
    case SurfaceClass::kLandmark: return 0.65f;
    case SurfaceClass::kNone: return 0.0f;
  }
  return 0.0f;
}

bool Finite(const Mount& m) {
  return m.translation.allFinite() && std::isfinite(m.roll) && std::isfinite(m.pitch) && std::isfinite(m.yaw);
}

// The vehicle frame in the world: on the ground plane pose, at the surface height under the rear
// axle, level.
Eigen::Isometry3d VehicleToWorld(const World& world, const geo::Pose2& vehicle) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(vehicle.x(), vehicle.y(), world.HeightAt(vehicle.translation()));
  t.linear() = Eigen::AngleAxisd(vehicle.theta(), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return t;
}

}  // namespace

// Rotation Rz(yaw)·Ry(pitch)·Rx(roll): roll about the sensor's x, then pitch about y (positive
// tilts x down), then yaw about z.
Eigen::Isometry3d Mount::transform() const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = translation;
  t.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return t;
}

absl::Status ValidateLidarOptions(const LidarOptions& o) {
  if (o.channels < 1 || o.channels > 256) return absl::InvalidArgumentError("lidar options: channels must be in [1, 256]");
  if (!(o.min_elevation_deg >= -90 && o.min_elevation_deg <= o.max_elevation_deg && o.max_elevation_deg <= 90)) {
    return absl::InvalidArgumentError("lidar options: need -90 <= min_elevation_deg <= max_elevation_deg <= 90");
  }
  if (!(o.azimuth_step_deg >= 0.01 && o.azimuth_step_deg <= 360)) {
    return absl::InvalidArgumentError("lidar options: azimuth_step_deg must be in [0.01, 360]");
  }
  if (!(o.max_range_m > 0 && o.max_range_m <= 1000)) {
    return absl::InvalidArgumentError("lidar options: max_range_m must be in (0, 1000] meters");
  }
  if (!(o.min_range_m >= 0 && o.min_range_m < o.max_range_m)) {
    return absl::InvalidArgumentError("lidar options: need 0 <= min_range_m < max_range_m");
  }
  if (!(o.rate_hz > 0 && o.rate_hz <= 100)) return absl::InvalidArgumentError("lidar options: rate_hz must be in (0, 100]");
  if (!(o.range_noise_m >= 0 && o.range_noise_m <= 10)) {
    return absl::InvalidArgumentError("lidar options: range_noise_m must be in [0, 10] meters");
  }
  if (!(o.dropout_probability >= 0 && o.dropout_probability <= 1)) {
    return absl::InvalidArgumentError("lidar options: dropout_probability must be in [0, 1]");
  }
  if (!Finite(o.mount)) return absl::InvalidArgumentError("lidar options: the mount must be finite");
  return absl::OkStatus();
}

std::vector<LidarPoint> SimulateLidar(const World& world, const geo::Pose2& vehicle, const LidarOptions& options,
                                      std::mt19937_64& rng) {
  std::vector<LidarPoint> points;
  if (!ValidateLidarOptions(options).ok() || !vehicle.IsFinite()) return points;
  const Eigen::Isometry3d sensor = VehicleToWorld(world, vehicle) * options.mount.transform();
  const Eigen::Matrix3d rot = sensor.linear();
  const Eigen::Vector3d origin = sensor.translation();
  const int channels = options.channels;

  std::vector<double> cos_el(channels), sin_el(channels), slope(channels);
  for (int k = 0; k < channels; ++k) {
    const double frac = channels > 1 ? static_cast<double>(k) / (channels - 1) : 0.0;
    const double el = (options.min_elevation_deg + frac * (options.max_elevation_deg - options.min_elevation_deg)) * kDegToRad;
    cos_el[k] = std::cos(el);
    sin_el[k] = std::sin(el);
    slope[k] = std::tan(el);
  }
  // A level scanner's beams of one firing lie in one vertical half-plane: cast them as a fan.
  const bool level = options.mount.roll == 0 && options.mount.pitch == 0 &&
                     std::max(std::abs(options.min_elevation_deg), std::abs(options.max_elevation_deg)) < 89.0;
  const double heading0 = vehicle.theta() + options.mount.yaw;
  const int firings = std::max(1, static_cast<int>(std::lround(360.0 / options.azimuth_step_deg)));
  points.reserve(static_cast<size_t>(firings) * channels);
  // Raw draws mapped by common/random.h (std:: distributions differ between standard libraries).
  auto noise = [&rng, sigma = options.range_noise_m] { return sigma * random::StandardNormalPair(rng).first; };

  World::Caster caster(world);
  std::vector<RayHit> hits(channels);
  for (int a = 0; a < firings; ++a) {
    const double az = a * options.azimuth_step_deg * kDegToRad;
    const double ca = std::cos(az), sa = std::sin(az);
    if (level) {
      caster.RaycastFan(origin, Eigen::Vector2d(std::cos(heading0 + az), std::sin(heading0 + az)), slope,
                        options.max_range_m, hits);
    }
    for (int k = 0; k < channels; ++k) {
      const Eigen::Vector3d dir_sensor(cos_el[k] * ca, cos_el[k] * sa, sin_el[k]);
      const Eigen::Vector3d dir = rot * dir_sensor;
      const RayHit hit = level ? hits[k] : caster.Raycast(origin, dir, options.max_range_m);
      if (hit.surface == SurfaceClass::kNone) continue;
      if (options.dropout_probability > 0 && random::Uniform01(rng) < options.dropout_probability) continue;
      const double range = options.range_noise_m > 0 ? hit.range + noise() : hit.range;
      if (range < options.min_range_m || range > options.max_range_m) continue;
      LidarPoint& p = points.emplace_back();
      p.xyz = (dir_sensor * range).cast<float>();
      p.intensity = Reflectivity(hit.surface) * std::abs(hit.normal.dot(dir.cast<float>()));
      p.ring = static_cast<uint16_t>(k);
      p.azimuth_rad = static_cast<float>(az);
      p.label = hit.label;
      p.surface = hit.surface;
    }
  }
  return points;
}

double CameraOptions::fx() const { return width / (2.0 * std::tan(horizontal_fov_deg * kDegToRad / 2.0)); }
double CameraOptions::fy() const { return fx(); }

absl::Status ValidateCameraOptions(const CameraOptions& o) {
  if (o.width < 1 || o.height < 1 || o.width > 8192 || o.height > 8192) {
    return absl::InvalidArgumentError(
        absl::StrCat("camera options: width and height must be in [1, 8192] pixels (got ", o.width, " x ", o.height, ")"));
  }
  if (!(o.horizontal_fov_deg > 0 && o.horizontal_fov_deg < 180)) {
    return absl::InvalidArgumentError("camera options: horizontal_fov_deg must be in (0, 180)");
  }
  if (!(o.max_range_m > 0 && o.max_range_m <= 1000)) {
    return absl::InvalidArgumentError("camera options: max_range_m must be in (0, 1000] meters");
  }
  if (!Finite(o.mount)) return absl::InvalidArgumentError("camera options: the mount must be finite");
  return absl::OkStatus();
}

Eigen::Isometry3d CameraToVehicle(const CameraOptions& options) {
  // Columns: the camera's x (right), y (down), z (forward) in the mount frame (x fwd, y left, z up).
  Eigen::Matrix3d optical;
  optical << 0, 0, 1,  //
      -1, 0, 0,        //
      0, -1, 0;
  Eigen::Isometry3d t = options.mount.transform();
  t.linear() = t.linear() * optical;
  return t;
}

LabelImage RenderCamera(const World& world, const geo::Pose2& vehicle, const CameraOptions& options) {
  LabelImage image;
  if (!ValidateCameraOptions(options).ok() || !vehicle.IsFinite()) return image;
  const int w = options.width, h = options.height;
  image.width = w;
  image.height = h;
  image.labels.assign(static_cast<size_t>(w) * h, LabelOf(SurfaceClass::kNone));
  image.depth.assign(static_cast<size_t>(w) * h, 0.0f);
  image.incidence.assign(static_cast<size_t>(w) * h, 0.0f);
  const Eigen::Isometry3d camera = VehicleToWorld(world, vehicle) * CameraToVehicle(options);
  const Eigen::Matrix3d rot = camera.linear();
  const Eigen::Vector3d origin = camera.translation();
  const double fx = options.fx(), fy = options.fy(), cx = options.cx(), cy = options.cy();
  // `ray` is the unit ray in the camera frame; its z is depth per unit range.
  auto store = [&](int u, int v, const RayHit& hit, const Eigen::Vector3d& ray) {
    if (hit.surface == SurfaceClass::kNone) return;
    const size_t i = static_cast<size_t>(v) * w + u;
    image.labels[i] = hit.label;
    image.depth[i] = static_cast<float>(hit.range * ray.z());
    image.incidence[i] = std::abs(hit.normal.dot((rot * ray).cast<float>()));
  };

  World::Caster caster(world);
  if (options.mount.roll == 0 && options.mount.pitch == 0) {
    // A level camera's pixel column lies in one vertical half-plane: cast it as a fan, bottom
    // row (lowest slope) first.
    std::vector<double> slopes(h);
    std::vector<RayHit> hits(h);
    for (int u = 0; u < w; ++u) {
      const double xn = (u + 0.5 - cx) / fx, across = std::sqrt(1.0 + xn * xn);
      const Eigen::Vector3d forward = rot * Eigen::Vector3d(xn, 0, 1);  // horizontal for a level camera
      for (int i = 0; i < h; ++i) slopes[i] = -((h - 1 - i) + 0.5 - cy) / fy / across;
      caster.RaycastFan(origin, forward.head<2>() / across, slopes, options.max_range_m, hits);
      for (int i = 0; i < h; ++i) {
        const int v = h - 1 - i;
        const double yn = (v + 0.5 - cy) / fy;
        store(u, v, hits[i], Eigen::Vector3d(xn, yn, 1.0).normalized());
      }
    }
    return image;
  }
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      // Through the pixel's center; z of the unit ray is depth per unit range.
      const Eigen::Vector3d ray = Eigen::Vector3d((u + 0.5 - cx) / fx, (v + 0.5 - cy) / fy, 1.0).normalized();
      store(u, v, caster.Raycast(origin, rot * ray, options.max_range_m), ray);
    }
  }
  return image;
}

}  // namespace altpilot::sim
