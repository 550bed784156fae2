#ifndef ALTPILOT_SERVICES_LOCALIZATION_OBSERVATION_MODEL_H_
#define ALTPILOT_SERVICES_LOCALIZATION_OBSERVATION_MODEL_H_

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "services/localization/localization_types.h"
#include "services/map/road_map.h"

namespace altpilot::localization {

// What ObservationModel::Agreement found in one frame.
struct AgreementResult {
  double fraction = 0;  // of the frame's confident evidence that agrees with the state, in [0, 1]
  // Map positions of the landmarks that explained a detection (the filter confirms a pose only
  // after FilterOptions::confirm_landmarks distinct ones).
  std::vector<Eigen::Vector2d> explained;
  // Map-frame points (seen from the state) of the confident detections counted against it.
  std::vector<Eigen::Vector2d> contradicted;
};

// Scores particles against one frame's observation. Implementations: "altpilot" (Algorithm 1),
// "altpilot-l" (landmarks only, λ = 0), "maplite" (road segmentation vs the OSM network),
// "deadreck" (no observation). Each documents the monotone transform that turns its score into a
// weight: the filter multiplies weights by exp(log_weights[i]). Thread-safe (const).
class ObservationModel {
 public:
  virtual ~ObservationModel() = default;
  virtual std::string name() const = 0;
  // False for "deadreck": the filter then skips the weight update entirely.
  virtual bool uses_observations() const = 0;
  // log_weights->size() == particles.size() on success. INVALID_ARGUMENT for unusable input
  // (non-finite values); an observation without the parts the model needs gives all zeros.
  virtual absl::Status LogWeights(const std::vector<Particle>& particles, const Observation& observation,
                                  std::vector<double>* log_weights) const = 0;
  // The fraction in [0, 1] of this frame's confident evidence that agrees with `state` (the set's
  // mean pose and scale; an innovation
  // test for the health state), or nullopt when the frame holds no such evidence. The filter uses it,
  // when given, to decide whether an update is "unlikely"; otherwise it compares the likelihood with
  // its long-run average (Thrun et al. Table 8.3), which only works for models whose likelihood
  // scale does not depend on how much the frame happens to contain.
  // `count_unmapped`: whether evidence the map has no opinion on (an object with no landmark of
  // its kind in view) counts against the state; the filter sets it once nothing has been
  // explained for a while (FilterOptions::unmapped_evidence_after_m).
  virtual std::optional<AgreementResult> Agreement(const Particle& /*state*/, const Observation& /*observation*/,
                                                  bool /*count_unmapped*/) const {
    return std::nullopt;
  }
  // True when Agreement is this model's health test even on frames where it returns nullopt (the
  // likelihood test is then not used at all).
  virtual bool judges_by_agreement() const { return false; }
  // True when the model's evidence can tell one place of the map from another, so that while LOST
  // the filter may replace part of its set with poses from anywhere (augmented MCL). A model of
  // road geometry alone scores a random pose on any similar street as well as the right one: the
  // injected poses would spread the set over the town instead of recovering it.
  virtual bool supports_relocalization() const { return true; }
  // True when the model measures distances along the road (landmark positions), so that the
  // particles' odometry scale (MotionOptions::scale_sd) is observable; otherwise the filter keeps
  // every particle at scale 1.
  virtual bool observes_scale() const { return false; }
};

// Options of the observation models (Algorithm 1 symbols; defaults documented in the .cc).
struct ObservationOptions {
  double alpha = -0.5;      // α, distance-factor offset
  double beta = 2.0;        // β, distance-factor slope (1/m)
  double epsilon = 0.5;     // ε (m), keeps d̃ finite
  double lambda = 0.005;    // λ, weight of the ESDF (yaw) term
  // Bound of each road point's ESDF value in the yaw term, meters (0 = unbounded, the paper's
  // term). The ESDF is the signed distance to the observed road's edge, unbounded off the road:
  // a map road point that falls where the frame saw no road (a trace a few meters off, a road
  // hidden behind parked cars, beyond the LiDAR's reach) cost the pose tens of meters each,
  // so a few such points outweighed every landmark. Clamped, one road point moves w by at most
  // 2·λ·esdf_clamp_m. [0, 100].
  double esdf_clamp_m = 0.0;
  // Bound of the ESDF's positive side in the yaw term, meters (beyond the paper; 0 = unbounded).
  // Inside the road the ESDF is the distance to the nearest cell perception did not see as road:
  // about half the width on the centerline of an ordinary street, but tens of meters in a plaza, a
  // wide junction or a roundabout such as Berlin's Großer Stern, where it grows toward whichever
  // side of the grid is farthest from the few non-road cells. Uncapped, the term rewarded particles
  // for putting the map's road points deeper into that area, which has nothing to do with where the
  // mapped road is, and on a development drive into the Großer Stern pulled the set behind the car
  // (it settled on an odometry scale of 0.74 within 35 m, tight, and was 190 m off after 450 m).
  // Capped, a road point deeper inside the road than a two-lane street's half width says nothing
  // more; off the road the term is unchanged. [0, 100].
  double esdf_road_cap_m = 3.5;
  // The yaw term as a calibrated likelihood ratio (beyond the paper; false: Algorithm 1's
  // λ·Σ E(r)). Each of the particle's road points that falls inside the frame's grid contributes
  // ln((1 − ε)·ρ(E) + ε) nats, ρ(E) = p(E | the pose is right) / p(E | a pose elsewhere on the
  // road network): the ratio of how often a map road point lands on an ESDF value E at the true pose
  // and at poses drawn over the map's roads, measured on development drives (EsdfLikelihoodRatio in
  // internal/model_math.h says where and how). Measured so, a road point off the seen road is
  // 20× less likely at the truth (ρ ≈ 0.05, about −3 nats), one near the road's edge half as likely,
  // one deep inside 1.5–2× more: Algorithm 1's linear sum had these the other way round (the
  // deepest points, where right and wrong poses differ least, moved w the most). ε
  // (esdf_outlier) bounds what one point can cost (a map trace meters off, a road perception did
  // not see). The v points of a frame are one road seen at 1 m spacing, not v independent
  // measurements: their sum is multiplied by esdf_effective_points / v. Not divided by the
  // temperature (nats, like the mixture landmark term); λ = 0 still turns the term off (ALT-Pilot(L)).
  // Off by default: from global starts on the development drives it converged later or not at all,
  // because the truth's off-road points come in runs tens of meters long (an OSM trace 1–2 m
  // beside the seen road through a curve) that a per-point model charges in every frame
  // (docs/localization.md, "The yaw term as a likelihood ratio"). (0, 1); (0, 1024].
  bool esdf_likelihood = false;
  double esdf_outlier = 0.05;
  double esdf_effective_points = 4.0;
  int road_points_v = 32;   // v, closest map road points per particle
  // Monotone transform: weight ∝ exp(w / temperature).
  double temperature = 0.1;
  // MapLite: σ of the distance to the road network's edge (m) and the outlier floor.
  double maplite_sigma_m = 1.0;
  double maplite_outlier = 0.05;
  // Cell of the RoadPointCache raster (m); smaller cells mean fewer boundary candidates.
  double road_cache_cell_m = 0.5;
  // MapLite: cell of the precomputed road-edge distance raster (m, bilinear) and the most LiDAR
  // points scored per class (evenly strided subsample).
  double maplite_grid_m = 0.5;
  int maplite_max_points = 200;
  // Agreement (the health test): a detection counts as evidence when its similarity is at least
  // this (perception's clamped cosine: 0.35 keeps ≈ 70 % of such detections right at ≈ 40 %
  // recall under realistic vision-language features, docs/perception.md), and agrees with a pose when a landmark of
  // its query lies within this radius (m) of the detected point, seen from the pose ...
  double agreement_min_similarity = 0.35;
  double agreement_radius_m = 3.0;
  // ... plus this much per meter of the detection's range from the camera (0.05: 5 m at the 40 m
  // camera range). Perception's point is a LiDAR return on the object's near side: from a right
  // pose 1.3 m behind the truth it lay 3.2 m short of its landmark at 40 m, and five such frames
  // made an unconfirmed but right set LOST (demo seed 3). [0, 1].
  double agreement_radius_per_m = 0.05;
  // Negative information (beyond the paper): a landmark the map puts inside the camera's field of
  // view and within miss_range_m of the camera, whose query perception did not detect (no point
  // with similarity ≥ agreement_min_similarity anywhere in the frame), subtracts miss_penalty from
  // the particle's w. Algorithm 1 alone scores a pose that expects three landmarks nobody sees
  // like one that expects none (α = −0.5 makes an unconfirmed landmark add 0), so the road
  // geometry alone chose between a street and its look-alike. The penalty is the log-likelihood
  // ratio of a miss, −T·ln((1 − p_d)/(1 − p_fa)) ≈ 0.1·ln(0.999/0.50): a true landmark within 25 m
  // is detected (at agreement_min_similarity) on p_d ≈ 50 % of frames, an absent one on p_fa ≈ 0.1 %;
  // beyond 25 m the LiDAR's sparse far rings make a miss mean little.
  // w units (one confirmed landmark adds up to ≈ 0.1 at cosine ≈ 0.25); 0 disables. [0, 1]; [0, 500] m.
  double miss_penalty = 0.07;
  double miss_range_m = 25.0;
  // The landmark term as a likelihood that expects errors (beyond the paper; false: Algorithm 1's
  // Σ c·d). Under realistic vision-language features the frame's best point for a query is almost
  // never the object: of 112,611 matches within the camera range over 11 development drives, 558
  // lay within 4 m of an object of the query's kind, and below cosine 0.30 one in 400
  // (docs/perception.md). Σ c·d rewards every such match by its cosine (≈ 0.25), so noise
  // outweighed the few true detections and ALT-Pilot(L) tracked no better than dead reckoning.
  // Mixture: a match with cosine c is the landmark with probability π(c) = σ(slope·(c − center))
  // (a logistic fit of the measured precision: 0.76 at c ≥ 0.40, 0.57 at 0.35–0.40, 0.14 at
  // 0.30–0.35, 0.003 below), else clutter uniform over the camera's view (area A). Per visible
  // landmark, ln(1 − π + π·A·N(r; 0, σ²)), r the distance between the landmark seen from the
  // particle and the match, σ² = landmark_sigma_m² + (landmark_sigma_per_m · range)² (the map's
  // click error and the LiDAR point on the object's near side): a wrong match or a wrong map
  // entry costs at most ln(1 − π), a right one gains up to ln(A/(2πσ²)) ≈ 2.8 nats. In nats (not
  // divided by the temperature). center, slope: logistic of π; σ > 0 m, per_m ≥ 0.
  // π is at most match_max_probability: even a perfect match may be another object of the kind
  // (precision 0.76 at the highest cosines, and half the world's objects are not on a crowdsourced
  // map), so a match never costs a particle more than ln(1 − 0.5) for putting the landmark elsewhere.
  // (0, 1).
  bool mixture_landmarks = true;
  double match_max_probability = 0.5;
  double match_logit_center = 0.36;
  double match_logit_slope = 35.0;
  double landmark_sigma_m = 3.0;
  double landmark_sigma_per_m = 0.05;
  // Evidence counted once (beyond the paper): the filter runs every 0.2 m, and consecutive frames
  // see the same road and the same landmarks with the same map errors, so a frame's
  // log-likelihood is multiplied by min(1, displacement / evidence_length_m): a frame counts in
  // full only once the car has moved this far (m) since the previous update. 0 disables.
  // [0, 1000] m.
  double evidence_length_m = 2.0;
  // Ablation switches of ALT-Pilot's additions to Algorithm 1 (the "altpilot-noscale" and
  // "altpilot-noneg" methods set them): the particles' odometry-scale state (observes_scale), and
  // negative information (the miss penalty, and unexplained detections as evidence against the
  // pose in the innovation test).
  bool scale_state = true;
  // Which landmarks a particle has in view (K̃(p) and the miss term's expected set) judged at map
  // scale, the particle's odometry scale only placing them (beyond the paper; false: in the
  // particle's scaled frame, where a map landmark is 1/scale farther). Under realistic features
  // most landmarks in view are not detected, so each one in view costs a particle (the miss
  // term, and ln(1 − π) for a match elsewhere); judged in the scaled frame a particle with a low
  // scale saw fewer of them, and the set was pulled toward ever lower scales (the same Großer
  // Stern drive, with the ESDF capped, still fell to 0.73).
  bool scale_free_visibility = true;
  // The landmark terms place every particle's landmarks with the set's weight-averaged odometry
  // scale instead of the particle's own (beyond the paper; false: each its own). A landmark's
  // position within a frame is a poor measure of scale (perception's point lies on the object's
  // near side, meters short at 40 m; the map's click error is 3 m), yet with each particle's own
  // scale in the projection the frame's range errors selected particles by scale: from a known
  // start on a development drive (berlin-siegessaeule, seed 7) the set held a scale of 1.25 after
  // 18 m and ran ahead of the truth at a tight spread. With the shared scale, the scale is chosen by
  // what it really changes: where each particle has driven to. Off by default: better on the
  // development drives, no better on held-out ones (docs/localization.md, "The odometry scale").
  bool shared_sensor_scale = false;
  bool negative_information = true;
  // MapLite's evidence per frame as this many independent points: the log-likelihood summed over
  // the n scored points is multiplied by maplite_effective_points / n. The points of one scan
  // are far from independent (neighbouring returns see the same curb), so the untempered sum (0
  // here) is hundreds of nats per frame and collapses the posterior onto one frame's noise.
  // 0 = the untempered sum; else (0, 100000].
  double maplite_effective_points = 8.0;
  // Road evidence from both sides (beyond the paper; 0 = off): ALT-Pilot's yaw term asks only
  // whether the map's road points near the particle fall on the road perception sees, so a
  // particle whose map has no side street where the car passes one is not penalized, and the 32
  // nearest points reach ±16 m along a street. With a weight w > 0 the altpilot models add w × the
  // MapLite term (LiDAR ground points labelled road and not road, up to the scan's range, against
  // the OSM road surface: maplite_sigma_m, maplite_outlier, maplite_effective_points), multiplied
  // like every other term by the frame's evidence factor (evidence_length_m). [0, 100].
  double road_edge_weight = 0.0;
  // ... and how far (m) a labelled point may lie on the wrong side of the given road's edge at no
  // cost in that term. The map a car is given is wrong by meters even at "0 % noise": OSM traces sit
  // up to ~2 m beside the real road (smoothly, over ~100 m) and widths are guesses (±25 %). With
  // MapLite's own model (σ = 1 m from the edge) a right pose paid for those errors on every frame,
  // and on carla-town01/02 development drives (seed 7) the true pose scored below half the particles
  // of a global start in 60 % of its first 200 m. Beyond the tolerance what remains is what map
  // errors cannot explain: a road where the map has none (a side street), or none where it has one.
  // [0, 50].
  double road_edge_tolerance_m = 2.5;
};

// The localization methods, by name: "altpilot", "altpilot-l", "maplite", "deadreck", and the
// ablations of ALT-Pilot's additions "altpilot-noscale", "altpilot-noneg", "altpilot-plain"
// (plain low-variance resampling: no hypotheses, no tempering while unconfirmed — a filter
// setting the Localizer applies; the observation model is "altpilot").
const std::vector<std::string>& MethodNames();
// Whether the method's observation model matches landmarks (so it wants landmark queries).
bool MethodUsesLandmarks(const std::string& method);

absl::Status ValidateObservationOptions(const ObservationOptions& options);

// Registry by name. `map` is the map the car was given (road samples for the yaw term, the road
// network for MapLite); it must outlive the model.
absl::StatusOr<std::unique_ptr<ObservationModel>> MakeObservationModel(const std::string& name,
                                                                       const ObservationOptions& options,
                                                                       std::shared_ptr<const map::RoadMap> map);

}  // namespace altpilot::localization

#endif  // ALTPILOT_SERVICES_LOCALIZATION_OBSERVATION_MODEL_H_
