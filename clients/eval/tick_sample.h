#ifndef ALTPILOT_CLIENTS_EVAL_TICK_SAMPLE_H_
#define ALTPILOT_CLIENTS_EVAL_TICK_SAMPLE_H_

#include <vector>

#include <Eigen/Core>

#include "altpilot/v1/localization.pb.h"
#include "altpilot/v1/sim.pb.h"
#include "clients/eval/metrics.h"

// From the services' messages to what the metrics see (metrics.h stays free of protos). Shared by
// the open-loop and closed-loop runs, so both score by the same definitions.
namespace altpilot::eval {

// One tick: the estimate's mean, median (when the service sends one; else the mean), 2×2
// position covariance (when the 3×3 is there), variance, updates and health, against the truth
// on the given map.
TickSample MakeTickSample(const v1::PoseEstimate& estimate, const v1::Pose2& truth_given, double distance_m);

// The landmarks Recall@K and DCLR are scored against: every world object of a landmark kind, put
// through the corruption (ResetResponse.world_landmarks); a simulator that does not send them
// falls back to the given map's landmarks.
std::vector<Eigen::Vector2d> ScoringLandmarks(const v1::ResetResponse& world);

}  // namespace altpilot::eval

#endif  // ALTPILOT_CLIENTS_EVAL_TICK_SAMPLE_H_
