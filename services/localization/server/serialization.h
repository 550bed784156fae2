#ifndef ALTPILOT_SERVICES_LOCALIZATION_SERVER_SERIALIZATION_H_
#define ALTPILOT_SERVICES_LOCALIZATION_SERVER_SERIALIZATION_H_

#include <string>

#include "absl/status/statusor.h"
#include "altpilot/v1/localization.pb.h"
#include "services/localization/localizer.h"

// Proto <-> domain conversion for localization, in one place.
namespace altpilot::localization::server {

// A perception result as the filter's frame observation: matches (vehicle-frame x, y), the ESDF
// (Grid2 columns along x → Grid rows along x) and the ground samples. INVALID_ARGUMENT for an
// inconsistent grid or an odd number of sample coordinates.
absl::StatusOr<FrameObservation> FromProto(const v1::PerceptionResult& result);

// Perception's ESDF grid alone (the same checks and transposition as above).
absl::StatusOr<perception::Grid> GridFromProto(const v1::Grid2& grid);

// Session settings over `defaults` (unset fields keep them). INVALID_ARGUMENT naming the field for
// out-of-range values (the options are validated as a whole by Localizer::Create).
absl::StatusOr<LocalizerOptions> FromProto(const v1::SessionConfig& config, const LocalizerOptions& defaults);

// Row-major 3×3 covariance; INVALID_ARGUMENT unless exactly 9 values.
absl::StatusOr<Eigen::Matrix3d> CovarianceFromProto(const v1::PoseWithCovariance& pose);

absl::StatusOr<LandmarkEntry> FromProto(const v1::SessionLandmark& landmark);

// The session's estimate, its landmark queries for the next frame and bookkeeping.
v1::PoseEstimate ToProto(const Localizer& localizer, const std::string& session_id, double time_s);

v1::LocalizationHealth ToProto(Health health);

}  // namespace altpilot::localization::server

#endif  // ALTPILOT_SERVICES_LOCALIZATION_SERVER_SERIALIZATION_H_
