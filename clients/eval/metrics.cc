#include "clients/eval/metrics.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <Eigen/LU>

#include "clients/eval/statistics.h"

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

bool InsideEllipse95(const Eigen::Vector2d& truth, const Eigen::Vector2d& mean, const Eigen::Matrix2d& covariance) {
  Eigen::Matrix2d c = 0.5 * (covariance + covariance.transpose());
  if (!(c.determinant() > 0 && c(0, 0) > 0)) c += 1e-9 * Eigen::Matrix2d::Identity();
  const double det = c.determinant();
  if (!(det > 0) || !std::isfinite(det)) return (truth - mean).norm() < 1e-4;
  const Eigen::Vector2d d = truth - mean;
  const Eigen::Matrix2d inv = c.inverse();
  return d.dot(inv * d) <= kChi2Two95;
}

void RunMetrics::Add(const TickSample& s) {
  const auto round = [](double v) { return std::round(v * kTraceResolution) / kTraceResolution; };
  Tick t;
  t.point.distance_m = round(s.distance_m);
  t.point.true_x = round(s.truth.x());
  t.point.true_y = round(s.truth.y());
  t.point.est_x = round(s.mean.x());
  t.point.est_y = round(s.mean.y());
  const double error = (s.mean - s.truth).norm();
  t.point.error_m = round(error);
  t.point.sigma_m = round(std::sqrt(std::max(0.0, s.variance_m2)));
  for (int i = 0; i < 3; ++i) {
    t.recall[i] = RecallAtK(landmarks_, s.truth, s.mean, kRecallK[i]);
    t.dclr[i] = Dclr(landmarks_, s.truth, s.mean, kDclrR[i]);
  }
  t.truth_dclr_10 = Dclr(landmarks_, s.truth, s.truth, 10);
  const Eigen::Matrix2d cov =
      s.covariance ? *s.covariance : Eigen::Matrix2d(0.5 * std::max(0.0, s.variance_m2) * Eigen::Matrix2d::Identity());
  inside_95_ += InsideEllipse95(s.truth, s.mean, cov) ? 1 : 0;
  confident_wrong_ += s.health == Health::kLocalized && error > kConfidentWrongM ? 1 : 0;
  went_lost_ = went_lost_ || s.health == Health::kLost;
  const Eigen::Vector2d center = s.median ? *s.median : s.mean;
  const bool converged = (center - s.truth).norm() <= convergence_.max_error_m &&
                         s.variance_m2 < convergence_.max_variance_m2 && s.updates >= convergence_.min_updates &&
                         s.distance_m >= convergence_.min_distance_m;
  if (!converged_at_ && converged) {
    converged_at_ = ticks_.size();
    converge_m_ = t.point.distance_m;
  }
  ticks_.push_back(t);
}

void RunMetrics::Fill(bool after_convergence, RunRecord* record) const {
  record->converged = converged_at_.has_value();
  record->converge_m = converge_m_;
  record->distance_m = ticks_.empty() ? 0.0 : ticks_.back().point.distance_m;
  record->went_lost = went_lost_;
  if (!ticks_.empty()) {
    record->inside_95_pct = 100.0 * inside_95_ / static_cast<double>(ticks_.size());
    record->confident_wrong_ticks = confident_wrong_;
  }
  record->trace.clear();
  for (const Tick& t : ticks_) record->trace.push_back(t.point);
  std::vector<double> truth_dclr;
  for (const Tick& t : ticks_) {
    if (t.truth_dclr_10) truth_dclr.push_back(*t.truth_dclr_10);
  }
  record->truth_dclr_10_m = Mean(truth_dclr);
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
  record->ape_median_m = Median(ape);
  record->max_error_m = ape.empty() ? std::nullopt : std::optional<double>(*std::max_element(ape.begin(), ape.end()));
  record->variance_m2 = Mean(var);
  record->recall_at_1 = Mean(recall[0]);
  record->recall_at_3 = Mean(recall[1]);
  record->recall_at_5 = Mean(recall[2]);
  record->dclr_5_m = Mean(dclr[0]);
  record->dclr_10_m = Mean(dclr[1]);
  record->dclr_20_m = Mean(dclr[2]);
}

}  // namespace altpilot::eval
