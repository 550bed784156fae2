#include "clients/eval/statistics.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace altpilot::eval {

std::optional<double> Median(std::vector<double> values) {
  if (values.empty()) return std::nullopt;
  const size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + mid, values.end());
  const double upper = values[mid];
  if (values.size() % 2 == 1) return upper;
  const double lower = *std::max_element(values.begin(), values.begin() + mid);
  return 0.5 * (lower + upper);
}

double SortedQuantile(const std::vector<double>& sorted, double q) {
  const double pos = std::clamp(q, 0.0, 1.0) * static_cast<double>(sorted.size() - 1);
  const size_t i = static_cast<size_t>(std::floor(pos));
  if (i + 1 >= sorted.size()) return sorted.back();
  const double f = pos - static_cast<double>(i);
  return sorted[i] + f * (sorted[i + 1] - sorted[i]);
}

std::optional<Interval> BootstrapMedianCi(const std::vector<double>& values, int resamples, uint64_t seed,
                                          double level) {
  if (values.empty()) return std::nullopt;
  if (values.size() == 1) return Interval{values[0], values[0]};
  std::mt19937_64 rng(seed);
  const uint64_t n = values.size();
  std::vector<double> medians, sample(n);
  medians.reserve(static_cast<size_t>(std::max(resamples, 1)));
  for (int b = 0; b < std::max(resamples, 1); ++b) {
    // Modulo, not std::uniform_int_distribution: the same draws on every standard library.
    for (uint64_t i = 0; i < n; ++i) sample[i] = values[rng() % n];
    medians.push_back(*Median(sample));
  }
  std::sort(medians.begin(), medians.end());
  const double alpha = (1.0 - level) / 2.0;
  return Interval{SortedQuantile(medians, alpha), SortedQuantile(medians, 1.0 - alpha)};
}

std::optional<WilcoxonResult> WilcoxonSignedRank(const std::vector<double>& differences) {
  std::vector<double> d;
  for (double v : differences) {
    if (std::isfinite(v) && std::abs(v) > 1e-12) d.push_back(v);
  }
  if (d.empty()) return std::nullopt;
  std::sort(d.begin(), d.end(), [](double a, double b) { return std::abs(a) < std::abs(b); });
  WilcoxonResult r;
  r.n = static_cast<int>(d.size());
  double tie_term = 0;
  for (size_t i = 0; i < d.size();) {
    size_t j = i;
    while (j + 1 < d.size() && std::abs(std::abs(d[j + 1]) - std::abs(d[i])) <= 1e-12) ++j;
    const double rank = 0.5 * static_cast<double>(i + 1 + j + 1);  // average of ranks i+1 … j+1
    for (size_t k = i; k <= j; ++k) (d[k] > 0 ? r.w_plus : r.w_minus) += rank;
    const double t = static_cast<double>(j - i + 1);
    tie_term += t * t * t - t;
    i = j + 1;
  }
  const double n = r.n;
  const double w = std::min(r.w_plus, r.w_minus);
  if (tie_term == 0 && r.n <= 25) {
    // Null distribution of W+: the number of subsets of ranks {1..n} with each sum.
    const int max_sum = r.n * (r.n + 1) / 2;
    std::vector<double> count(static_cast<size_t>(max_sum) + 1, 0.0);
    count[0] = 1;
    for (int rank = 1; rank <= r.n; ++rank) {
      for (int s = max_sum; s >= rank; --s) count[s] += count[s - rank];
    }
    double tail = 0;
    for (int s = 0; s <= static_cast<int>(std::floor(w + 1e-9)); ++s) tail += count[s];
    r.p = std::min(1.0, 2.0 * tail / std::ldexp(1.0, r.n));
    r.exact = true;
    return r;
  }
  const double mean = n * (n + 1) / 4.0;
  const double var = n * (n + 1) * (2 * n + 1) / 24.0 - tie_term / 48.0;
  if (!(var > 0)) return r;
  const double z = std::max(0.0, std::abs(r.w_plus - mean) - 0.5) / std::sqrt(var);
  r.p = std::min(1.0, std::erfc(z / std::sqrt(2.0)));
  return r;
}

std::vector<SurvivalStep> KaplanMeier(const std::vector<Censored>& samples) {
  std::vector<Censored> s = samples;
  std::sort(s.begin(), s.end(), [](const Censored& a, const Censored& b) { return a.t < b.t; });
  std::vector<SurvivalStep> out;
  double survival = 1;
  size_t i = 0;
  while (i < s.size()) {
    size_t j = i;
    int events = 0;
    while (j < s.size() && s[j].t == s[i].t) events += s[j++].event ? 1 : 0;
    const double at_risk = static_cast<double>(s.size() - i);
    if (events > 0) {
      survival *= 1.0 - events / at_risk;
      out.push_back({s[i].t, survival});
    }
    i = j;
  }
  return out;
}

std::optional<double> KaplanMeierMedian(const std::vector<Censored>& samples) {
  for (const SurvivalStep& step : KaplanMeier(samples)) {
    if (step.survival <= 0.5 + 1e-12) return step.t;
  }
  return std::nullopt;
}

std::optional<double> ShareWithin(const std::vector<Censored>& samples, double within) {
  if (samples.empty()) return std::nullopt;
  int n = 0;
  for (const Censored& c : samples) n += c.event && c.t <= within ? 1 : 0;
  return static_cast<double>(n) / static_cast<double>(samples.size());
}

}  // namespace altpilot::eval
