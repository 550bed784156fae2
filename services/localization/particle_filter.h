#ifndef ALTPILOT_SERVICES_LOCALIZATION_PARTICLE_FILTER_H_
#define ALTPILOT_SERVICES_LOCALIZATION_PARTICLE_FILTER_H_

#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "common/geo/se2.h"
#include "services/localization/localization_types.h"
#include "services/localization/motion_model.h"
#include "services/localization/observation_model.h"
#include "services/map/road_map.h"

// The SE(2) particle filter of docs/localization.md: Monte Carlo localization (Thrun et al., "Probabilistic
// Robotics", Table 8.2) with low-variance resampling (Table 4.4), optional KLD-sampling (Fox 2003)
// and augmented-MCL recovery (Table 8.3). All poses are in the map frame of `map`.
namespace altpilot::localization {

struct FilterOptions {
  int particles = 2000;                // N, particles after initialization; 1..1,000,000
  // Particles of a global initialization (0: N). Uniform over a whole town needs far more than
  // tracking does (a few within meters of the truth, in both directions of every road). With
  // global_particles_per_m > 0 the count is that many per meter of the map's road (MapStats::
  // road_km), at least N and at most global_particles. 0..1,000,000.
  int global_particles = 0;
  double global_particles_per_m = 0;  // [0, 1000]
  // How many particles a resampling keeps while a global start is unconfirmed (see Unconfirmed()):
  // true: as many as Fox's KLD bound asks for the set's spread (kld_bin_m, kld_bin_rad,
  // kld_epsilon, kld_z), between N and the global count, so the set shrinks only as fast as the
  // posterior concentrates; false: N at the first resampling. Returning to N at once starved the
  // right place: with 2,000 particles over carla-town02's 1.4 km (both directions) the truth
  // held 0.5 % of the mass after the first updates and none after 50 m, while with 20,000 it won
  // (dev drives, seed 7: converged in 5 of 18 global runs with N, 11 of 18 with 20,000).
  bool adaptive_global_count = false;
  double resample_ess_fraction = 0.5;  // resample when ESS < fraction·(current count); [0, 1]
  bool kld_sampling = false;           // adapt the count at resampling time (Fox 2003)
  int kld_min = 500, kld_max = 20000;  // bounds of the adaptive count
  double kld_bin_m = 1.0, kld_bin_rad = 0.2;  // KLD histogram bins (m, rad)
  double kld_epsilon = 0.05;           // ε, KL-divergence bound
  double kld_z = 2.33;                 // z_{1−δ} (2.33: 99 %)
  MotionOptions motion;
  double localized_variance_m2 = 10.0;    // LOCALIZED needs position variance (trace) below this (m²)
  double localized_heading_sd_rad = 0.3;  // ... and circular heading sd below this (rad)
  int lost_after_updates = 5;  // consecutive unlikely observation updates that make the state LOST
  // An observation update counts as unlikely when its weighted mean likelihood w_avg (Table 8.3)
  // is below this fraction of the long-run average w_slow: w_avg / w_slow < threshold. In (0, 1].
  double lost_likelihood_threshold = 0.01;
  // For models with an innovation test (ObservationModel::Agreement), an update is unlikely when
  // the agreement at the weighted mean is below this instead. [0, 1].
  double lost_agreement_threshold = 0.34;
  // Agreeing frames in a row (judged at a tight set) that confirm a pose after a global start or
  // LOST; LOCALIZED needs the confirmation. One was not enough: a look-alike corner of the demo
  // town confirmed a set 173 m off after relocalizing, and the car planned from there.
  int confirm_agreements = 3;
  // ... and those frames must have explained at least this many distinct landmarks (map positions
  // more than confirm_landmark_separation_m apart): three frames of one landmark are one piece of evidence, and
  // a town has look-alikes of any single landmark (a wrong pose 280–400 m off was confirmed by
  // three frames of one look-alike on the demo town, seed 4). ≥ 1.
  int confirm_landmarks = 2;
  double confirm_landmark_separation_m = 3.0;  // distinct: farther apart than this (m); > 0
  // ... or, for the same models, by the road geometry alone: a set that stays tight (the
  // LOCALIZED limits above) over confirm_tight_m of driving without the innovation test calling
  // it LOST is confirmed with no landmark explained. Under realistic vision-language features a
  // right pose explains about 1 in 60 confident detections, so the landmark route alone left a
  // global start LOCALIZING with the set within 1.5 m of the truth at 2–4 m² for 150 m (a
  // carla-town02 development drive, seed 7). A tight set is only as good as the sampling that found it: this route is open
  // after a global start only when the set covered the map at global_particles_per_m (the
  // global_particles cap did not bind), and after LOST only until poses from the whole map were
  // injected. 0 disables. [0, 100000] m. "Tight" here is judged on the heaviest hypothesis
  // (connected cells as in the mixture below) when it holds at least confirm_mode_mass of the
  // posterior: the mixture keeps look-alikes alive with their small masses, and 0.5 % of the
  // mass 200 m away makes the whole set's variance 200 m² (demo seed 1: the right pose held the
  // rest within 3 m for 100 m while the set's variance stayed above 200 m²). The update that
  // confirms this way keeps only that hypothesis. (0, 1].
  double confirm_tight_m = 0;
  double confirm_mode_mass = 0.99;
  // A detected object the map has no landmark of its kind for in view is evidence against the
  // pose only after this far (m) without any explained detection: a landmark missing from the map
  // must not make a localized car LOST, a kidnapped car must still find out.
  double unmapped_evidence_after_m = 60;
  // Hypotheses kept through resampling (beyond Thrun's MCL; the mixture tracking of Vermaak, Doucet
  // and Pérez, ICCV 2003). At each resampling the set is clustered (connected (x, y, θ) cells of
  // hypothesis_cell_m and 2π/hypothesis_heading_bins, so both headings of one street are two
  // hypotheses); each of the `hypotheses` heaviest clusters whose mass is at least
  // hypothesis_min_mass × the heaviest's gets hypothesis_min_share·N particles plus its share of
  // the rest, resampled within itself, and every cluster keeps its posterior mass in the weights;
  // from a global start until the first confirmation (not while LOST: see Unconfirmed()).
  // Plain resampling let a tight wrong mode starve the right one within a few frames of ambiguous
  // road geometry: after a global start the right pose had 99 % of the set at 6 m and none at
  // 14 m (demo seed 3), with no landmark in its view to tell. With one cluster above the mass
  // bound, and once a pose is confirmed (tracking), this is plain low-variance resampling: kept
  // alive after the confirmation, a look-alike 168 m off outgrew the right pose on road geometry
  // within 20 m (demo seed 6); the update that confirms a pose resamples plainly at once. Models
  // without an innovation test get the same mixture until their set has stayed tight for
  // confirm_agreements updates (see Unconfirmed()). With kld_sampling the set is resampled by KLD
  // instead. 0 disables; hypotheses·min_share ≤ 1.
  int hypotheses = 8;
  double hypothesis_min_share = 0.04;
  double hypothesis_min_mass = 1e-6;  // (0, 1]
  double hypothesis_cell_m = 5.0;     // > 0
  int hypothesis_heading_bins = 8;    // ≥ 3 (opposite headings must not be adjacent bins)
  // While no pose is confirmed after a global start, each update's log-likelihood is
  // multiplied by this (likelihood tempering). Consecutive frames overlap almost entirely (the
  // filter runs every 0.2 m, the BEV reaches 30 m ahead), so treating them as independent made
  // road geometry alone, with no landmark in view, collapse a uniform start onto a few look-alike
  // streets within 2 m of driving (demo seed 1). Tracking a confirmed pose is unaffected; every
  // model gets it after a global start (see Unconfirmed()). (0, 1].
  double unconfirmed_tempering = 0.3;
  // The odometry scale (MotionOptions::scale_sd) enters the state only with the confirmation of a
  // global start: until then every particle carries scale 1 with no walk, and the confirming
  // update draws each particle's scale from the prior, as InitializeAround does. Before a pose is
  // confirmed nothing observes the scale (it shows only as along-track drift against landmarks and
  // junctions the set has not yet locked onto), so carrying it was a fourth dimension for the same
  // particles to cover: at a prior sd of 0.1 the right place's particles spread ±10 m along the road
  // per 100 m driven, and on a straight road a slower particle survives longer at a wrong place
  // (it reaches that road's end later), so the set's mean scale fell to 0.85 in 250 m of a 0 %-noise
  // drive and the right place lost its mass (development drives, seed 7: 12 of 18 global starts
  // converged with the scale carried, 15 of 18 with it entering here; docs/localization.md). The
  // cost: on a map scaled by 20 % a set at scale 1 cannot track the right place and confirms at a
  // wrong one (5 of 9 development runs LOCALIZED while > 10 m off, 0 of 9 with the scale carried).
  // false: the scale is drawn at the global initialization and walks from the start.
  bool scale_after_confirmation = true;
  // The innovation test as a sequential probability-ratio test (CUSUM, Page 1954) over distinct
  // objects instead of frames (false: the older test, lost_after_updates frames in a row whose
  // agreement is below lost_agreement_threshold). Consecutive frames see the same objects, and a
  // vision-language model's mistakes persist (an object that looks like a bench does so in every
  // frame): five frames of one misread object made a right set LOST, and the recovery then went
  // to a look-alike place. Now each confident detection is an object in the map frame (seen from
  // the mean); an object counts once while it stays within innovation_memory_m of driving. The
  // log-odds S ≥ 0 that the set is wrong moves by the log-likelihood ratio of what the object
  // says: explained (a landmark of its kind where it was seen) S −= ln(precision / chance);
  // counted against the set S += ln((1 − chance) / (1 − precision)). precision: the fraction of
  // confident detections that a right pose explains; chance: the fraction a wrong pose explains
  // by coincidence. Measured on development drives under the simulator's realistic world (half
  // the objects mapped, click noise, vision-language features; poses < 3 m from the truth:
  // 1 of 61 detections explained; > 20 m: 0 of 1,178): 0.05 and 0.005, so a contradiction says
  // almost nothing (+0.046) and an explanation much (−2.3). With near-oracle features and a
  // perfect map (the oracle world) they are 0.9 and 0.05. LOST when S ≥ lost_log_odds (4.6: odds
  // of 100 to 1); S is capped at lost_log_odds + 2·ln(precision / chance), so two explained
  // objects end a LOST spell.
  // precision, chance in (0, 1) with chance < precision; lost_log_odds > 0; memory ≥ 0 m;
  // radius > 0 m.
  bool sequential_innovation = true;
  double innovation_precision = 0.05;
  double innovation_chance = 0.005;
  double lost_log_odds = 4.6;
  double innovation_memory_m = 30.0;
  double innovation_object_radius_m = 5.0;
  // Evidence counted once per object, not once per frame (landmark terms only). A match's error
  // has a part that persists while the car sees the same object (the map's click error for its
  // landmark; a wrong object of a similar look stays wrong) and a part new in every frame (where
  // perception's point falls on it). With the persistent share ρ of the error's variance, n frames
  // of one object carry the information of N(n) = n / (1 + (n − 1)ρ) independent ones (the
  // variance of a mean of equicorrelated errors), so the k-th frame of an object weighs its
  // landmark terms by N(k) − N(k − 1): 1 for the first, → 0 after (an object counts at most 1/ρ
  // times however long it stays in view). Objects are the frame's detections placed in the
  // odometry frame (no estimate needed: a global start's set has no single pose), the same object
  // within innovation_object_radius_m and innovation_memory_m of driving. The frame's
  // displacement factor (ObservationOptions::evidence_length_m) then applies to the road and miss
  // terms only. Before, a landmark in view over 30 m counted 15 times with one click error, and a
  // set whose along-track error a single misplaced landmark explained stayed tight on it.
  // ρ from the measured errors: landmark click σ 3 m (the map) against perception's per-frame
  // scatter of about 0.8 m (docs/localization.md): 9 / (9 + 0.64) ≈ 0.93. ρ in [0, 1].
  bool object_evidence = false;
  double object_correlation = 0.93;
  double alpha_slow = 0.001;  // α_slow of Table 8.3: w_slow += α_slow (w_avg − w_slow)
  double alpha_fast = 0.1;    // α_fast of Table 8.3 (0 < α_slow < α_fast ≤ 1)
  // While LOST, each update replaces max(recovery_fraction, 1 − w_fast/w_slow) of the set (at most
  // half) with poses from the global distribution, right after resampling. [0, 1].
  double recovery_fraction = 0.1;
  // Where the recovery's poses come from. A set that went LOST is most often near the truth and
  // merely spread or biased (a few wrong landmarks, a curb the map does not have); poses from the
  // whole map then won on look-alike places (ALT-Pilot's held-out APE ran into hundreds of meters
  // after LOST). So for the first recovery_global_after_m of driving while LOST the injected
  // poses are drawn around the current set: a random particle displaced by N(0, sd²) in x and y,
  // sd = recovery_local_sd_m + recovery_local_growth·(m driven while LOST), and heading
  // N(0, recovery_local_heading_sd_rad²); only after that from the global distribution (a car
  // that really was kidnapped far away). recovery_global_after_m = 0: global at once (plain
  // augmented MCL). [0, 100000] m; sd in (0, 10000] m; growth in [0, 10]; heading sd in [0, π].
  double recovery_global_after_m = 30.0;
  double recovery_local_sd_m = 5.0;
  double recovery_local_growth = 0.3;
  double recovery_local_heading_sd_rad = 0.2;
  int display_subsample = 200;  // particles in Estimate::subsample; ≥ 0
  uint64_t seed = 1;            // all randomness of the filter derives from it
};

// OK, or INVALID_ARGUMENT naming the first bad field and its allowed range.
absl::Status ValidateFilterOptions(const FilterOptions& options);

struct Estimate {
  geo::Pose2 mean;  // weighted mean; θ is the circular mean
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // (x, y, θ) with wrapped θ differences; m², rad²
  double ess = 0;                   // effective sample size after the last update (before resampling)
  double position_variance_m2 = 0;  // covariance(0,0) + covariance(1,1)
  double heading_sd_rad = 0;        // circular standard deviation of θ
  double odometry_scale = 1;        // weighted mean of the particles' map-per-odometry scale
  Eigen::Vector2d median_position = Eigen::Vector2d::Zero();  // component-wise weighted median (m)
  Health health = Health::kLocalizing;
  bool recovering = false;   // particles from the global distribution were injected in this update
  bool motion_only = false;  // no observation was used in this update
  // The model's agreement of this update's observation with the mean (ObservationModel::Agreement),
  // NaN when the frame held no such evidence or the model has no such test.
  double agreement = std::nan("");
  int particle_count = 0;
  std::vector<Particle> subsample;  // display_subsample particles by systematic sampling of the weights
  uint64_t updates = 0;             // Update calls since the last initialization
};

// A pose scored by the observation model next to the set (ParticleFilter::SetProbe): where, say,
// the true pose stands under the model in an evaluation, update by update.
struct ProbeScore {
  double log_likelihood = 0;       // the probe's, as the model gives it (before tempering)
  double best_log_likelihood = 0;  // the best particle's
  double percentile = 0;           // share of the particles the model scored below the probe, [0, 1]
};

// Not thread-safe: one session = one caller. Failed calls leave the filter unchanged.
class ParticleFilter {
 public:
  // INVALID_ARGUMENT for invalid options, a null model or a null map.
  static absl::StatusOr<std::unique_ptr<ParticleFilter>> Create(FilterOptions options,
                                                              std::unique_ptr<ObservationModel> model,
                                                              std::shared_ptr<const map::RoadMap> map);

