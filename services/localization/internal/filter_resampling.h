#ifndef ALTPILOT_SERVICES_LOCALIZATION_INTERNAL_FILTER_RESAMPLING_H_
#define ALTPILOT_SERVICES_LOCALIZATION_INTERNAL_FILTER_RESAMPLING_H_

#include <random>
#include <vector>

#include "services/localization/localization_types.h"

// Weight arithmetic and resampling of ParticleFilter. Weights are normalized (sum 1) on input.
namespace altpilot::localization::internal {

// Kish's effective sample size 1 / Σ wᵢ² of normalized weights; 0 for an empty set.
double EffectiveSampleSize(const std::vector<Particle>& particles);

// Adds log_likelihood[i] to log(weightᵢ) and renormalizes with the log-sum-exp trick. Returns
// log Σᵢ weightᵢ·exp(log_likelihood[i]) (the weighted mean likelihood of the update, Thrun Table
// 8.3's w_avg, in log form), or -inf when every particle got likelihood zero; the weights are then
// left unchanged.
double ReweightLogSumExp(const std::vector<double>& log_likelihood, std::vector<Particle>* particles);

// Low-variance (systematic) resampling, Thrun et al. Table 4.4: `count` particles, one uniform
// draw from `rng`; output weights 1/count.
std::vector<Particle> LowVarianceResample(const std::vector<Particle>& particles, int count, std::mt19937_64& rng);

struct KldOptions {
  int min_count = 500, max_count = 20000;
  double bin_m = 1.0, bin_rad = 0.2;  // histogram bin size in x, y (m) and θ (rad)
  double epsilon = 0.05;              // ε, bound on the KL divergence
  double z = 2.33;                    // z_{1−δ}, upper standard-normal quantile (2.33: δ = 0.01)
};

// KLD-sampling (Fox 2003, Table 1) at resampling time: draws particles by weight (multinomial,
// since the final count is unknown until the end) and stops once the count reaches
// M_χ = (k−1)/(2ε)·(1 − 2/(9(k−1)) + sqrt(2/(9(k−1)))·z)³ for the k non-empty (x, y, θ) bins of
// the drawn poses, clamped to [min_count, max_count]. Output weights 1/count.
std::vector<Particle> KldResample(const std::vector<Particle>& particles, const KldOptions& options,
                                  std::mt19937_64& rng);

// Fox's bound M_χ for k non-empty bins (0 for k ≤ 1).
double KldBound(int k, double epsilon, double z);

// The particle count Fox's KLD-sampling settles at for this weighted set, without resampling it:
// M_χ for the (x, y, θ) bins of options.bin_m / bin_rad that a systematic draw of `draws`
// particles by weight occupies, clamped to [min_count, max_count]. One uniform draw from `rng`.
int KldCount(const std::vector<Particle>& particles, int draws, const KldOptions& options, std::mt19937_64& rng);

}  // namespace altpilot::localization::internal

#endif  // ALTPILOT_SERVICES_LOCALIZATION_INTERNAL_FILTER_RESAMPLING_H_
