#ifndef ALTPILOT_SERVICES_PLANNER_INTERNAL_FRENET_POLYNOMIALS_H_
#define ALTPILOT_SERVICES_PLANNER_INTERNAL_FRENET_POLYNOMIALS_H_

#include <array>

// The jerk-optimal polynomials of Werling et al., "Optimal Trajectory Generation for Dynamic Street
// Scenarios in a Frenét Frame" (ICRA 2010): quintics when the end position is fixed (lateral
// offset, stopping point), quartics when only the end velocity is (velocity keeping).
namespace altpilot::planner::internal {

// x(t) = Σ c_i t^i on [0, T]: value and derivatives up to jerk. Evaluating past T continues the
// polynomial; callers hold the end state themselves.
class Polynomial {
 public:
  double Value(double t) const;
  double D1(double t) const;
  double D2(double t) const;
  double D3(double t) const;
  double horizon_s() const { return horizon_s_; }

  // x(0) = x0, x'(0) = v0, x''(0) = a0, x(T) = x1, x'(T) = v1, x''(T) = a1. Precondition: T > 0.
  static Polynomial Quintic(double x0, double v0, double a0, double x1, double v1, double a1, double horizon_s);
  // x(0) = x0, x'(0) = v0, x''(0) = a0, x'(T) = v1, x''(T) = a1 (degree 4). Precondition: T > 0.
  static Polynomial Quartic(double x0, double v0, double a0, double v1, double a1, double horizon_s);

 private:
  std::array<double, 6> c_{};
  double horizon_s_ = 0.0;
};

}  // namespace altpilot::planner::internal

#endif  // ALTPILOT_SERVICES_PLANNER_INTERNAL_FRENET_POLYNOMIALS_H_
