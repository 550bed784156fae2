#ifndef ALTPILOT_SERVICES_LOCALIZATION_LOCALIZATION_BENCH_H_
#define ALTPILOT_SERVICES_LOCALIZATION_LOCALIZATION_BENCH_H_

#include <cstdint>
#include <vector>

#include "absl/status/statusor.h"

namespace altpilot::localization {

// One row of `altpilot bench localization`: the production "altpilot" model against the direct
// Algorithm 1 (DirectAlgorithm1) on the same particles and frame.
struct BenchRow {
  int particles = 0, landmarks = 0, points = 0;
  // Per update, warm (the better of two runs); scaled from `direct_scaled_from` particles when smaller.
  double direct_ms = 0.0;
  double fast_ms = 0.0;    // per update, best of several runs, road-point tiles already built
  double speedup = 0.0;    // direct_ms / fast_ms
  // The whole per-frame cost of the fast path: perception's landmark matching (MatchLandmarks,
  // once per frame for every landmark; warm, best of 5) plus the weights (fast_ms).
  double match_ms = 0.0;
  double weights_ms = 0.0;  // = fast_ms
  double total_ms = 0.0;    // match_ms + weights_ms
  double speedup_total = 0.0;  // direct_ms / total_ms: the direct form matches per particle
  // Max relative difference of the normalized weights (over the direct subset, renormalized on
  // it): against the direct form using the same RoadPointCache road points ...
  double max_rel_diff = 0.0;
  // ... and against the direct form with exact k-NN road points from RoadIndex (the cache is exact
  // up to distance ties, so both are at rounding level).
  double max_rel_diff_exact_roads = 0.0;
  int direct_scaled_from = 0;  // particles the direct form really ran on
};

// Builds a synthetic scene (a generated 600 m town loaded as a RoadMap, an ESDF rendered from the
// map at the true pose, `landmarks` map landmarks within 45 m ahead of the truth with planted
// matching points among ≈ 4000 feature points of dimension 512 with unit features), particles
// Gaussian about the truth (σ = 15 m, 0.3 rad), and times both forms on one core. The direct form
// runs on at most `direct_subset` particles. Deterministic for a seed except the timings.
absl::StatusOr<std::vector<BenchRow>> RunLocalizationBench(const std::vector<int>& particle_counts, int landmarks,
                                                           uint64_t seed, int direct_subset = 64);

}  // namespace altpilot::localization

#endif  // ALTPILOT_SERVICES_LOCALIZATION_LOCALIZATION_BENCH_H_
