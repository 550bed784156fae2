#include "services/sim/map_corruption.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <random>
#include <utility>

#include "absl/strings/str_cat.h"
#include "common/random.h"

namespace altpilot::sim {
namespace {

// One independent random stream per kind of corruption, so that changing one percentage leaves
// the others' choices intact: the FN set depends on (seed, fn %, N) only, the noise of landmark i
// and its replacement-tag draw on (seed, i) only.
enum CorruptionStream : uint64_t {
  kStreamNoise = 1,
  kStreamFalseNegative,
  kStreamFalsePositive,
  kStreamTag,
  kStreamCoverage,
};
constexpr uint64_t kCorruptionSalt = 0x6d6170636f727275ULL;  // "mapcorru"

std::mt19937_64 StreamRng(uint64_t seed, CorruptionStream stream) {
  return std::mt19937_64(random::SplitMix64(seed ^ random::SplitMix64(kCorruptionSalt + stream)));
}

Eigen::Vector2d StandardNormal2(std::mt19937_64& rng) {
  const auto [a, b] = random::StandardNormalPair(rng);
  return {a, b};
}

// round(pct × n / 100), halves away from zero.
int AffectedCount(double pct, int n) { return static_cast<int>(std::llround(pct * n / 100.0)); }

absl::Status CheckPct(const char* field, double value) {
  if (!std::isfinite(value) || value < 0.0 || value > 100.0) {
    return absl::InvalidArgumentError(absl::StrCat("corruption option ", field, " = ", value, " outside [0, 100]"));
  }
  return absl::OkStatus();
}

std::vector<std::string> SortedDistinct(std::vector<std::string> tags) {
  std::sort(tags.begin(), tags.end());
  tags.erase(std::unique(tags.begin(), tags.end()), tags.end());
  return tags;
}

// The tags of `kinds` other than `excluded`, in order.
std::vector<std::string> Without(const std::vector<std::string>& kinds, const std::string& excluded) {
  std::vector<std::string> out;
  out.reserve(kinds.size());
  for (const auto& k : kinds) {
    if (k != excluded) out.push_back(k);
  }
  return out;
}

absl::Status CheckNonNegative(const char* field, double value, double max) {
  if (!std::isfinite(value) || value < 0.0 || value > max) {
    return absl::InvalidArgumentError(
        absl::StrCat("corruption option ", field, " = ", value, " must be finite and in [0, ", max, "]"));
  }
  return absl::OkStatus();
}

}  // namespace

// scale_pct has the same range as the other percentages: 0 is the true map, 100 a map twice the
// size of the world (the paper used 0–20 %). A false negative and a false positive are distinct
// landmarks, so false_negative_pct + false_positive_pct ≤ 100 is required. Lengths in meters are
// bounded by what a map of a city could mean (1 km of warp is no longer a map of the place).
absl::Status ValidateCorruptionOptions(const CorruptionOptions& options) {
  if (auto s = CheckPct("scale_pct", options.scale_pct); !s.ok()) return s;
  if (auto s = CheckPct("false_negative_pct", options.false_negative_pct); !s.ok()) return s;
  if (auto s = CheckPct("false_positive_pct", options.false_positive_pct); !s.ok()) return s;
  if (auto s = CheckPct("width_error_pct", options.width_error_pct); !s.ok()) return s;
  if (options.width_error_pct > 90.0) {
    return absl::InvalidArgumentError(
        absl::StrCat("corruption option width_error_pct = ", options.width_error_pct, " must be <= 90"));
  }
  if (options.false_negative_pct + options.false_positive_pct > 100.0) {
    return absl::InvalidArgumentError(absl::StrCat(
        "false_negative_pct + false_positive_pct = ", options.false_negative_pct + options.false_positive_pct,
        " exceeds 100 (the two sets are disjoint)"));
  }
  if (auto s = CheckNonNegative("landmark_noise_sigma_m", options.landmark_noise_sigma_m, 1000); !s.ok()) return s;
  if (auto s = CheckNonNegative("click_noise_sigma_m", options.click_noise_sigma_m, 1000); !s.ok()) return s;
  if (auto s = CheckNonNegative("map_coverage", options.map_coverage, 1.0); !s.ok()) return s;
  if (auto s = CheckNonNegative("warp_m", options.warp_m, 1000); !s.ok()) return s;
  if (auto s = CheckNonNegative("trace_offset_m", options.trace_offset_m, 100); !s.ok()) return s;
  for (const auto& [field, value] : {std::pair{"warp_correlation_m", options.warp_correlation_m},
                                     std::pair{"trace_correlation_m", options.trace_correlation_m}}) {
    if (!std::isfinite(value) || value < 10.0 || value > 100000.0) {
      return absl::InvalidArgumentError(
          absl::StrCat("corruption option ", field, " = ", value, " must be in [10, 100000] m"));
    }
  }
  return absl::OkStatus();
}

CorruptionOptions Effective(const CorruptionOptions& options) {
  CorruptionOptions o = options;
  if (o.oracle_map) {
    o.map_coverage = 1.0;
    o.click_noise_sigma_m = 0.0;
    o.trace_offset_m = 0.0;
    o.width_error_pct = 0.0;
  }
  return o;
}

// The heading becomes the direction of the heading's image under the local Jacobian J: a vehicle
// moving along θ on the truth moves along atan2(J u) on the given map (u = (cos θ, sin θ)).
geo::Pose2 CorruptionTransform::Apply(const geo::Pose2& p) const {
  const Eigen::Vector2d u(std::cos(p.theta()), std::sin(p.theta()));
  const Eigen::Vector2d v = Jacobian(p.translation()) * u;
  const double turn = std::atan2(u.x() * v.y() - u.y() * v.x(), u.dot(v));
  return geo::Pose2(Apply(p.translation()), p.theta() + turn);
}

// With N objects: the map has the first M = round(coverage · N) of a seeded permutation (the
// coverage stream: the mapped set depends on (seed, coverage, N) only). Of the M mapped objects
// (in input order) n_fn = round(fn % · M / 100) are dropped, the first n_fn of a seeded
// permutation; n_fp = min(round(fp % · M / 100), M − n_fn) others get a replaced tag, the first
// of a second, independent permutation that are not dropped (so the FP set only grows as fp %
// rises, and the FN set never depends on fp %). The min only matters when both counts round up,
// e.g. M = 1 at 50 % + 50 %. Each kept object is at transform(p) (scale_landmarks) or p + shift,
// plus N(0, (σ_click² + σ_extra²) I), in input order.
absl::StatusOr<CorruptedLandmarks> CorruptLandmarks(const std::vector<Eigen::Vector2d>& true_positions,
                                                    const std::vector<std::string>& true_tags,
                                                    const CorruptionTransform& transform,
                                                    const CorruptionOptions& raw_options,
                                                    const std::vector<std::string>& fallback_tags) {
  if (auto s = ValidateCorruptionOptions(raw_options); !s.ok()) return s;
  const CorruptionOptions options = Effective(raw_options);
  if (true_positions.size() != true_tags.size()) {
    return absl::InvalidArgumentError(
        absl::StrCat("true_positions has ", true_positions.size(), " entries but true_tags has ", true_tags.size()));
  }
  if (true_positions.size() > static_cast<size_t>(INT_MAX)) {
    return absl::InvalidArgumentError("too many landmarks");
  }
  if (!transform.center.allFinite() || !std::isfinite(transform.scale) || transform.scale <= 0.0) {
    return absl::InvalidArgumentError(
        absl::StrCat("corruption transform needs a finite center and a finite scale > 0, got ", transform.scale));
  }
  const int n = static_cast<int>(true_positions.size());
  for (int i = 0; i < n; ++i) {
    if (!true_positions[i].allFinite()) {
      return absl::InvalidArgumentError(absl::StrCat("true_positions[", i, "] is not finite"));
    }
  }

  CorruptedLandmarks out;
  out.mapped.assign(n, 1);
  if (options.map_coverage < 1.0) {
    const int n_mapped = static_cast<int>(std::llround(options.map_coverage * n));
    std::mt19937_64 coverage_rng = StreamRng(options.seed, kStreamCoverage);
    const std::vector<int> order = random::Permutation(n, coverage_rng);
    for (int k = n_mapped; k < n; ++k) out.mapped[order[k]] = 0;
  }
  std::vector<int> mapped_ids;
  for (int i = 0; i < n; ++i) {
    if (out.mapped[i]) mapped_ids.push_back(i);
  }
  const int m = static_cast<int>(mapped_ids.size());
  out.unmapped = n - m;
  const int n_fn = AffectedCount(options.false_negative_pct, m);
  const int n_fp = std::min(AffectedCount(options.false_positive_pct, m), m - n_fn);

  std::vector<char> is_fn(n, 0), is_fp(n, 0);
  std::mt19937_64 fn_rng = StreamRng(options.seed, kStreamFalseNegative);
  const std::vector<int> fn_order = random::Permutation(m, fn_rng);
  for (int k = 0; k < n_fn; ++k) is_fn[mapped_ids[fn_order[k]]] = 1;
  std::mt19937_64 fp_rng = StreamRng(options.seed, kStreamFalsePositive);
  int fp_marked = 0;
  for (int k : random::Permutation(m, fp_rng)) {
    if (fp_marked == n_fp) break;
    const int i = mapped_ids[k];
    if (is_fn[i]) continue;
    is_fp[i] = 1;
    ++fp_marked;
  }
  const double sigma = std::hypot(options.click_noise_sigma_m, options.landmark_noise_sigma_m);

  const std::vector<std::string> world_kinds = SortedDistinct(true_tags);
  const std::vector<std::string> fallback_kinds = SortedDistinct(fallback_tags);
  std::mt19937_64 noise_rng = StreamRng(options.seed, kStreamNoise);
  std::mt19937_64 tag_rng = StreamRng(options.seed, kStreamTag);
  out.landmarks.reserve(m - n_fn);
  for (int i = 0; i < n; ++i) {
    // Every object consumes its draws, dropped or not, so its noise and tag choice depend on
    // (seed, i) only.
    const Eigen::Vector2d noise = sigma * StandardNormal2(noise_rng);
    const uint64_t tag_draw = tag_rng();
    if (!out.mapped[i]) continue;
    if (is_fn[i]) {
      ++out.false_negatives;
      continue;
    }
    GivenLandmark given;
    given.tag = true_tags[i];
    given.position = (options.scale_landmarks ? transform.Apply(true_positions[i])
                                              : Eigen::Vector2d(true_positions[i] + transform.shift)) +
                     noise;
    given.world_object = i;
    if (is_fp[i]) {
      std::vector<std::string> candidates = Without(world_kinds, true_tags[i]);
      if (candidates.empty()) candidates = Without(fallback_kinds, true_tags[i]);
      if (candidates.empty()) {
        return absl::InvalidArgumentError(absl::StrCat("no replacement tag for a false positive of \"", true_tags[i],
                                                       "\": the world has one kind and fallback_tags no other"));
      }
      given.tag = candidates[random::IndexFromRaw(tag_draw, candidates.size())];
      given.false_positive = true;
      ++out.false_positives;
    }
    out.landmarks.push_back(std::move(given));
  }
  return out;
}

}  // namespace altpilot::sim