  // N poses uniform on the road surface, headings along the road in both directions.
  // FAILED_PRECONDITION when the map yields no poses.
  absl::Status InitializeGlobal();
  // N poses ~ Gaussian(pose, covariance) (x, y in m, θ in rad). INVALID_ARGUMENT for a non-finite
  // pose or covariance, or a covariance that is not symmetric positive semidefinite.
  absl::Status InitializeAround(const geo::Pose2& pose, const Eigen::Matrix3d& covariance);

  // Motion update with the odometry increment (vehicle frame of the previous pose).
  // INVALID_ARGUMENT for NaN/Inf; FAILED_PRECONDITION before initialization.
  absl::Status Predict(const geo::Pose2& odometry_delta);

  // Observation update. Null `observation` (or a model that uses none): motion-only update, no
  // reweighting. Otherwise reweights by the model, tracks w_slow/w_fast, resamples when
  // ESS < fraction·N, injects global particles while LOST. FAILED_PRECONDITION before
  // initialization; the model's errors are passed on.
  absl::Status Update(const Observation* observation);

  // Every observation update from now on also scores `probe` (nullopt: stop), read by
  // last_probe() after the update (nullopt after a motion-only one). It changes nothing else.
  void SetProbe(std::optional<Particle> probe) { probe_ = probe; }
  const std::optional<ProbeScore>& last_probe() const { return last_probe_; }

