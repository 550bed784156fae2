#ifndef ALTPILOT_CLIENTS_EVAL_METRICS_H_
#define ALTPILOT_CLIENTS_EVAL_METRICS_H_

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "clients/eval/eval_types.h"

// The metrics of DESIGN.md §5 as pure functions, and their accumulation over one run. Everything is
// in the frame of the map the car was given (the truth put through the same corruption transform).
namespace altpilot::eval {

// Indices of the k landmarks nearest to `p` (all of them when there are fewer), nearest first.
std::vector<int> NearestLandmarks(const std::vector<Eigen::Vector2d>& landmarks, const Eigen::Vector2d& p, int k);

// Recall@K: Jaccard similarity of the K nearest landmarks of the true and of the estimated
// position (1 = the same set). No landmarks: empty.
std::optional<double> RecallAtK(const std::vector<Eigen::Vector2d>& landmarks, const Eigen::Vector2d& truth,
                                const Eigen::Vector2d& estimate, int k);

// DCLR(r) = max(0, ‖estimate − l‖ − r), l the landmark nearest the true position. No landmarks: empty.
std::optional<double> Dclr(const std::vector<Eigen::Vector2d>& landmarks, const Eigen::Vector2d& truth,
                           const Eigen::Vector2d& estimate, double r);

struct ConvergenceOptions {
  double max_error_m = 5;         // the mean this close to the truth ...
  double max_variance_m2 = 10;    // ... with the posterior this tight ...
  int consecutive = 5;            // ... for this many ticks in a row
};

// Accumulates one run tick by tick and fills a record's metrics.
class RunMetrics {
 public:
  RunMetrics(std::vector<Eigen::Vector2d> landmarks, ConvergenceOptions convergence = {})
      : landmarks_(std::move(landmarks)), convergence_(convergence) {}

  void Add(double distance_m, const Eigen::Vector2d& truth, const Eigen::Vector2d& estimate, double variance_m2);

  // Distance driven when the convergence streak began; empty if it never held.
  std::optional<double> converge_m() const { return converge_m_; }

  // Fills ape/recall/dclr/variance (over the whole run, or after convergence when
  // `after_convergence`; then empty if it never converged), converge_m, distance and the trace.
  void Fill(bool after_convergence, RunRecord* record) const;

 private:
  struct Tick {
    TracePoint point;
    std::optional<double> recall[3], dclr[3];
  };
  std::vector<Eigen::Vector2d> landmarks_;
  ConvergenceOptions convergence_;
  std::vector<Tick> ticks_;
  int streak_ = 0;
  size_t streak_start_ = 0;
  std::optional<size_t> converged_at_;
  std::optional<double> converge_m_;
};

}  // namespace altpilot::eval

#endif  // ALTPILOT_CLIENTS_EVAL_METRICS_H_
