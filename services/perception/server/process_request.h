#ifndef ALTPILOT_SERVICES_PERCEPTION_SERVER_PROCESS_REQUEST_H_
#define ALTPILOT_SERVICES_PERCEPTION_SERVER_PROCESS_REQUEST_H_

#include "absl/status/status.h"
#include "altpilot/v1/perception.pb.h"
#include "common/text/text_encoder.h"
#include "services/perception/perception.h"

namespace altpilot::perception::server {

inline constexpr int kMaxLandmarkQueries = 1000;
inline constexpr uint32_t kMaxGroundSamples = 5000;
// ProcessRequest.obstacle_range_m's bound (m) and the cell of one obstacle sample (m).
inline constexpr double kMaxObstacleRangeM = 30.0;
inline constexpr double kObstacleCellM = 0.2;

// One ProcessRequest answered: validation, the pipeline, landmark matching (queries given as tags
// are encoded with `text_encoder`, which must be the map's encoder so the features share one space),
// and the result message. The gRPC handler and in-process callers (evaluation, tests) share it, so
// both give byte-identical results for the same frame.
absl::Status ProcessRequest(const Perception& perception, const text::TextEncoder& text_encoder,
                            const v1::ProcessRequest& request, v1::PerceptionResult* result);

}  // namespace altpilot::perception::server

#endif  // ALTPILOT_SERVICES_PERCEPTION_SERVER_PROCESS_REQUEST_H_
