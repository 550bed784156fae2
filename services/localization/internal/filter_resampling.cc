#include "services/localization/internal/filter_resampling.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_set>

#include "common/random.h"

namespace altpilot::localization::internal {

double EffectiveSampleSize(const std::vector<Particle>& particles) {
  double s2 = 0;
  for (const Particle& p : particles) s2 += p.weight * p.weight;
  return s2 > 0 ? 1.0 / s2 : 0.0;
}

double ReweightLogSumExp(const std::vector<double>& log_likelihood, std::vector<Particle>* particles) {
  const size_t n = particles->size();
  std::vector<double> lw(n);
  double max_lw = -std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < n; ++i) {
    const double w = (*particles)[i].weight;
    lw[i] = (w > 0 ? std::log(w) : -std::numeric_limits<double>::infinity()) + log_likelihood[i];
    max_lw = std::max(max_lw, lw[i]);
  }
  if (!std::isfinite(max_lw)) return -std::numeric_limits<double>::infinity();
  double sum = 0;
  for (size_t i = 0; i < n; ++i) sum += std::exp(lw[i] - max_lw);
  const double log_total = max_lw + std::log(sum);
  for (size_t i = 0; i < n; ++i) (*particles)[i].weight = std::exp(lw[i] - log_total);
  return log_total;
}

namespace {

// Table 4.4's systematic draw: calls pick(i) for each of `count` particles drawn by weight, with
// one uniform draw from `rng`.
template <typename F>
void SystematicDraw(const std::vector<Particle>& particles, int count, std::mt19937_64& rng, F&& pick) {
  const double step = 1.0 / count;
  const double r = random::Uniform01(rng) * step;
  double c = particles[0].weight;
  size_t i = 0;
  for (int m = 0; m < count; ++m) {
    const double u = r + m * step;
    while (u > c && i + 1 < particles.size()) c += particles[++i].weight;
    pick(i);
  }
}

}  // namespace

std::vector<Particle> LowVarianceResample(const std::vector<Particle>& particles, int count, std::mt19937_64& rng) {
  std::vector<Particle> out;
  out.reserve(count);
  SystematicDraw(particles, count, rng, [&](size_t i) {
    out.push_back(particles[i]);
    out.back().weight = 1.0 / count;
  });
  return out;
}

double KldBound(int k, double epsilon, double z) {
  if (k <= 1) return 0;
  const double a = 2.0 / (9.0 * (k - 1));
  const double b = 1.0 - a + std::sqrt(a) * z;
  return (k - 1) / (2.0 * epsilon) * b * b * b;
}

namespace {

uint64_t BinKey(const Particle& p, const KldOptions& o) {
  const auto cell = [](double v, double size) { return static_cast<uint64_t>(static_cast<int64_t>(std::floor(v / size))); };
  const uint64_t h = random::SplitMix64(cell(p.x, o.bin_m)) ^ (random::SplitMix64(cell(p.y, o.bin_m)) * 3);
  return random::SplitMix64(h ^ cell(geo::WrapAngle(p.theta) + M_PI, o.bin_rad));
}

}  // namespace

int KldCount(const std::vector<Particle>& particles, int draws, const KldOptions& o, std::mt19937_64& rng) {
  if (particles.empty() || draws <= 0) return o.min_count;
  std::unordered_set<uint64_t> bins;
  bins.reserve(static_cast<size_t>(std::min<int>(draws, 1 << 20)));
  SystematicDraw(particles, draws, rng, [&](size_t i) { bins.insert(BinKey(particles[i], o)); });
  const double bound = std::ceil(KldBound(static_cast<int>(bins.size()), o.epsilon, o.z));
  return static_cast<int>(std::clamp<double>(bound, o.min_count, o.max_count));
}

std::vector<Particle> KldResample(const std::vector<Particle>& particles, const KldOptions& o, std::mt19937_64& rng) {
  std::vector<double> cumulative(particles.size());
  double c = 0;
  for (size_t i = 0; i < particles.size(); ++i) cumulative[i] = (c += particles[i].weight);
  std::vector<Particle> out;
  std::unordered_set<uint64_t> bins;
  double bound = 0;
  while (static_cast<int>(out.size()) < o.max_count &&
         (static_cast<int>(out.size()) < o.min_count || out.size() < bound)) {
    const double u = random::Uniform01(rng) * c;
    const size_t i = std::min<size_t>(std::upper_bound(cumulative.begin(), cumulative.end(), u) - cumulative.begin(),
                                      particles.size() - 1);
    out.push_back(particles[i]);
    if (bins.insert(BinKey(particles[i], o)).second) bound = KldBound(static_cast<int>(bins.size()), o.epsilon, o.z);
  }
  for (Particle& p : out) p.weight = 1.0 / out.size();
  return out;
}

}  // namespace altpilot::localization::internal
