#ifndef ALTPILOT_CLIENTS_EVAL_METRICS_H_
#define ALTPILOT_CLIENTS_EVAL_METRICS_H_

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "clients/eval/eval_types.h"

// The metrics of docs/evaluation.md as pure functions, and their accumulation over one run.
// Everything is in the frame of the map the car was given (the truth put through the same
// corruption that moves the road network).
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

// χ²(2 degrees of freedom) at 95 %: the squared Mahalanobis radius of a 2-D 95 % ellipse.
inline constexpr double kChi2Two95 = 5.991;

// Whether `truth` lies inside the 95 % ellipse of a Gaussian (mean, 2×2 covariance): squared
// Mahalanobis distance ≤ kChi2Two95. A covariance that is not positive definite is regularized
// by 1e-9 m² on the diagonal (a point estimate contains only itself).
bool InsideEllipse95(const Eigen::Vector2d& truth, const Eigen::Vector2d& mean, const Eigen::Matrix2d& covariance);

// The paper's convergence: the particles' median within max_error_m of the truth and the position
// variance below max_variance_m2, never before min_updates filter updates and min_distance_m
// driven since the start (a first-update collapse onto a lucky pose is not convergence). The
// same definition in every mode.
struct ConvergenceOptions {
  double max_error_m = 5;
  double max_variance_m2 = 10;
  uint64_t min_updates = 5;
  double min_distance_m = 10;
};

// Confidently wrong: the filter says LOCALIZED while this far (m) from the truth.
inline constexpr double kConfidentWrongM = 10;

enum class Health { kOther, kLocalized, kLost };

// One tick of a run as the metrics see it.
struct TickSample {
  double distance_m = 0;                       // driven since the start (truth)
  Eigen::Vector2d truth = Eigen::Vector2d::Zero();
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();  // the estimate scored by APE, Recall and DCLR
  std::optional<Eigen::Vector2d> median;       // component-wise particle median; empty: the mean
  std::optional<Eigen::Matrix2d> covariance;   // position covariance; empty: variance/2 isotropic
  double variance_m2 = 0;                      // position variance (trace of the covariance)
  uint64_t updates = 0;                        // filter updates so far
  Health health = Health::kOther;
};

// Accumulates one run tick by tick and fills a record's metrics. `landmarks`: the world's
// landmark objects in the given map's frame (Recall@K, DCLR); empty: those metrics stay empty.
class RunMetrics {
 public:
  explicit RunMetrics(std::vector<Eigen::Vector2d> landmarks, ConvergenceOptions convergence = {})
      : landmarks_(std::move(landmarks)), convergence_(convergence) {}

  void Add(const TickSample& sample);

  // Distance driven when the run converged; empty if it never did.
  std::optional<double> converge_m() const { return converge_m_; }

  // Fills ape/ape_median/max_error/recall/dclr/variance (over the whole run, or from convergence
  // on when `after_convergence`; then empty if it never converged), the consistency metrics and
  // went_lost (every tick), converged/converge_m, distance and the trace.
  void Fill(bool after_convergence, RunRecord* record) const;

 private:
  struct Tick {
    TracePoint point;
    std::optional<double> recall[3], dclr[3], truth_dclr_10;
  };
  std::vector<Eigen::Vector2d> landmarks_;
  ConvergenceOptions convergence_;
  std::vector<Tick> ticks_;
  int inside_95_ = 0;
  int confident_wrong_ = 0;
  bool went_lost_ = false;
  std::optional<size_t> converged_at_;
  std::optional<double> converge_m_;
};

}  // namespace altpilot::eval

#endif  // ALTPILOT_CLIENTS_EVAL_METRICS_H_
