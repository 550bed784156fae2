#ifndef ALTPILOT_SERVICES_SIM_MAP_CORRUPTION_H_
#define ALTPILOT_SERVICES_SIM_MAP_CORRUPTION_H_

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "absl/status/statusor.h"
#include "common/geo/se2.h"
#include "services/map/landmark.h"
#include "services/sim/smooth_field.h"

namespace altpilot::sim {

// How the map the car is given differs from the world.
//
// Realism present at "0 % map noise" (OSM is never the world):
//   map_coverage: the share of the world's landmark-kind objects the map has at all (the rest are
//     unmapped objects of mapped kinds); click_noise_sigma_m: the mapper's click error of every
//     mapped position (isotropic Gaussian, meters); trace_offset_m / trace_correlation_m: a
//     smooth offset field of that maximum amplitude between the map's road centerlines and the
//     world's; width_error_pct: every given way's width is the true one × (1 + U(−e, e) / 100).
//     None of this moves the truth: the car is where it is, its map is wrong.
// The paper's map noise and a harder variant (they move the truth, see CorruptionTransform):
//   scale_pct: the road network scaled by (1 + scale_pct/100) about the map frame's origin; the
//     landmarks stay at their true positions (the paper's reading), or ride along with
//     `scale_landmarks` (the old global similarity transform of the whole map);
//   warp_m / warp_correlation_m: a smooth random displacement field (SmoothField) of that
//     amplitude applied to the road network before the scale: local distortion no scale absorbs.
// Then false negatives (mapped tags removed) and false positives (tags replaced by a different
// kind's), in % of the mapped set: exact for a seed, round(pct × N / 100) landmarks are affected.
// `oracle_map` turns the realism above off (coverage 1, no click noise, no trace offset, true
// widths): the old behaviour, where the map at 0 % is the world.
struct CorruptionOptions {
  double scale_pct = 0.0;
  bool scale_landmarks = false;
  double warp_m = 0.0;
  double warp_correlation_m = 150.0;
  double map_coverage = 0.5;
  double click_noise_sigma_m = 3.0;
  // Extra landmark position noise of an experiment (meters), on top of the click noise
  // (variances add).
  double landmark_noise_sigma_m = 0.0;
  double trace_offset_m = 2.0;
  double trace_correlation_m = 100.0;
  double width_error_pct = 25.0;
  double false_negative_pct = 0.0;
  double false_positive_pct = 0.0;
  bool oracle_map = false;
  uint64_t seed = 1;
};

absl::Status ValidateCorruptionOptions(const CorruptionOptions& options);

// The options with `oracle_map` applied (the realism fields zeroed / coverage 1).
CorruptionOptions Effective(const CorruptionOptions& options);

// The map-frame transform that moves the truth onto the given map:
//   p_given = center + scale · (p + warp(p) − center) + shift
// `shift` is the (millimeter-to-meter) offset between this frame's origin and the given map's
// own origin (the center of its lat/lon box), so that given-frame coordinates compare directly
// with what the car's map service loads.
struct CorruptionTransform {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double scale = 1.0;
  SmoothField warp;
  Eigen::Vector2d shift = Eigen::Vector2d::Zero();

  Eigen::Vector2d Apply(const Eigen::Vector2d& p) const { return center + scale * (p + warp.At(p) - center) + shift; }
  // d p_given / d p.
  Eigen::Matrix2d Jacobian(const Eigen::Vector2d& p) const {
    return scale * (Eigen::Matrix2d::Identity() + warp.Jacobian(p));
  }
  // A true pose as it lies on the given map: the heading turned as the transform turns that
  // direction locally (the image of the heading under the Jacobian; unchanged by a uniform scale).
  geo::Pose2 Apply(const geo::Pose2& p) const;
};

// A landmark as the car's map has it, with the truth it came from (for evaluation).
struct GivenLandmark {
  std::string tag;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // given map frame
  int world_object = -1;                               // index into the true positions given
  bool false_positive = false;                         // its tag was replaced
};

struct CorruptedLandmarks {
  std::vector<GivenLandmark> landmarks;  // unmapped objects and false negatives are absent
  std::vector<char> mapped;              // per true object: the map has it (before false negatives)
  int unmapped = 0;
  int false_negatives = 0;
  int false_positives = 0;
};

// `true_positions`/`true_tags` are the world's objects of landmark kinds (same length). A mapped
// object lies at transform(p) with scale_landmarks, at p + shift without (the landmarks keep their
// true places), plus click and extra noise. The replacement tag of a
// false positive is drawn from the other distinct tags present (or `fallback_tags` when the world
// has a single kind).
absl::StatusOr<CorruptedLandmarks> CorruptLandmarks(const std::vector<Eigen::Vector2d>& true_positions,
                                                    const std::vector<std::string>& true_tags,
                                                    const CorruptionTransform& transform,
                                                    const CorruptionOptions& options,
                                                    const std::vector<std::string>& fallback_tags = {"fountain",
                                                                                                     "bench"});

}  // namespace altpilot::sim

#endif  // ALTPILOT_SERVICES_SIM_MAP_CORRUPTION_H_
