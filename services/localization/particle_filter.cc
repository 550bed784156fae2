#include "services/localization/particle_filter.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include <Eigen/Eigenvalues>

#include "absl/strings/str_cat.h"
#include "common/random.h"
#include "services/localization/internal/filter_clusters.h"
#include "services/localization/internal/filter_estimate.h"
#include "services/localization/internal/filter_resampling.h"

namespace altpilot::localization {
namespace {

constexpr int kMaxParticles = 1000000;
constexpr double kMaxInjectedFraction = 0.5;

absl::Status OutOfRange(const char* field, double value, const char* range) {
  return absl::InvalidArgumentError(absl::StrCat("filter.", field, " = ", value, ": must be ", range));
}

// log(exp(a) + exp(b)) without overflow.
double LogAddExp(double a, double b) {
  const double m = std::max(a, b);
  if (!std::isfinite(m)) return m;
  return m + std::log(std::exp(a - m) + std::exp(b - m));
}

// log((1 − α)·exp(log_avg) + α·exp(log_value)): one step of Table 8.3's exponential averages.
double LogBlend(double log_avg, double log_value, double alpha) {
  return LogAddExp(std::log1p(-alpha) + log_avg, std::log(alpha) + log_value);
}

}  // namespace

absl::Status ValidateFilterOptions(const FilterOptions& o) {
  if (o.particles <= 0 || o.particles > kMaxParticles) return OutOfRange("particles", o.particles, "in [1, 1000000]");
  if (o.global_particles < 0 || o.global_particles > kMaxParticles) {
    return OutOfRange("global_particles", o.global_particles, "in [0, 1000000]");
  }
  if (!(o.global_particles_per_m >= 0 && o.global_particles_per_m <= 1000)) {
    return OutOfRange("global_particles_per_m", o.global_particles_per_m, "in [0, 1000]");
  }
  if (!(o.resample_ess_fraction >= 0 && o.resample_ess_fraction <= 1)) {
    return OutOfRange("resample_ess_fraction", o.resample_ess_fraction, "in [0, 1]");
  }
  if (o.kld_sampling || o.adaptive_global_count) {
    if (o.kld_min < 1 || o.kld_min > kMaxParticles) return OutOfRange("kld_min", o.kld_min, "in [1, 1000000]");
    if (o.kld_max < o.kld_min || o.kld_max > kMaxParticles) {
      return OutOfRange("kld_max", o.kld_max, "in [kld_min, 1000000]");
    }
    if (!(o.kld_bin_m > 0) || !std::isfinite(o.kld_bin_m)) return OutOfRange("kld_bin_m", o.kld_bin_m, "> 0");
    if (!(o.kld_bin_rad > 0) || !std::isfinite(o.kld_bin_rad)) return OutOfRange("kld_bin_rad", o.kld_bin_rad, "> 0");
    if (!(o.kld_epsilon > 0 && o.kld_epsilon < 1)) return OutOfRange("kld_epsilon", o.kld_epsilon, "in (0, 1)");
    if (!(o.kld_z > 0) || !std::isfinite(o.kld_z)) return OutOfRange("kld_z", o.kld_z, "> 0");
  }
  if (absl::Status s = ValidateMotionOptions(o.motion); !s.ok()) return s;
  if (!(o.localized_variance_m2 > 0) || !std::isfinite(o.localized_variance_m2)) {
    return OutOfRange("localized_variance_m2", o.localized_variance_m2, "> 0");
  }
  if (!(o.localized_heading_sd_rad > 0) || !std::isfinite(o.localized_heading_sd_rad)) {
    return OutOfRange("localized_heading_sd_rad", o.localized_heading_sd_rad, "> 0");
  }
  if (o.lost_after_updates < 1) return OutOfRange("lost_after_updates", o.lost_after_updates, ">= 1");
  if (o.confirm_agreements < 1) return OutOfRange("confirm_agreements", o.confirm_agreements, ">= 1");
  if (!(o.confirm_tight_m >= 0 && o.confirm_tight_m <= 100000)) {
    return OutOfRange("confirm_tight_m", o.confirm_tight_m, "in [0, 100000] m");
  }
  if (!(o.confirm_mode_mass > 0 && o.confirm_mode_mass <= 1)) {
    return OutOfRange("confirm_mode_mass", o.confirm_mode_mass, "in (0, 1]");
  }
  if (o.confirm_landmarks < 1) return OutOfRange("confirm_landmarks", o.confirm_landmarks, ">= 1");
  if (!(o.confirm_landmark_separation_m > 0) || !std::isfinite(o.confirm_landmark_separation_m)) {
    return OutOfRange("confirm_landmark_separation_m", o.confirm_landmark_separation_m, "> 0");
  }
  if (!(o.unconfirmed_tempering > 0 && o.unconfirmed_tempering <= 1)) {
    return OutOfRange("unconfirmed_tempering", o.unconfirmed_tempering, "in (0, 1]");
  }
  if (o.hypotheses < 0 || o.hypotheses > 1000) return OutOfRange("hypotheses", o.hypotheses, "in [0, 1000]");
  if (!(o.hypothesis_min_share >= 0 && o.hypothesis_min_share * o.hypotheses <= 1)) {
    return OutOfRange("hypothesis_min_share", o.hypothesis_min_share, "in [0, 1 / hypotheses]");
  }
  if (!(o.hypothesis_min_mass > 0 && o.hypothesis_min_mass <= 1)) {
    return OutOfRange("hypothesis_min_mass", o.hypothesis_min_mass, "in (0, 1]");
  }
  if (!(o.hypothesis_cell_m > 0) || !std::isfinite(o.hypothesis_cell_m)) {
    return OutOfRange("hypothesis_cell_m", o.hypothesis_cell_m, "> 0");
  }
  if (o.hypothesis_heading_bins < 3 || o.hypothesis_heading_bins > 360) {
    return OutOfRange("hypothesis_heading_bins", o.hypothesis_heading_bins, "in [3, 360]");
  }
  if (!(o.unmapped_evidence_after_m >= 0)) return OutOfRange("unmapped_evidence_after_m", o.unmapped_evidence_after_m, ">= 0");
  if (!(o.lost_agreement_threshold >= 0 && o.lost_agreement_threshold <= 1)) {
    return OutOfRange("lost_agreement_threshold", o.lost_agreement_threshold, "in [0, 1]");
  }
  if (!(o.lost_likelihood_threshold > 0 && o.lost_likelihood_threshold <= 1)) {
    return OutOfRange("lost_likelihood_threshold", o.lost_likelihood_threshold, "in (0, 1]");
  }
  if (!(o.alpha_slow > 0 && o.alpha_slow < o.alpha_fast && o.alpha_fast <= 1)) {
    return OutOfRange("alpha_slow", o.alpha_slow, "in (0, alpha_fast) with alpha_fast <= 1");
  }
  if (!(o.recovery_fraction >= 0 && o.recovery_fraction <= 1)) {
    return OutOfRange("recovery_fraction", o.recovery_fraction, "in [0, 1]");
  }
  if (o.sequential_innovation) {
    if (!(o.innovation_chance > 0 && o.innovation_chance < o.innovation_precision && o.innovation_precision < 1)) {
      return OutOfRange("innovation_chance", o.innovation_chance, "in (0, innovation_precision), precision < 1");
    }
    if (!(o.lost_log_odds > 0 && o.lost_log_odds <= 1000)) return OutOfRange("lost_log_odds", o.lost_log_odds, "in (0, 1000]");
  }
  if (!(o.object_correlation >= 0 && o.object_correlation <= 1)) {
    return OutOfRange("object_correlation", o.object_correlation, "in [0, 1]");
  }
  if (o.sequential_innovation || o.object_evidence) {  // both count objects
    if (!(o.innovation_memory_m >= 0 && o.innovation_memory_m <= 100000)) {
      return OutOfRange("innovation_memory_m", o.innovation_memory_m, "in [0, 100000] m");
    }
    if (!(o.innovation_object_radius_m > 0 && o.innovation_object_radius_m <= 1000)) {
      return OutOfRange("innovation_object_radius_m", o.innovation_object_radius_m, "in (0, 1000] m");
    }
  }
  if (!(o.recovery_global_after_m >= 0 && o.recovery_global_after_m <= 100000)) {
    return OutOfRange("recovery_global_after_m", o.recovery_global_after_m, "in [0, 100000] m");
  }
  if (!(o.recovery_local_sd_m > 0 && o.recovery_local_sd_m <= 10000)) {
    return OutOfRange("recovery_local_sd_m", o.recovery_local_sd_m, "in (0, 10000] m");
  }
  if (!(o.recovery_local_growth >= 0 && o.recovery_local_growth <= 10)) {
    return OutOfRange("recovery_local_growth", o.recovery_local_growth, "in [0, 10]");
  }
  if (!(o.recovery_local_heading_sd_rad >= 0 && o.recovery_local_heading_sd_rad <= M_PI)) {
    return OutOfRange("recovery_local_heading_sd_rad", o.recovery_local_heading_sd_rad, "in [0, pi]");
  }
  if (o.display_subsample < 0) return OutOfRange("display_subsample", o.display_subsample, ">= 0");
  return absl::OkStatus();
}

const char* HealthName(Health health) {
  switch (health) {
    case Health::kLocalizing: return "LOCALIZING";
    case Health::kLocalized: return "LOCALIZED";
    case Health::kLost: return "LOST";
  }
  return "UNKNOWN";
}

absl::StatusOr<std::unique_ptr<ParticleFilter>> ParticleFilter::Create(FilterOptions options,
                                                                      std::unique_ptr<ObservationModel> model,
                                                                      std::shared_ptr<const map::RoadMap> map) {
  if (absl::Status s = ValidateFilterOptions(options); !s.ok()) return s;
  if (model == nullptr) return absl::InvalidArgumentError("particle filter: observation model is null");
  if (map == nullptr) return absl::InvalidArgumentError("particle filter: map is null");
  if (!model->observes_scale()) {
    // Nothing in such a model's evidence selects a scale: spreading it would only blur the set
    // along the road (MapLite's APE on carla-town01 went from 1.5 to 46 m with it).
    options.motion.scale_sd = 0;
    options.motion.scale_walk_sd = 0;
  }
  return std::unique_ptr<ParticleFilter>(new ParticleFilter(std::move(options), std::move(model), std::move(map)));
}

ParticleFilter::ParticleFilter(FilterOptions options, std::unique_ptr<ObservationModel> model,
                               std::shared_ptr<const map::RoadMap> map)
    : options_(std::move(options)), model_(std::move(model)), map_(std::move(map)),
      rng_(random::SplitMix64(options_.seed)) {}

void ParticleFilter::ResetAfterInit() {
  since_explained_m_ = 0;
  lost_m_ = 0;
  for (Particle& p : particles_) p.weight = 1.0 / particles_.size();
  initialized_ = true;
  updates_ = 0;
  ess_ = static_cast<double>(particles_.size());
  have_averages_ = false;
  unlikely_streak_ = 0;
  lost_ = false;
  lost_log_odds_ = 0;
  driven_m_ = 0;
  seen_objects_.clear();
  odometry_pose_ = geo::Pose2();
  evidence_objects_.clear();
  recovering_ = motion_only_ = false;
  confirmed_ = true;  // InitializeAround: the caller's pose is the confirmation; Global clears it
  tight_confirmable_ = false;
  tight_since_m_ = -1;
  global_start_ = false;
  UpdateHealth();
}

absl::Status ParticleFilter::InitializeGlobal() {
  int count = options_.global_particles > 0 ? options_.global_particles : options_.particles;
  bool covered = true;  // the map sampled at global_particles_per_m (the cap did not bind)
  if (options_.global_particles_per_m > 0) {
    const double per_road = std::round(options_.global_particles_per_m * map_->stats().road_km * 1000.0);
    count = static_cast<int>(std::clamp<double>(per_road, options_.particles, std::max(count, options_.particles)));
    covered = count >= per_road;
  }
  global_count_ = count;
  const std::vector<geo::Pose2> poses =
      map_->SamplePoses(count, random::SplitMix64(options_.seed ^ 0x676c6f62616cULL), true);
  if (poses.empty()) return absl::FailedPreconditionError("particle filter: the map has no road surface to sample");
  particles_.clear();
  particles_.reserve(poses.size());
  for (const geo::Pose2& p : poses) {
    const double scale = options_.scale_after_confirmation ? 1.0 : SampleScale(options_.motion, rng_);
    particles_.push_back({p.x(), p.y(), p.theta(), 0.0, scale});
  }
  ResetAfterInit();
  confirmed_ = false;  // nothing is known yet
  global_start_ = true;
  tight_confirmable_ = covered;
  agreeing_streak_ = 0;
  streak_landmarks_.clear();
  UpdateHealth();
  return absl::OkStatus();
}

absl::Status ParticleFilter::InitializeAround(const geo::Pose2& pose, const Eigen::Matrix3d& covariance) {
  if (!pose.IsFinite()) return absl::InvalidArgumentError("InitializeAround: pose is not finite");
  if (!covariance.allFinite()) return absl::InvalidArgumentError("InitializeAround: covariance is not finite");
  const double scale = std::max(1.0, covariance.cwiseAbs().maxCoeff());
  if ((covariance - covariance.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) {
    return absl::InvalidArgumentError("InitializeAround: covariance is not symmetric");
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(covariance);
  if (eig.eigenvalues().minCoeff() < -1e-9 * scale) {
    return absl::InvalidArgumentError(
        absl::StrCat("InitializeAround: covariance is not positive semidefinite (eigenvalue ",
                     eig.eigenvalues().minCoeff(), ")"));
  }
  const Eigen::Matrix3d a = eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
  particles_.assign(options_.particles, Particle{});
  for (Particle& p : particles_) {
    const auto [z0, z1] = random::StandardNormalPair(rng_);
    const auto [z2, z3] = random::StandardNormalPair(rng_);
    const Eigen::Vector3d d = a * Eigen::Vector3d(z0, z1, z2);
    p = {pose.x() + d.x(), pose.y() + d.y(), geo::WrapAngle(pose.theta() + d.z()), 0.0,
         1.0 + options_.motion.scale_sd * std::clamp(z3, -3.0, 3.0)};
  }
  ResetAfterInit();
  return absl::OkStatus();
}

absl::Status ParticleFilter::Predict(const geo::Pose2& odometry_delta) {
  if (!odometry_delta.IsFinite()) return absl::InvalidArgumentError("Predict: odometry delta is NaN or infinite");
  if (!initialized_) return absl::FailedPreconditionError("Predict: the filter is not initialized");
  since_explained_m_ += odometry_delta.translation().norm();
  if (health_ == Health::kLost) lost_m_ += odometry_delta.translation().norm();
  driven_m_ += odometry_delta.translation().norm();
  odometry_pose_ = odometry_pose_ * odometry_delta;
  const bool scale_frozen = options_.scale_after_confirmation && Unconfirmed();
  for (Particle& p : particles_) {
    const geo::Pose2 q =
        SampleMotion(p.pose(), odometry_delta, options_.motion, rng_, scale_frozen ? nullptr : &p.scale);
    p.x = q.x(), p.y = q.y(), p.theta = q.theta();
  }
  return absl::OkStatus();
}

absl::Status ParticleFilter::Update(const Observation* observation) {
  if (!initialized_) return absl::FailedPreconditionError("Update: the filter is not initialized");
  recovering_ = false;
  agreement_ = std::nan("");
  last_probe_.reset();
  motion_only_ = observation == nullptr || !model_->uses_observations();
  if (motion_only_) {
    ++updates_;
    ess_ = internal::EffectiveSampleSize(particles_);
    UpdateHealth();
    return absl::OkStatus();
  }
  Observation weighted;
  if (options_.object_evidence) observation = WeighByObject(*observation, &weighted);
  log_likelihood_.clear();
  if (absl::Status s = model_->LogWeights(particles_, *observation, &log_likelihood_); !s.ok()) return s;
  if (log_likelihood_.size() != particles_.size()) {
    return absl::InternalError(absl::StrCat("observation model ", model_->name(), " returned ",
                                            log_likelihood_.size(), " weights for ", particles_.size(), " particles"));
  }
  for (double lw : log_likelihood_) {
    if (std::isnan(lw) || lw == std::numeric_limits<double>::infinity()) {
      return absl::InternalError(absl::StrCat("observation model ", model_->name(), " returned a NaN or +inf weight"));
    }
  }
  if (probe_.has_value() && !log_likelihood_.empty()) {
    std::vector<double> probe_ll;
    if (model_->LogWeights({*probe_}, *observation, &probe_ll).ok() && probe_ll.size() == 1) {
      ProbeScore score;
      score.log_likelihood = probe_ll[0];
      score.best_log_likelihood = *std::max_element(log_likelihood_.begin(), log_likelihood_.end());
      const auto below = std::count_if(log_likelihood_.begin(), log_likelihood_.end(),
                                       [&](double lw) { return lw < probe_ll[0]; });
      score.percentile = static_cast<double>(below) / static_cast<double>(log_likelihood_.size());
      last_probe_ = score;
    }
  }
  if (Unconfirmed() && options_.unconfirmed_tempering != 1.0) {
    for (double& lw : log_likelihood_) lw *= options_.unconfirmed_tempering;
  }
  ++updates_;
  const bool was_unconfirmed = Unconfirmed();
  // Table 8.3: w_avg is the weighted mean likelihood; compared against w_slow before it moves.
  const double log_avg = internal::ReweightLogSumExp(log_likelihood_, &particles_);
  bool unlikely = false;
  bool have_evidence = true;
  if (!have_averages_) {
    if (std::isfinite(log_avg)) {
      log_w_slow_ = log_w_fast_ = log_avg;
      have_averages_ = true;
    } else {
      unlikely = true;
    }
  } else {
    unlikely = !(log_avg - log_w_slow_ >= std::log(options_.lost_likelihood_threshold));
    log_w_slow_ = LogBlend(log_w_slow_, log_avg, options_.alpha_slow);
    log_w_fast_ = LogBlend(log_w_fast_, log_avg, options_.alpha_fast);
  }
  // A model with an innovation test overrides the likelihood test: judged at the weighted mean, and
  // only once the filter claims a pose: LOCALIZED, LOST and recovering, or a set that has collapsed
  // to one place (tight) but is not yet confirmed. The mean of a multi-modal set is no claim, so
  // nothing is judged then; a tight set that the landmarks keep contradicting is a wrong mode (a
  // global start locked onto a look-alike street) and must go LOST to be recovered.
  if (std::isfinite(log_avg)) {
    const internal::Moments m = internal::ComputeMoments(particles_);
    const Particle mean{m.mean.x(), m.mean.y(), m.mean.theta(), 1.0, m.scale};
    const bool count_unmapped = since_explained_m_ > options_.unmapped_evidence_after_m;
    const std::optional<AgreementResult> result = model_->Agreement(mean, *observation, count_unmapped);
    const std::optional<double> agreement =
        result.has_value() ? std::optional<double>(result->fraction) : std::nullopt;
    if (agreement.has_value() && *agreement > 0) since_explained_m_ = 0;
    agreement_ = agreement.value_or(std::nan(""));
    if (agreement.has_value() || model_->judges_by_agreement()) {
      unlikely = false;
      const bool tight = m.position_variance_m2 < options_.localized_variance_m2;
      have_evidence = agreement.has_value() && (health_ != Health::kLocalizing || tight);
      if (have_evidence) unlikely = *agreement < options_.lost_agreement_threshold;
      if (have_evidence && options_.sequential_innovation && model_->judges_by_agreement()) SequentialTest(*result);
      // A tight set is not yet a claim: it must also have been confirmed by agreeing evidence,
      // judged at a tight set, on confirm_agreements frames in a row since the last global start
      // or LOST (a featureless road collapses a set anywhere, and one look-alike landmark agrees).
      if (have_evidence) {
        if (*agreement >= options_.lost_agreement_threshold) {
          ++agreeing_streak_;
          NoteExplained(result->explained);
        } else {
          agreeing_streak_ = 0;
          streak_landmarks_.clear();
        }
        if (agreeing_streak_ >= options_.confirm_agreements &&
            static_cast<int>(streak_landmarks_.size()) >= options_.confirm_landmarks) {
          confirmed_ = true;
        }
      }
    }
  }
  if (!model_->judges_by_agreement() && std::isfinite(log_avg) && !confirmed_) {
    const bool tight = internal::ComputeMoments(particles_).position_variance_m2 < options_.localized_variance_m2;
    agreeing_streak_ = tight ? agreeing_streak_ + 1 : 0;
    if (agreeing_streak_ >= options_.confirm_agreements) confirmed_ = true;
  }
  const bool sequential = options_.sequential_innovation && model_->judges_by_agreement();
  if (!have_evidence) {
    // Neither evidence of being lost nor of being right: the streak stands.
  } else {
    unlikely_streak_ = unlikely ? unlikely_streak_ + 1 : 0;
  }
  lost_ = sequential ? lost_log_odds_ >= options_.lost_log_odds : unlikely_streak_ >= options_.lost_after_updates;
  const bool lost = lost_;
  std::vector<Particle> confirmed_mode;  // the hypothesis a tight-mode confirmation keeps
  if (model_->judges_by_agreement() && !confirmed_ && !lost && tight_confirmable_ && options_.confirm_tight_m > 0 &&
      std::isfinite(log_avg)) {
    std::vector<Particle> mode = HeaviestHypothesis();
    const internal::Moments m = internal::ComputeMoments(mode);
    const bool tight = !mode.empty() && m.position_variance_m2 < options_.localized_variance_m2 &&
                       m.heading_sd_rad < options_.localized_heading_sd_rad;
    if (!tight) {
      tight_since_m_ = -1;
    } else if (tight_since_m_ < 0) {
      tight_since_m_ = driven_m_;
    }
    if (tight && driven_m_ - tight_since_m_ >= options_.confirm_tight_m) {
      confirmed_ = true;
      confirmed_mode = std::move(mode);
    }
  }
  // A pose just confirmed: commit to it. The other hypotheses the mixture kept hold only their
  // small masses but many particles, so ESS would not trigger a resampling that drops them, and
  // road geometry alone then grew one 168 m off past the confirmed pose (demo seed 6).
  const bool commit = was_unconfirmed && confirmed_;
  if (confirmed_) global_start_ = false;

  if (commit && !confirmed_mode.empty()) particles_ = std::move(confirmed_mode);  // resampled to N below
  ess_ = internal::EffectiveSampleSize(particles_);
  if (lost || commit || ess_ < options_.resample_ess_fraction * static_cast<double>(particles_.size())) Resample();
  if (commit && options_.scale_after_confirmation) {
    for (Particle& p : particles_) p.scale = SampleScale(options_.motion, rng_);  // the scale enters the state
  }
  if (lost && model_->supports_relocalization()) {
    const double thrun = have_averages_ ? 1.0 - std::exp(log_w_fast_ - log_w_slow_) : 1.0;
    const double fraction = std::min(kMaxInjectedFraction, std::max(options_.recovery_fraction, thrun));
    if (lost_m_ >= options_.recovery_global_after_m) {
      if (absl::Status s = Inject(fraction); !s.ok()) return s;
    } else {
      InjectLocal(fraction);
    }
  }
  UpdateHealth();
  return absl::OkStatus();
}

const Observation* ParticleFilter::WeighByObject(const Observation& observation, Observation* weighted) {
  evidence_objects_.erase(std::remove_if(evidence_objects_.begin(), evidence_objects_.end(),
                                         [&](const EvidenceObject& o) {
                                           return driven_m_ - o.driven_m > options_.innovation_memory_m;
                                         }),
                          evidence_objects_.end());
  const double rho = options_.object_correlation;
  const auto information = [rho](int n) { return n <= 0 ? 0.0 : n / (1.0 + (n - 1) * rho); };
  // Per detection: the weight of its frame of the object it sees. Objects seen by several
  // detections of this frame (two queries on one point) count the frame once.
  std::vector<double> weight(observation.detections.size(), 1.0);
  std::vector<int> counted;
  for (size_t d = 0; d < observation.detections.size(); ++d) {
    const Detection& det = observation.detections[d];
    if (!det.found || !det.point.allFinite()) continue;
    const Eigen::Vector2d at = odometry_pose_ * det.point.cast<double>();
    int best = -1;
    double best_d = options_.innovation_object_radius_m;
    for (size_t k = 0; k < evidence_objects_.size(); ++k) {
      const double dist = (evidence_objects_[k].position - at).norm();
      if (dist <= best_d) best = static_cast<int>(k), best_d = dist;
    }
    if (best < 0) {
      evidence_objects_.push_back({at, 0, driven_m_});
      best = static_cast<int>(evidence_objects_.size()) - 1;
    }
    EvidenceObject& o = evidence_objects_[best];
    const bool first_this_frame = std::find(counted.begin(), counted.end(), best) == counted.end();
    const int before = first_this_frame ? o.frames : o.frames - 1;
    weight[d] = information(before + 1) - information(before);
    if (first_this_frame) {
      ++o.frames;
      counted.push_back(best);
    }
    o.position = at;  // it is where it was last seen (the odometry drifts slowly)
    o.driven_m = driven_m_;
  }
  *weighted = observation;
  weighted->weighted_by_object = true;
  for (LandmarkObservation& l : weighted->landmarks) {
    if (l.detection >= 0 && l.detection < static_cast<int>(weight.size())) l.evidence_weight = weight[l.detection];
  }
  return weighted;
}

void ParticleFilter::NoteExplained(const std::vector<Eigen::Vector2d>& landmarks) {
  for (const Eigen::Vector2d& k : landmarks) {
    const bool known = std::any_of(streak_landmarks_.begin(), streak_landmarks_.end(), [&](const Eigen::Vector2d& s) {
      return (s - k).norm() <= options_.confirm_landmark_separation_m;
    });
    if (!known) streak_landmarks_.push_back(k);
  }
}

std::vector<Particle> ParticleFilter::HeaviestHypothesis() const {
  const std::vector<internal::Cluster> clusters =
      internal::ClusterParticles(particles_, {options_.hypothesis_cell_m, options_.hypothesis_heading_bins});
  std::vector<Particle> mode;
  if (clusters.empty() || !(clusters[0].mass >= options_.confirm_mode_mass)) return mode;
  mode.reserve(clusters[0].members.size());
  for (int i : clusters[0].members) {
    mode.push_back(particles_[i]);
    mode.back().weight /= clusters[0].mass;
  }
  return mode;
}

int ParticleFilter::ResampleCount() {
  if (!(options_.adaptive_global_count && Unconfirmed())) return options_.particles;
  internal::KldOptions k;
  k.min_count = options_.particles, k.max_count = std::max(options_.particles, global_count_);
  k.bin_m = options_.kld_bin_m, k.bin_rad = options_.kld_bin_rad;
  k.epsilon = options_.kld_epsilon, k.z = options_.kld_z;
  return internal::KldCount(particles_, static_cast<int>(particles_.size()), k, rng_);
}

void ParticleFilter::Resample() {
  if (options_.kld_sampling) {
    internal::KldOptions k;
    k.min_count = options_.kld_min, k.max_count = options_.kld_max;
    k.bin_m = options_.kld_bin_m, k.bin_rad = options_.kld_bin_rad;
    k.epsilon = options_.kld_epsilon, k.z = options_.kld_z;
    particles_ = internal::KldResample(particles_, k, rng_);
    return;
  }
  if (options_.hypotheses > 0 && Unconfirmed()) {
    const std::vector<internal::Cluster> clusters =
        internal::ClusterParticles(particles_, {options_.hypothesis_cell_m, options_.hypothesis_heading_bins});
    int protect = 0;
    while (protect < std::min<int>(options_.hypotheses, static_cast<int>(clusters.size())) &&
           clusters[protect].mass >= options_.hypothesis_min_mass * clusters[0].mass) {
      ++protect;
    }
    if (protect >= 2) {
      const int count = ResampleCount();
      const int floor_count = static_cast<int>(std::floor(options_.hypothesis_min_share * count));
      particles_ = internal::MixtureResample(particles_, clusters, protect, floor_count, count, rng_);
      return;
    }
  }
  particles_ = internal::LowVarianceResample(particles_, ResampleCount(), rng_);
}

// Replaces a random `fraction` of the (just resampled) set with global poses of weight 1/N.
absl::Status ParticleFilter::Inject(double fraction) {
  const int n = static_cast<int>(particles_.size());
  const int k = static_cast<int>(std::lround(fraction * n));
  if (k <= 0) return absl::OkStatus();
  const std::vector<geo::Pose2> poses =
      map_->SamplePoses(k, random::SplitMix64(options_.seed + 0x9e3779b9ULL * ++injections_), true);
  const std::vector<int> order = random::Permutation(n, rng_);
  for (size_t i = 0; i < poses.size() && i < order.size(); ++i) {
    particles_[order[i]] = {poses[i].x(), poses[i].y(), poses[i].theta(), 1.0 / n, SampleScale(options_.motion, rng_)};
  }
  // The kept particles may carry their hypotheses' masses (MixtureResample): normalize again.
  double total = 0;
  for (const Particle& p : particles_) total += p.weight;
  for (Particle& p : particles_) p.weight /= total;
  recovering_ = !poses.empty();
  tight_confirmable_ = false;  // a tight set among poses from the whole map is not evidence enough
  return absl::OkStatus();
}

void ParticleFilter::InjectLocal(double fraction) {
  const int n = static_cast<int>(particles_.size());
  const int k = static_cast<int>(std::lround(fraction * n));
  if (k <= 0) return;
  const double sd = options_.recovery_local_sd_m + options_.recovery_local_growth * lost_m_;
  const std::vector<Particle> kept = particles_;  // resampled: each particle equally likely
  const std::vector<int> order = random::Permutation(n, rng_);
  std::uniform_int_distribution<int> pick(0, n - 1);
  for (int i = 0; i < k && i < n; ++i) {
    const Particle& from = kept[pick(rng_)];
    const auto [zx, zy] = random::StandardNormalPair(rng_);
    const auto [zt, zs] = random::StandardNormalPair(rng_);
    particles_[order[i]] = {from.x + sd * zx, from.y + sd * zy,
                            geo::WrapAngle(from.theta + options_.recovery_local_heading_sd_rad * zt), 1.0 / n,
                            options_.motion.scale_sd > 0 ? 1.0 + options_.motion.scale_sd * std::clamp(zs, -3.0, 3.0)
                                                         : from.scale};
  }
  double total = 0;
  for (const Particle& p : particles_) total += p.weight;
  for (Particle& p : particles_) p.weight /= total;
  recovering_ = true;
}

void ParticleFilter::SequentialTest(const AgreementResult& result) {
  // Forget objects the car has driven past; count each of this frame's objects once.
  seen_objects_.erase(std::remove_if(seen_objects_.begin(), seen_objects_.end(),
                                     [&](const SeenObject& o) {
                                       return driven_m_ - o.driven_m > options_.innovation_memory_m;
                                     }),
                      seen_objects_.end());
  const auto is_new = [&](const Eigen::Vector2d& p) {
    for (SeenObject& o : seen_objects_) {
      if ((o.position - p).norm() <= options_.innovation_object_radius_m) {
        o.driven_m = driven_m_;  // still in view: remembered from now on
        return false;
      }
    }
    seen_objects_.push_back({p, driven_m_});
    return true;
  };
  const double p = options_.innovation_precision, q = options_.innovation_chance;
  const double for_right = std::log(p / q), against_right = std::log((1 - q) / (1 - p));
  for (const Eigen::Vector2d& k : result.explained) {
    if (is_new(k)) lost_log_odds_ = std::max(0.0, lost_log_odds_ - for_right);
  }
  for (const Eigen::Vector2d& k : result.contradicted) {
    if (is_new(k)) lost_log_odds_ = std::min(options_.lost_log_odds + 2 * for_right, lost_log_odds_ + against_right);
  }
}

void ParticleFilter::UpdateHealth() {
  if (health_ != Health::kLost || !lost_) lost_m_ = 0;
  if (lost_) {
    if (health_ != Health::kLost) {  // a new LOST spell
      tight_confirmable_ = true;
      tight_since_m_ = -1;
    }
    health_ = Health::kLost;
    confirmed_ = false;
    agreeing_streak_ = 0;
    streak_landmarks_.clear();
    return;
  }
  if (model_->judges_by_agreement() && !confirmed_) {
    health_ = Health::kLocalizing;
    return;
  }
  const internal::Moments m = internal::ComputeMoments(particles_);
  health_ = m.position_variance_m2 < options_.localized_variance_m2 && m.heading_sd_rad < options_.localized_heading_sd_rad
                ? Health::kLocalized
                : Health::kLocalizing;
}

Estimate ParticleFilter::estimate() const {
  Estimate e;
  const internal::Moments m = internal::ComputeMoments(particles_);
  e.mean = m.mean;
  e.covariance = m.covariance;
  e.position_variance_m2 = m.position_variance_m2;
  e.heading_sd_rad = m.heading_sd_rad;
  e.odometry_scale = m.scale;
  e.median_position = internal::WeightedMedianPosition(particles_);
  e.ess = ess_;
  e.health = health_;
  e.recovering = recovering_;
  e.motion_only = motion_only_;
  e.agreement = agreement_;
  e.particle_count = static_cast<int>(particles_.size());
  e.subsample = internal::SystematicSubsample(particles_, options_.display_subsample);
  e.updates = updates_;
  return e;
}

}  // namespace altpilot::localization
