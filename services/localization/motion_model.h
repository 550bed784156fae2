#ifndef ALTPILOT_SERVICES_LOCALIZATION_MOTION_MODEL_H_
#define ALTPILOT_SERVICES_LOCALIZATION_MOTION_MODEL_H_

#include <random>

#include "absl/status/status.h"
#include "common/geo/se2.h"

// Odometry motion model of Thrun, Burgard, Fox, "Probabilistic Robotics" (2005), §5.4, sampled as
// in Table 5.6. The odometry increment u = (dx, dy, dθ) (vehicle frame of the previous pose: x
// forward, y left, meters and radians) is decomposed into a rotation δrot1 = atan2(dy, dx), a
// translation δtrans = ‖(dx, dy)‖ and a rotation δrot2 = dθ − δrot1. Each part is perturbed by
// zero-mean Gaussian noise with variance
//   rot1:  α1·δrot1² + α2·δtrans² + rotation_floor_rad²
//   trans: α3·δtrans² + α4·(δrot1² + δrot2²) + translation_floor_m²
//   rot2:  α1·δrot2² + α2·δtrans² + rotation_floor_rad²
// (the book's variances; the floors are an addition so a stationary set never collapses).
// Reversing (dx < 0) is decomposed with a negative δtrans and δrot1 = atan2(−dy, −dx), so driving
// backwards does not count as two half turns of rotation noise.
namespace altpilot::localization {

struct MotionOptions {
  // Defaults sized for car odometry (wheel encoders + yaw rate) sampled every ~1-2 m, with margin
  // over its true error (≈ 1 % of distance, ≈ 1 mrad/m of heading) so the set keeps covering the
  // truth between landmarks; measured in localizer_test: 10× smaller α2/α3 leave the set tighter
  // than its error (it drifts off and goes LOST), 10× larger α2 fans it out (dead reckoning's mean
  // lags by hundreds of meters over a kilometer). The book's variances grow with the square of
  // the increment, so they assume increments of about that size.
  double alpha1 = 0.01;   // α1, rotation noise from rotation (rad²/rad²): 10 % sd of a turn
  double alpha2 = 1e-4;    // α2, rotation noise from translation (rad²/m²): 10 mrad sd per meter
  double alpha3 = 0.0025;  // α3, translation noise from translation (m²/m²): 5 % sd
  double alpha4 = 0.001;  // α4, translation noise from rotation (m²/rad²)
  double translation_floor_m = 0.02;   // sd added to every translation (m)
  double rotation_floor_rad = 0.002;   // sd added to every rotation (rad)
  // Odometry-to-map scale carried by each particle: drawn N(1, scale_sd) (clamped to ±3 sd) when
  // the set is initialized or particles are injected, then a random walk of scale_walk_sd per √m
  // driven. A map off by 20 % in scale makes odometry disagree with the map by 20 % of every
  // meter: a bias no zero-mean α3 noise can follow between landmarks (the set drifts off, goes
  // LOST); with the scale in the state the landmarks select it. 0.1 covers ±30 %; 0 = odometry
  // is at map scale. Only models that observe the scale use it (ObservationModel::observes_scale).
  // The walk is the scale's own variation along a drive (speed-dependent slip alone moves it by
  // 0.2 % per m/s, i.e. about 2 % between a crawl and 10 m/s over tens of meters) and keeps the
  // set's scales diverse enough to leave a wrong value (docs/localization.md, "The scale's walk").
  double scale_sd = 0.1;
  double scale_walk_sd = 0.005;  // per √m
};

// A scale drawn from the prior N(1, scale_sd), clamped to ±3 sd (two raw draws).
double SampleScale(const MotionOptions& options, std::mt19937_64& rng);

// OK, or INVALID_ARGUMENT naming the first negative or non-finite field.
absl::Status ValidateMotionOptions(const MotionOptions& options);

// One sample of the pose after `odometry_delta` from `pose` (map frame). Pure apart from the
// draws taken from `rng` (four raw 64-bit draws per call, via common/random.h, so a seed gives
// the same samples on every standard library). With all α and floors zero the result is exactly
// pose * odometry_delta. Preconditions (checked by callers): options valid, inputs finite.
// `scale` (when given): the translation is multiplied by *scale before the noise, then *scale
// takes one random-walk step (the same four draws).
geo::Pose2 SampleMotion(const geo::Pose2& pose, const geo::Pose2& odometry_delta, const MotionOptions& options,
                        std::mt19937_64& rng, double* scale = nullptr);

}  // namespace altpilot::localization

#endif  // ALTPILOT_SERVICES_LOCALIZATION_MOTION_MODEL_H_
