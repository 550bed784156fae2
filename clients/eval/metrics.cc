#include "clients/eval/metrics.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace altpilot::eval {
namespace {

constexpr int kRecallK[3] = {1, 3, 5};
constexpr double kDclrR[3] = {5, 10, 20};

std::optional<double> Mean(const std::vector<double>& v) {
  if (v.empty()) return std::nullopt;
  return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

}  // namespace

std::vector<int> NearestLandmarks(const std::vector<Eigen::Vector2d>& landmarks, const Eigen::Vector2d& p, int k) {
  std::vector<int> idx(landmarks.size());
  std::iota(idx.begin(), idx.end(), 0);
  const size_t n = std::min(idx.size(), static_cast<size_t>(std::max(k, 0)));
  // Ties broken by index, so the set is a function of the positions alone.
  const auto closer = [&](int a, int b) {
    const double da = (landmarks[a] - p).squaredNorm(), db = (landmarks[b] - p).squaredNorm();
    return da < db || (da == db && a < b);
  };
  std::partial_sort(idx.begin(), idx.begin() + n, idx.end(), closer);
  idx.resize(n);
  return idx;
}

std::optional<double> RecallAtK(const std::vector<Eigen::Vector2d>& landmarks, const Eigen::Vector2d& truth,
                                const Eigen::Vector2d& estimate, int k) {
  if (landmarks.empty() || k < 1) return std::nullopt;
  std::vector<int> a = NearestLandmarks(landmarks, truth, k), b = NearestLandmarks(landmarks, estimate, k);
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  std::vector<int> common;
  std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(common));
  const double uni = static_cast<double>(a.size() + b.size() - common.size());
  return uni > 0 ? common.size() / uni : 1.0;
}

std::optional<double> Dclr(const std::vector<Eigen::Vector2d>& landmarks, const Eigen::Vector2d& truth,
                           const Eigen::Vector2d& estimate, double r) {
  if (landmarks.empty()) return std::nullopt;
  const int l = NearestLandmarks(landmarks, truth, 1).front();
  return std::max(0.0, (estimate - landmarks[l]).norm() - r);
}

void RunMetrics::Add(double distance_m, const Eigen::Vector2d& truth, const Eigen::Vector2d& estimate,
                     double variance_m2) {
  Tick t;
  t.point.distance_m = distance_m;
  t.point.true_x = truth.x();
  t.point.true_y = truth.y();
  t.point.est_x = estimate.x();
  t.point.est_y = estimate.y();
  t.point.error_m = (estimate - truth).norm();
  t.point.sigma_m = std::sqrt(std::max(0.0, variance_m2));
  for (int i = 0; i < 3; ++i) {
    t.recall[i] = RecallAtK(landmarks_, truth, estimate, kRecallK[i]);
    t.dclr[i] = Dclr(landmarks_, truth, estimate, kDclrR[i]);
  }
  const bool good = t.point.error_m <= convergence_.max_error_m && variance_m2 <= convergence_.max_variance_m2;
  if (!good) {
    streak_ = 0;
  } else if (streak_++ == 0) {
    streak_start_ = ticks_.size();
  }
  ticks_.push_back(t);
  if (!converged_at_ && streak_ >= convergence_.consecutive) {
    converged_at_ = streak_start_;
    converge_m_ = ticks_[streak_start_].point.distance_m;
  }
}

void RunMetrics::Fill(bool after_convergence, RunRecord* record) const {
  record->converge_m = converge_m_;
  record->distance_m = ticks_.empty() ? 0.0 : ticks_.back().point.distance_m;
  record->trace.clear();
  for (const Tick& t : ticks_) record->trace.push_back(t.point);
  size_t from = 0;
  if (after_convergence) {
    if (!converged_at_) return;
    from = *converged_at_;
  }
  std::vector<double> ape, var, recall[3], dclr[3];
  for (size_t i = from; i < ticks_.size(); ++i) {
    const Tick& t = ticks_[i];
    ape.push_back(t.point.error_m);
    var.push_back(t.point.sigma_m * t.point.sigma_m);
    for (int k = 0; k < 3; ++k) {
      if (t.recall[k]) recall[k].push_back(*t.recall[k]);
      if (t.dclr[k]) dclr[k].push_back(*t.dclr[k]);
    }
  }
  record->ape_m = Mean(ape);
  record->variance_m2 = Mean(var);
  record->recall_at_1 = Mean(recall[0]);
  record->recall_at_3 = Mean(recall[1]);
  record->recall_at_5 = Mean(recall[2]);
  record->dclr_5_m = Mean(dclr[0]);
  record->dclr_10_m = Mean(dclr[1]);
  record->dclr_20_m = Mean(dclr[2]);
}

}  // namespace altpilot::eval
