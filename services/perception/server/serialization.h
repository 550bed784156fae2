#ifndef ALTPILOT_SERVICES_PERCEPTION_SERVER_SERIALIZATION_H_
#define ALTPILOT_SERVICES_PERCEPTION_SERVER_SERIALIZATION_H_

#include "absl/status/statusor.h"
#include "altpilot/v1/perception.pb.h"
#include "services/perception/perception.h"

// Proto <-> domain conversion for perception, in one place.
namespace altpilot::perception::server {

// The extrinsics convention of vehicle.proto: Rz(yaw)·Ry(pitch)·Rx(roll), then the translation.
Eigen::Isometry3d FromProto(const v1::Extrinsics& e);

// Validates the frame (equal-length LiDAR arrays, finite values, at most `max_points`, camera
// labels of width·height uint16) and puts the scan into the vehicle frame.
absl::StatusOr<FrameInput> FromProto(const v1::SensorFrame& frame, size_t max_points);

// Grid (rows along x) as Grid2 (columns along x, origin at the (x_min, y_min) corner); with
// quantum_m > 0 in Grid2's quantized form (grid_codec.h: int16 steps of quantum_m, zstd), else
// as float data.
v1::Grid2 ToProto(const Grid& grid, double quantum_m = 0);
// The quantum perception sends its ESDF at (1 cm: far below the 0.2 m cells it is computed on).
inline constexpr double kEsdfQuantumM = 0.01;

}  // namespace altpilot::perception::server

#endif  // ALTPILOT_SERVICES_PERCEPTION_SERVER_SERIALIZATION_H_
