#ifndef ALTPILOT_COMMON_LIDAR_SCAN_CODEC_H_
#define ALTPILOT_COMMON_LIDAR_SCAN_CODEC_H_

#include <cstdint>
#include <string>

#include "absl/status/status.h"
#include "altpilot/v1/vehicle.pb.h"

namespace altpilot::lidar {

// A LiDAR scan on the wire (vehicle.proto's LidarScan): the packed float arrays, or the packed
// form `points_q_zstd` / `quantum_m` / `point_count`. The packed form, per point: x, y, z as int16
// steps of quantum_m, the azimuth as uint16 steps of 2π/65536 over [0, 2π), the intensity as
// uint8 steps of 1/255, the ring as uint8; stored field by field (all x, then all y, …), x, y, z
// and the azimuth as differences to the previous point, little-endian, one zstd frame.

// 5 mm: a sixth of a VLP-16's ±3 cm range accuracy; ±163 m of reach.
inline constexpr double kScanQuantumM = 0.005;

// Moves `scan`'s arrays into the packed form at `quantum_m` (> 0) when every point fits it (finite
// coordinates within ±32767 steps, azimuth in [0, 2π) (within half a step of 2π it is stored as 0),
// intensity in [0, 1], ring ≤ 255, arrays of one length); otherwise leaves the scan as it is.
// Returns whether it packed.
bool PackScan(double quantum_m, v1::LidarScan* scan);

// `scan` with its points in the float arrays, from either form (a float scan is copied as it is).
// INVALID_ARGUMENT, naming `field`, when the packed form's point_count exceeds `max_points`, the
// float arrays are present too, the quantum is not finite and > 0, or the frame is corrupt or of
// another size (checked before anything is decompressed: memory stays bounded by max_points).
absl::Status UnpackScan(const v1::LidarScan& scan, uint64_t max_points, const std::string& field, v1::LidarScan* out);

}  // namespace altpilot::lidar

#endif  // ALTPILOT_COMMON_LIDAR_SCAN_CODEC_H_
