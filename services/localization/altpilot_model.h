#ifndef ALTPILOT_SERVICES_LOCALIZATION_ALTPILOT_MODEL_H_
#define ALTPILOT_SERVICES_LOCALIZATION_ALTPILOT_MODEL_H_

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "absl/status/statusor.h"
#include "services/localization/maplite_model.h"
#include "services/localization/observation_model.h"
#include "services/localization/road_point_cache.h"
#include "services/perception/perception_types.h"

namespace altpilot::localization {

// "altpilot" / "altpilot-l": Algorithm 1 (docs/localization.md).
//   w = Σ_{j ∈ K̃(p)} c_j·d_j − μ·|M(p)| + λ·Σ_{r ∈ R(p)} E(p⁻¹∘r),   log_weight = w / temperature.
// K̃(p): matched landmarks inside the camera's FOV and range seen from p. d_j = α + σ(β d̃_j),
// d̃_j = 1/(‖p∘l_j − k_j‖ + ε). R(p): the v map road points nearest p (RoadPointCache). E: the
// frame's ESDF (nearest cell; road points outside the grid add 0: no evidence either way).
// M(p), μ: the negative information of ObservationOptions::miss_penalty (landmarks in view within
// miss_range_m whose query perception did not detect), beyond the paper. With
// ObservationOptions::road_edge_weight > 0 the log weight also gets that weight × MapLite's
// road-segmentation term (both sides of the road edge; beyond the paper).
// exp is strictly increasing, so the weight exp(w/T) orders particles exactly as w does; T sets
// how sharply: one landmark's d changes by ≈ 0.3 between a 0 m and a 3 m miss (β = 1, ε = 0.5),
// and T = 0.1 turns that into a factor e³ ≈ 20 per landmark, enough to converge in a few frames
// without collapsing the set on one frame's noise.
// Fast path: landmarks bucketed per call on a grid of cell = camera range + camera offset (each
// particle reads 3×3 cells); road points from RoadPointCache (exact k-NN: the cell's sure points
// plus the nearest of its few boundary candidates); no allocation per particle. Cost per particle
// ≈ one sincos, ~10 ns per landmark within reach, ~9 ns per road point (see localization_bench).
class AltPilotModel : public ObservationModel {
 public:
  AltPilotModel(std::string name, const ObservationOptions& options, std::shared_ptr<const map::RoadMap> map);

  std::string name() const override { return name_; }
  bool uses_observations() const override { return true; }
  absl::Status LogWeights(const std::vector<Particle>& particles, const Observation& observation,
                          std::vector<double>* log_weights) const override;
  // An innovation test on the frame's confident detections (c ≥ agreement_min_similarity, within
  // the camera range) that the map has an opinion on from `state`: explained (a landmark of their
  // query within agreement_radius_m of the detected point) or contradicted (one in view, but
  // elsewhere). An object with no landmark of its query in view counts against the state only
  // with `count_unmapped`: counting it always made every landmark missing from the map (the
  // paper's false negatives) a reason to go LOST, and the recovery then jumped across the town
  // (APE > 100 m at 40 % FN); never counting it left a kidnapped car undetected.
  std::optional<AgreementResult> Agreement(const Particle& state, const Observation& observation,
                                          bool count_unmapped) const override;
  bool judges_by_agreement() const override { return true; }
  bool observes_scale() const override { return options_.scale_state; }

  const RoadPointCache& road_points() const { return cache_; }

 private:
  std::string name_;
  ObservationOptions options_;
  std::shared_ptr<const map::RoadMap> map_;
  RoadPointCache cache_;
  // The two-sided road term (ObservationOptions::road_edge_weight > 0), else null.
  std::unique_ptr<MapLiteModel> edges_;
};

// Brute-force step 2 of Algorithm 1 for landmark column `j`: the point whose feature has the
// highest cosine similarity with the landmark's text feature (c clamped to [0, 1]; point = -1
// when there are no points). Features are columns (D×K, D×N). Also what the bench uses as
// perception's matching, so both paths see bit-identical c.
perception::LandmarkMatch BruteForceMatch(const Eigen::MatrixXf& landmark_features, int j,
                                          const Eigen::MatrixXf& point_features,
                                          const std::vector<Eigen::Vector3f>& point_positions);

// The direct reference form of Algorithm 1 (with the miss term): per particle, per visible landmark, a loop over every
// feature point computing its cosine; the v road points by exact k-NN (`road_points` null) or from
// the given cache (the production road points). Same log weights as AltPilotModel.
// lambda from `options` (0 for ALT-Pilot(L)). INVALID_ARGUMENT on mismatched sizes.
absl::StatusOr<std::vector<double>> DirectAlgorithm1(const std::vector<Particle>& particles,
                                                     const Eigen::MatrixXf& landmark_features,
                                                     const Eigen::MatrixXf& point_features,
                                                     const std::vector<Eigen::Vector3f>& point_positions,
                                                     const std::vector<Eigen::Vector2d>& landmark_positions,
                                                     const CameraView& camera, const perception::Grid* esdf,
                                                     const map::RoadMap& map, const ObservationOptions& options,
                                                     const RoadPointCache* road_points = nullptr);

}  // namespace altpilot::localization

#endif  // ALTPILOT_SERVICES_LOCALIZATION_ALTPILOT_MODEL_H_