  Estimate estimate() const;
  const std::vector<Particle>& particles() const { return particles_; }
  bool initialized() const { return initialized_; }

 private:
  ParticleFilter(FilterOptions options, std::unique_ptr<ObservationModel> model,
                 std::shared_ptr<const map::RoadMap> map);
  void ResetAfterInit();
  int ResampleCount();  // N, or the adaptive count of a global start (adaptive_global_count)
  // The heaviest hypothesis's particles, weights normalized within it; empty when it holds less
  // than confirm_mode_mass of the posterior.
  std::vector<Particle> HeaviestHypothesis() const;
  // A model with an innovation test whose pose is not yet confirmed after a global start: the
  // set's hypotheses are kept and the likelihood tempered. After LOST the recovery stays plain
  // augmented MCL: the heaviest hypothesis is then the wrong pose, and keeping it (and tempering
  // the injected poses' evidence) left a kidnapped car unrecovered for 270 m (localizer_test).
  // Models without the test get the same machinery after a global start; their pose counts as
  // confirmed once the set has stayed tight (localized_variance_m2) for confirm_agreements updates
  // in a row, since they have no landmark evidence to confirm it with.
  bool Unconfirmed() const { return !confirmed_ && global_start_; }
  void Resample();
  void NoteExplained(const std::vector<Eigen::Vector2d>& landmarks);  // into streak_landmarks_
  absl::Status Inject(double fraction);
  void InjectLocal(double fraction);  // around the current set (recovery_local_*)
  void UpdateHealth();
  // One frame's objects into the sequential test (FilterOptions::sequential_innovation).
  void SequentialTest(const AgreementResult& result);

