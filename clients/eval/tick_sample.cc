#include "clients/eval/tick_sample.h"

namespace altpilot::eval {

TickSample MakeTickSample(const v1::PoseEstimate& estimate, const v1::Pose2& truth_given, double distance_m) {
  TickSample t;
  t.distance_m = distance_m;
  t.truth = Eigen::Vector2d(truth_given.x(), truth_given.y());
  const auto& e = estimate.pose().pose();
  t.mean = Eigen::Vector2d(e.x(), e.y());
  if (estimate.has_median_position()) {
    t.median = Eigen::Vector2d(estimate.median_position().x(), estimate.median_position().y());
  }
  const auto& c = estimate.pose().covariance();
  if (c.size() == 9) {
    Eigen::Matrix2d m;
    m << c[0], c[1], c[3], c[4];
    t.covariance = m;
  }
  t.variance_m2 = estimate.position_variance_m2();
  t.updates = estimate.updates();
  t.health = estimate.health() == v1::LOCALIZED ? Health::kLocalized
             : estimate.health() == v1::LOST    ? Health::kLost
                                                : Health::kOther;
  return t;
}

std::vector<Eigen::Vector2d> ScoringLandmarks(const v1::ResetResponse& world) {
  std::vector<Eigen::Vector2d> out;
  for (const auto& l : world.world_landmarks()) out.emplace_back(l.position().x(), l.position().y());
  if (out.empty()) {
    for (const auto& l : world.given_landmarks()) out.emplace_back(l.position().x(), l.position().y());
  }
  return out;
}

}  // namespace altpilot::eval
