#include "services/planner/internal/frenet_polynomials.h"

#include <Eigen/Dense>

namespace altpilot::planner::internal {

double Polynomial::Value(double t) const {
  return c_[0] + t * (c_[1] + t * (c_[2] + t * (c_[3] + t * (c_[4] + t * c_[5]))));
}
double Polynomial::D1(double t) const {
  return c_[1] + t * (2 * c_[2] + t * (3 * c_[3] + t * (4 * c_[4] + t * 5 * c_[5])));
}
double Polynomial::D2(double t) const { return 2 * c_[2] + t * (6 * c_[3] + t * (12 * c_[4] + t * 20 * c_[5])); }
double Polynomial::D3(double t) const { return 6 * c_[3] + t * (24 * c_[4] + t * 60 * c_[5]); }

Polynomial Polynomial::Quintic(double x0, double v0, double a0, double x1, double v1, double a1, double horizon_s) {
  const double T = horizon_s, T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
  Polynomial p;
  p.horizon_s_ = T;
  p.c_[0] = x0;
  p.c_[1] = v0;
  p.c_[2] = 0.5 * a0;
  Eigen::Matrix3d A;
  A << T3, T4, T5, 3 * T2, 4 * T3, 5 * T4, 6 * T, 12 * T2, 20 * T3;
  const Eigen::Vector3d b(x1 - (x0 + v0 * T + 0.5 * a0 * T2), v1 - (v0 + a0 * T), a1 - a0);
  const Eigen::Vector3d c = A.partialPivLu().solve(b);
  p.c_[3] = c[0];
  p.c_[4] = c[1];
  p.c_[5] = c[2];
  return p;
}

Polynomial Polynomial::Quartic(double x0, double v0, double a0, double v1, double a1, double horizon_s) {
  const double T = horizon_s, T2 = T * T, T3 = T2 * T;
  Polynomial p;
  p.horizon_s_ = T;
  p.c_[0] = x0;
  p.c_[1] = v0;
  p.c_[2] = 0.5 * a0;
  Eigen::Matrix2d A;
  A << 3 * T2, 4 * T3, 6 * T, 12 * T2;
  const Eigen::Vector2d b(v1 - (v0 + a0 * T), a1 - a0);
  const Eigen::Vector2d c = A.partialPivLu().solve(b);
  p.c_[3] = c[0];
  p.c_[4] = c[1];
  return p;
}

}  // namespace altpilot::planner::internal