  const FilterOptions options_;
  const std::unique_ptr<ObservationModel> model_;
  const std::shared_ptr<const map::RoadMap> map_;
  std::mt19937_64 rng_;
  std::vector<Particle> particles_;
  std::vector<double> log_likelihood_;  // scratch of Update
  bool initialized_ = false;
  uint64_t updates_ = 0;
  uint64_t injections_ = 0;
  int global_count_ = 0;  // particles of the last global initialization
  bool tight_confirmable_ = false;  // confirm_tight_m may confirm (see there)
  double tight_since_m_ = -1;       // driven_m_ when the set last became tight (-1: not tight)
  double ess_ = 0;
  bool have_averages_ = false;
  double log_w_slow_ = 0, log_w_fast_ = 0;  // Table 8.3's averages, in log form
  int unlikely_streak_ = 0;
  Health health_ = Health::kLocalizing;
  bool recovering_ = false, motion_only_ = false;
  double agreement_ = std::nan("");
  bool confirmed_ = false;  // agreeing evidence since the last global start or LOST
  bool global_start_ = false;  // since InitializeGlobal, until the first confirmation
  int agreeing_streak_ = 0;
  std::vector<Eigen::Vector2d> streak_landmarks_;  // distinct landmarks the agreeing streak explained
  double since_explained_m_ = 0;  // driven since a detection was last explained
  double lost_m_ = 0;             // driven while LOST (0 otherwise)
  bool lost_ = false;             // the innovation test's verdict
  double lost_log_odds_ = 0;      // S of the sequential test
  double driven_m_ = 0;           // since initialization
  struct SeenObject {
    Eigen::Vector2d position;
    double driven_m;
  };
  std::vector<SeenObject> seen_objects_;  // counted by the sequential test within its memory
  // object_evidence: the odometry's own pose (the deltas composed since initialization) and the
  // objects seen in that frame, with the frames each was seen in.
  geo::Pose2 odometry_pose_;
  struct EvidenceObject {
    Eigen::Vector2d position;  // odometry frame
    int frames;
    double driven_m;
  };
  std::vector<EvidenceObject> evidence_objects_;
  // Sets each landmark observation's evidence_weight from the objects; the weighted copy's owner.
  const Observation* WeighByObject(const Observation& observation, Observation* weighted);
  std::optional<Particle> probe_;
  std::optional<ProbeScore> last_probe_;
};

}  // namespace altpilot::localization

#endif  // ALTPILOT_SERVICES_LOCALIZATION_PARTICLE_FILTER_H_
