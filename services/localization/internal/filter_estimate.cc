#include "services/localization/internal/filter_estimate.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace altpilot::localization::internal {

Moments ComputeMoments(const std::vector<Particle>& particles) {
  Moments m;
  double sx = 0, sy = 0, ss = 0, sc = 0, sw = 0, sk = 0;
  for (const Particle& p : particles) {
    sk += p.weight * p.scale;
    sx += p.weight * p.x;
    sy += p.weight * p.y;
    ss += p.weight * std::sin(p.theta);
    sc += p.weight * std::cos(p.theta);
    sw += p.weight;
  }
  if (sw <= 0) return m;
  sx /= sw, sy /= sw, ss /= sw, sc /= sw;
  m.scale = sk / sw;
  m.mean = geo::Pose2(sx, sy, std::atan2(ss, sc));
  for (const Particle& p : particles) {
    const Eigen::Vector3d d(p.x - sx, p.y - sy, geo::WrapAngle(p.theta - m.mean.theta()));
    m.covariance += (p.weight / sw) * d * d.transpose();
  }
  m.position_variance_m2 = m.covariance(0, 0) + m.covariance(1, 1);
  const double r = std::clamp(std::hypot(ss, sc), 1e-300, 1.0);
  m.heading_sd_rad = std::sqrt(-2.0 * std::log(r));
  return m;
}

namespace {
double WeightedMedian(std::vector<std::pair<double, double>>& value_weight, double total) {
  std::sort(value_weight.begin(), value_weight.end());
  double c = 0;
  for (const auto& [v, w] : value_weight) {
    c += w;
    if (c >= 0.5 * total) return v;
  }
  return value_weight.back().first;
}
}  // namespace

Eigen::Vector2d WeightedMedianPosition(const std::vector<Particle>& particles) {
  std::vector<std::pair<double, double>> xs, ys;
  xs.reserve(particles.size()), ys.reserve(particles.size());
  double total = 0;
  for (const Particle& p : particles) {
    if (!(p.weight > 0)) continue;
    xs.emplace_back(p.x, p.weight);
    ys.emplace_back(p.y, p.weight);
    total += p.weight;
  }
  if (xs.empty()) return Eigen::Vector2d::Zero();
  return Eigen::Vector2d(WeightedMedian(xs, total), WeightedMedian(ys, total));
}

std::vector<Particle> SystematicSubsample(const std::vector<Particle>& particles, int count) {
  if (static_cast<int>(particles.size()) <= count) return particles;
  std::vector<Particle> out;
  if (count <= 0) return out;
  out.reserve(count);
  double total = 0;
  for (const Particle& p : particles) total += p.weight;
  const double step = total / count;
  double c = particles[0].weight;
  size_t i = 0;
  for (int m = 0; m < count; ++m) {
    const double u = (m + 0.5) * step;
    while (u > c && i + 1 < particles.size()) c += particles[++i].weight;
    out.push_back(particles[i]);
  }
  return out;
}

}  // namespace altpilot::localization::internal
