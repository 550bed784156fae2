#include "services/perception/server/serialization.h"

#include <cmath>

#include <Eigen/Geometry>

#include "absl/strings/str_cat.h"
#include "common/grid/grid_codec.h"
#include "common/lidar/scan_codec.h"
#include "services/perception/feature_image_encoder.h"

namespace altpilot::perception::server {
namespace {

// Camera body → optical frame (x right, y down, z forward), as vehicle.proto defines.
Eigen::Matrix3d OpticalInBody() {
  Eigen::Matrix3d m;
  m << 0, 0, 1,  //
      -1, 0, 0,  //
      0, -1, 0;
  return m;
}

bool Finite(const v1::Extrinsics& e) {
  return std::isfinite(e.translation().x()) && std::isfinite(e.translation().y()) &&
         std::isfinite(e.translation().z()) && std::isfinite(e.roll()) && std::isfinite(e.pitch()) &&
         std::isfinite(e.yaw());
}

}  // namespace

Eigen::Isometry3d FromProto(const v1::Extrinsics& e) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(e.translation().x(), e.translation().y(), e.translation().z());
  t.linear() = (Eigen::AngleAxisd(e.yaw(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(e.pitch(), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(e.roll(), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return t;
}

absl::StatusOr<FrameInput> FromProto(const v1::SensorFrame& frame, size_t max_points) {
  FrameInput in;
  v1::LidarScan unpacked;  // a packed scan's points (the simulator's); a float scan is read in place
  const bool packed = !frame.lidar().points_q_zstd().empty();
  if (packed) {
    if (auto s = lidar::UnpackScan(frame.lidar(), max_points, "frame.lidar", &unpacked); !s.ok()) return s;
  }
  const auto& l = packed ? unpacked : frame.lidar();
  const int n = l.x_size();
  if (n == 0) return absl::InvalidArgumentError("the frame's LiDAR scan is empty");
  if (static_cast<size_t>(n) > max_points) {
    return absl::InvalidArgumentError(absl::StrCat("the LiDAR scan has ", n, " points; the limit is ", max_points));
  }
  if (l.y_size() != n || l.z_size() != n || (l.ring_size() != 0 && l.ring_size() != n) ||
      (l.azimuth_size() != 0 && l.azimuth_size() != n) || (l.intensity_size() != 0 && l.intensity_size() != n)) {
    return absl::InvalidArgumentError(absl::StrCat("LiDAR arrays differ in length (x ", n, ", y ", l.y_size(), ", z ",
                                                   l.z_size(), ", ring ", l.ring_size(), ", azimuth ",
                                                   l.azimuth_size(), ")"));
  }
  if (!Finite(l.extrinsics())) return absl::InvalidArgumentError("LiDAR extrinsics must be finite");
  const Eigen::Isometry3f lidar_to_vehicle = FromProto(l.extrinsics()).cast<float>();
  in.scan.resize(n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3f p(l.x(i), l.y(i), l.z(i));
    if (!p.allFinite()) return absl::InvalidArgumentError(absl::StrCat("LiDAR point ", i, " is not finite"));
    ScanPoint& s = in.scan[i];
    s.xyz = lidar_to_vehicle * p;
    s.ring = l.ring_size() ? static_cast<uint16_t>(l.ring(i)) : 0;
    s.azimuth_rad = l.azimuth_size() ? l.azimuth(i) : 0.0f;
    s.intensity = l.intensity_size() ? l.intensity(i) : 0.0f;
  }
  in.frame_seed = frame.sequence() * 0x9e3779b97f4a7c15ULL + 1;
  if (frame.has_camera() && frame.camera().has_features() && !frame.camera().features().data().empty()) {
    const auto& c = frame.camera();
    const auto& k = c.intrinsics();
    if (k.width() == 0 || k.height() == 0 || k.width() > 8192 || k.height() > 8192) {
      return absl::InvalidArgumentError("camera intrinsics: width and height must be in [1, 8192]");
    }
    if (!Finite(c.extrinsics()) || !std::isfinite(k.fx()) || !std::isfinite(k.fy()) || k.fx() <= 0 || k.fy() <= 0) {
      return absl::InvalidArgumentError("camera intrinsics/extrinsics must be finite with fx, fy > 0");
    }
    const auto& f = c.features();
    if (f.grid_width() > 8192 || f.grid_height() > 8192 || f.patch_px() > 8192 || f.dimension() > 8192) {
      return absl::InvalidArgumentError("camera features: grid, patch and dimension must be at most 8192");
    }
    CameraImage image;
    image.width = static_cast<int>(k.width());
    image.height = static_cast<int>(k.height());
    image.features.grid_width = static_cast<int>(f.grid_width());
    image.features.grid_height = static_cast<int>(f.grid_height());
    image.features.patch_px = static_cast<int>(f.patch_px());
    image.features.dimension = static_cast<int>(f.dimension());
    image.features.scale = f.scale();
    image.features.values.assign(reinterpret_cast<const int8_t*>(f.data().data()),
                                 reinterpret_cast<const int8_t*>(f.data().data()) + f.data().size());
    if (auto s = ValidateFeatureImage(image); !s.ok()) return s;
    in.image = std::move(image);
    in.camera.width = static_cast<int>(k.width());
    in.camera.height = static_cast<int>(k.height());
    in.camera.fx = k.fx();
    in.camera.fy = k.fy();
    in.camera.cx = k.cx();
    in.camera.cy = k.cy();
    Eigen::Isometry3d cam = FromProto(c.extrinsics());
    cam.linear() = cam.linear() * OpticalInBody();
    in.camera.camera_to_vehicle = cam;
  }
  return in;
}

v1::Grid2 ToProto(const Grid& g, double quantum_m) {
  v1::Grid2 out;
  out.mutable_origin()->set_x(g.x_min);
  out.mutable_origin()->set_y(g.y_min);
  out.mutable_origin()->set_theta(0.0);
  out.set_resolution_m(g.resolution_m);
  // Grid2 rows run along y, columns along x: transpose.
  out.set_rows(static_cast<uint32_t>(g.cols));
  out.set_cols(static_cast<uint32_t>(g.rows));
  std::vector<float> cells(static_cast<size_t>(g.rows) * g.cols);
  for (int r = 0; r < g.rows; ++r) {
    for (int c = 0; c < g.cols; ++c) cells[static_cast<size_t>(c) * g.rows + r] = g.at(r, c);
  }
  if (quantum_m > 0) {
    grid::SetQuantizedCells(cells, quantum_m, &out);
  } else {
    out.mutable_data()->Add(cells.begin(), cells.end());
  }
  return out;
}

}  // namespace altpilot::perception::server
