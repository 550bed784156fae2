#include "common/lidar/scan_codec.h"

#include <cmath>
#include <numbers>
#include <string>

#include "absl/strings/str_cat.h"
#include "common/codec/zstd_frame.h"

namespace altpilot::lidar {
namespace {

constexpr size_t kBytesPerPoint = 10;  // x, y, z, azimuth: 2 bytes each; intensity, ring: 1
constexpr double kAzimuthStep = 2 * std::numbers::pi / 65536;

void Put16(std::string& raw, size_t at, uint16_t v) {
  raw[at] = static_cast<char>(v & 0xff);
  raw[at + 1] = static_cast<char>(v >> 8);
}

uint16_t Get16(const std::string& raw, size_t at) {
  return static_cast<uint16_t>(static_cast<uint8_t>(raw[at]) |
                               static_cast<uint16_t>(static_cast<uint8_t>(raw[at + 1])) << 8);
}

}  // namespace

bool PackScan(double quantum_m, v1::LidarScan* scan) {
  const int n = scan->x_size();
  if (!(quantum_m > 0) || !std::isfinite(quantum_m) || n == 0 || scan->y_size() != n || scan->z_size() != n ||
      scan->intensity_size() != n || scan->ring_size() != n || scan->azimuth_size() != n) {
    return false;
  }
  const double inv = 1.0 / quantum_m;
  std::string raw(static_cast<size_t>(n) * kBytesPerPoint, '\0');
  const size_t un = static_cast<size_t>(n);
  uint16_t previous[4] = {0, 0, 0, 0};
  for (int i = 0; i < n; ++i) {
    const double xyz[3] = {scan->x(i) * inv, scan->y(i) * inv, scan->z(i) * inv};
    const double az = scan->azimuth(i), intensity = scan->intensity(i);
    if (!(az >= 0 && az < 2 * std::numbers::pi) || !(intensity >= 0 && intensity <= 1) || scan->ring(i) > 255) {
      return false;
    }
    uint16_t q[4];
    for (int k = 0; k < 3; ++k) {
      if (!(std::abs(xyz[k]) <= 32767)) return false;  // NaN too
      q[k] = static_cast<uint16_t>(static_cast<int16_t>(std::lround(xyz[k])));
    }
    q[3] = static_cast<uint16_t>(std::lround(az / kAzimuthStep) & 0xffff);
    for (int k = 0; k < 4; ++k) {
      Put16(raw, 2 * (k * un + static_cast<size_t>(i)), static_cast<uint16_t>(q[k] - previous[k]));  // mod 2^16
      previous[k] = q[k];
    }
    raw[8 * un + static_cast<size_t>(i)] = static_cast<char>(std::lround(intensity * 255));
    raw[9 * un + static_cast<size_t>(i)] = static_cast<char>(scan->ring(i));
  }
  std::string packed = codec::CompressFrame(raw, 1);
  if (packed.empty()) return false;
  scan->clear_x();
  scan->clear_y();
  scan->clear_z();
  scan->clear_intensity();
  scan->clear_ring();
  scan->clear_azimuth();
  scan->set_points_q_zstd(std::move(packed));
  scan->set_quantum_m(quantum_m);
  scan->set_point_count(static_cast<uint32_t>(n));
  return true;
}

absl::Status UnpackScan(const v1::LidarScan& scan, uint64_t max_points, const std::string& field, v1::LidarScan* out) {
  if (scan.points_q_zstd().empty()) {
    *out = scan;
    return absl::OkStatus();
  }
  const uint64_t n = scan.point_count();
  if (n > max_points) {
    return absl::InvalidArgumentError(absl::StrCat(field, ": ", n, " points (at most ", max_points, ")"));
  }
  if (scan.x_size() || scan.y_size() || scan.z_size() || scan.intensity_size() || scan.ring_size() ||
      scan.azimuth_size()) {
    return absl::InvalidArgumentError(
        absl::StrCat(field, ": both the float arrays and points_q_zstd are set; send one"));
  }
  const double quantum = scan.quantum_m();
  if (!std::isfinite(quantum) || quantum <= 0) {
    return absl::InvalidArgumentError(absl::StrCat(field, ".quantum_m = ", quantum, " must be finite and > 0"));
  }
  const absl::StatusOr<std::string> unpacked = codec::DecompressFrame(
      scan.points_q_zstd(), n * kBytesPerPoint, absl::StrCat(field, ".points_q_zstd (", n, " points)"));
  if (!unpacked.ok()) return unpacked.status();
  const std::string& raw = *unpacked;
  out->Clear();
  *out->mutable_extrinsics() = scan.extrinsics();
  out->set_channels(scan.channels());
  const int count = static_cast<int>(n);
  google::protobuf::RepeatedField<float>* xyz[3] = {out->mutable_x(), out->mutable_y(), out->mutable_z()};
  for (int k = 0; k < 4; ++k) {
    google::protobuf::RepeatedField<float>* values = k < 3 ? xyz[k] : out->mutable_azimuth();
    values->Resize(count, 0.0f);
    const double step = k < 3 ? quantum : kAzimuthStep;
    uint16_t previous = 0;
    for (uint64_t i = 0; i < n; ++i) {
      previous = static_cast<uint16_t>(previous + Get16(raw, 2 * (k * n + i)));
      const double v = k < 3 ? static_cast<int16_t>(previous) * step : previous * step;
      values->Set(static_cast<int>(i), static_cast<float>(v));
    }
  }
  out->mutable_intensity()->Resize(count, 0.0f);
  out->mutable_ring()->Resize(count, 0);
  for (uint64_t i = 0; i < n; ++i) {
    out->mutable_intensity()->Set(static_cast<int>(i), static_cast<uint8_t>(raw[8 * n + i]) / 255.0f);
    out->mutable_ring()->Set(static_cast<int>(i), static_cast<uint8_t>(raw[9 * n + i]));
  }
  return absl::OkStatus();
}

}  // namespace altpilot::lidar
