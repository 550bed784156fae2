#ifndef ALTPILOT_CLIENTS_EVAL_STATISTICS_H_
#define ALTPILOT_CLIENTS_EVAL_STATISTICS_H_

#include <cstdint>
#include <optional>
#include <vector>

// The statistics the evaluation's tables report, as pure functions: medians with bootstrap
// confidence intervals, the Wilcoxon signed-rank test for paired comparisons, and Kaplan–Meier
// estimates for distances to converge where some runs never converged (right-censored).
// Deterministic: the bootstrap is seeded, so the same runs give the same tables.
namespace altpilot::eval {

// Median (the mean of the two middle values for an even count); empty for no values.
std::optional<double> Median(std::vector<double> values);

// Quantile q ∈ [0, 1] of sorted values, linear between order statistics; `sorted` not empty.
double SortedQuantile(const std::vector<double>& sorted, double q);

struct Interval {
  double lo = 0;
  double hi = 0;
};

// Percentile bootstrap confidence interval of the median: `resamples` resamples with
// replacement drawn by a mt19937_64 seeded with `seed`; the (1 − level)/2 and (1 + level)/2
// quantiles of their medians. Empty for no values; a single value gives [v, v].
std::optional<Interval> BootstrapMedianCi(const std::vector<double>& values, int resamples = 2000,
                                          uint64_t seed = 1, double level = 0.95);

struct WilcoxonResult {
  int n = 0;            // non-zero differences (zeros are dropped, Wilcoxon's convention)
  double w_plus = 0;    // sum of the ranks of the positive differences (average ranks for ties)
  double w_minus = 0;
  double p = 1;         // two-sided
  bool exact = false;   // exact null distribution (no ties, n ≤ 25); else the normal approximation
};

// Wilcoxon signed-rank test of paired differences (a − b) against a median difference of 0.
// Exact two-sided p = min(1, 2·P(W ≤ min(W+, W−))) when there are no ties and n ≤ 25; otherwise
// the normal approximation with the tie correction of the variance (n(n+1)(2n+1)/24 −
// Σ(t³ − t)/48) and a continuity correction of 0.5. Empty when every difference is 0 (or none).
std::optional<WilcoxonResult> WilcoxonSignedRank(const std::vector<double>& differences);

// A time-to-event observation: the distance at which the event (convergence) happened, or the
// distance the run was observed for without it (censored).
struct Censored {
  double t = 0;
  bool event = false;
};

// Kaplan–Meier survival S(t) just after each distinct event time (ascending): S drops by the
// factor (1 − d/n) at an event time, n the runs still at risk (t ≥ that time; a run censored
// at an event time is still at risk then).
struct SurvivalStep {
  double t = 0;
  double survival = 1;
};
std::vector<SurvivalStep> KaplanMeier(const std::vector<Censored>& samples);

// The Kaplan–Meier median: the first event time where S(t) ≤ 0.5; empty when S never gets
// there (fewer than half the runs can be said to have converged).
std::optional<double> KaplanMeierMedian(const std::vector<Censored>& samples);

// Share (0–1) of the runs with an event at t ≤ `within`; empty for no runs.
std::optional<double> ShareWithin(const std::vector<Censored>& samples, double within);

}  // namespace altpilot::eval

#endif  // ALTPILOT_CLIENTS_EVAL_STATISTICS_H_
