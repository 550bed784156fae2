#ifndef ALTPILOT_SERVICES_LOCALIZATION_PARTICLE_FILTER_H_
#define ALTPILOT_SERVICES_LOCALIZATION_PARTICLE_FILTER_H_

#include <cmath>
#include <cstdint>
#include <memory>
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

// The SE(2) particle filter of DESIGN.md §4: Monte Carlo localization (Thrun et al., "Probabilistic
// Robotics", Table 8.2) with low-variance resampling (Table 4.4), optional KLD-sampling (Fox 2003)
// and augmented-MCL recovery (Table 8.3). All poses are in the map frame of `map`.
namespace altpilot::localization {

struct FilterOptions {
  int particles = 2000;                // N, particles after initialization; 1..1,000,000
  // Particles of a global initialization (0: N). Uniform over a whole town needs far more than
  // tracking does (a few within meters of the truth, in both directions of every road); the first
  // resampling returns the set to N (or to KLD's count), keeping the best of them. 0..1,000,000.
  int global_particles = 0;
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
  // A detected object the map has no landmark of its kind for in view is evidence against the
  // pose only after this far (m) without any explained detection: a landmark missing from the map
  // must not make a localized car LOST, a kidnapped car must still find out.
  double unmapped_evidence_after_m = 60;
  double alpha_slow = 0.001;  // α_slow of Table 8.3: w_slow += α_slow (w_avg − w_slow)
  double alpha_fast = 0.1;    // α_fast of Table 8.3 (0 < α_slow < α_fast ≤ 1)
  // While LOST, each update replaces max(recovery_fraction, 1 − w_fast/w_slow) of the set (at most
  // half) with poses from the global distribution, right after resampling. [0, 1].
  double recovery_fraction = 0.1;
  int display_subsample = 200;  // particles in Estimate::subsample; ≥ 0
  uint64_t seed = 1;            // all randomness of the filter derives from it
};

// OK, or INVALID_ARGUMENT naming the first bad field and its allowed range.
absl::Status ValidateFilterOptions(const FilterOptions& options);

// LOCALIZED: the set is tight (position variance and heading spread below the options' limits)
// and, for models with an innovation test, agreeing evidence has been seen since the last global
// start or LOST. LOST: lost_after_updates unlikely updates in a row. LOCALIZING otherwise.
enum class Health { kLocalizing, kLocalized, kLost };
const char* HealthName(Health health);  // "LOCALIZING", "LOCALIZED", "LOST"

struct Estimate {
  geo::Pose2 mean;  // weighted mean; θ is the circular mean
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // (x, y, θ) with wrapped θ differences; m², rad²
  double ess = 0;                   // effective sample size after the last update (before resampling)
  double position_variance_m2 = 0;  // covariance(0,0) + covariance(1,1)
  double heading_sd_rad = 0;        // circular standard deviation of θ
  double odometry_scale = 1;        // weighted mean of the particles' map-per-odometry scale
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

  Estimate estimate() const;
  const std::vector<Particle>& particles() const { return particles_; }
  bool initialized() const { return initialized_; }

 private:
  ParticleFilter(FilterOptions options, std::unique_ptr<ObservationModel> model,
                 std::shared_ptr<const map::RoadMap> map);
  void ResetAfterInit();
  void Resample();
  absl::Status Inject(double fraction);
  void UpdateHealth();

  const FilterOptions options_;
  const std::unique_ptr<ObservationModel> model_;
  const std::shared_ptr<const map::RoadMap> map_;
  std::mt19937_64 rng_;
  std::vector<Particle> particles_;
  std::vector<double> log_likelihood_;  // scratch of Update
  bool initialized_ = false;
  uint64_t updates_ = 0;
  uint64_t injections_ = 0;
  double ess_ = 0;
  bool have_averages_ = false;
  double log_w_slow_ = 0, log_w_fast_ = 0;  // Table 8.3's averages, in log form
  int unlikely_streak_ = 0;
  Health health_ = Health::kLocalizing;
  bool recovering_ = false, motion_only_ = false;
  double agreement_ = std::nan("");
  bool confirmed_ = false;  // agreeing evidence since the last global start or LOST
  int agreeing_streak_ = 0;
  double since_explained_m_ = 0;  // driven since a detection was last explained
};

}  // namespace altpilot::localization

#endif  // ALTPILOT_SERVICES_LOCALIZATION_PARTICLE_FILTER_H_
