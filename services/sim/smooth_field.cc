#include "services/sim/smooth_field.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "common/random.h"

namespace altpilot::sim {
namespace {

constexpr int kWaves = 6;
constexpr double kTwoPi = 6.283185307179586;

}  // namespace

// Wave i: wavelength 4 ℓ × U(0.7, 1.4) (a peak falls to a zero over about ℓ), direction and
// phase uniform, displacement direction uniform. Raw weights 1 each: |raw| <= kWaves everywhere.
// Then scaled so max over fit_points of |field| = amplitude (or by amplitude / kWaves without
// fit points, which makes amplitude a global bound).
SmoothField SmoothField::Make(double amplitude_m, double correlation_m, uint64_t seed,
                              const std::vector<Eigen::Vector2d>& fit_points) {
  SmoothField f;
  if (!(amplitude_m > 0) || !(correlation_m > 0)) return f;
  std::mt19937_64 rng(random::SplitMix64(seed ^ 0x736d6f6f7468ULL));
  for (int i = 0; i < kWaves; ++i) {
    const double wavelength = 4.0 * correlation_m * (0.7 + 0.7 * random::Uniform01(rng));
    const double a = kTwoPi * random::Uniform01(rng), b = kTwoPi * random::Uniform01(rng);
    Wave w;
    w.k = (kTwoPi / wavelength) * Eigen::Vector2d(std::cos(a), std::sin(a));
    w.dir = Eigen::Vector2d(std::cos(b), std::sin(b));
    w.phase = kTwoPi * random::Uniform01(rng);
    f.waves_.push_back(w);
  }
  double max_norm = 0.0;
  for (const Eigen::Vector2d& p : fit_points) max_norm = std::max(max_norm, f.At(p).norm());
  const double scale = fit_points.empty() || max_norm < 1e-9 ? amplitude_m / kWaves : amplitude_m / max_norm;
  for (Wave& w : f.waves_) w.dir *= scale;
  return f;
}

Eigen::Vector2d SmoothField::At(const Eigen::Vector2d& p) const {
  Eigen::Vector2d d = Eigen::Vector2d::Zero();
  for (const Wave& w : waves_) d += std::sin(w.k.dot(p) + w.phase) * w.dir;
  return d;
}

Eigen::Matrix2d SmoothField::Jacobian(const Eigen::Vector2d& p) const {
  Eigen::Matrix2d j = Eigen::Matrix2d::Zero();
  for (const Wave& w : waves_) j += std::cos(w.k.dot(p) + w.phase) * w.dir * w.k.transpose();
  return j;
}

}  // namespace altpilot::sim
