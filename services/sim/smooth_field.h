#ifndef ALTPILOT_SERVICES_SIM_SMOOTH_FIELD_H_
#define ALTPILOT_SERVICES_SIM_SMOOTH_FIELD_H_

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace altpilot::sim {

// A smooth random 2D displacement field: a sum of a few plane waves of random direction, phase
// and wavelength around 4 × the correlation length ℓ (a crest falls to zero over ~ℓ), each
// displacing along its own random direction (a cheap stand-in for a Gaussian-process draw with
// that correlation length).
// Normalized so that the largest |displacement| over the points it was fitted to (samples of a
// road network) is exactly `amplitude_m`; between and beyond them it may exceed that a little.
// Without fit points `amplitude_m` bounds it everywhere. The zero field has amplitude 0.
// Immutable after Make; safe to read from any thread.
class SmoothField {
 public:
  SmoothField() = default;
  // Preconditions: amplitude_m >= 0, correlation_m > 0, finite. `fit_points` empty → the
  // amplitude bounds the field everywhere (no normalization to the points).
  static SmoothField Make(double amplitude_m, double correlation_m, uint64_t seed,
                          const std::vector<Eigen::Vector2d>& fit_points);

  Eigen::Vector2d At(const Eigen::Vector2d& p) const;
  // d(displacement)/dp.
  Eigen::Matrix2d Jacobian(const Eigen::Vector2d& p) const;
  bool zero() const { return waves_.empty(); }

 private:
  struct Wave {
    Eigen::Vector2d k = Eigen::Vector2d::Zero();    // wave vector (rad/m)
    Eigen::Vector2d dir = Eigen::Vector2d::Zero();  // displacement direction × weight (m)
    double phase = 0.0;
  };
  std::vector<Wave> waves_;
};

}  // namespace altpilot::sim

#endif  // ALTPILOT_SERVICES_SIM_SMOOTH_FIELD_H_
