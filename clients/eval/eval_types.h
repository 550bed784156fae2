#ifndef ALTPILOT_CLIENTS_EVAL_EVAL_TYPES_H_
#define ALTPILOT_CLIENTS_EVAL_EVAL_TYPES_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

// What one evaluation run is and what it measured (../shared/DESIGN.md §5). The runner fills
// these; results.csv, tables.md and report.html are written from them alone.
namespace altpilot::eval {

// The three ways a run is driven.
inline constexpr const char* kModeOpenLoop = "open-loop";      // known start, the car follows the true route
inline constexpr const char* kModeGlobal = "global";           // open loop from a uniform (global) start
inline constexpr const char* kModeClosedLoop = "closed-loop";  // the car drives on its own estimate

inline constexpr const char* kNearIntersection = "near";  // goal within 30 m of an intersection
inline constexpr const char* kNotNearIntersection = "not near";

// What is varied: the map the car is given and the landmarks on it.
struct Condition {
  double noise_pct = 0;          // map scale corruption
  double fp_pct = 0;             // landmarks whose tag was replaced
  double fn_pct = 0;             // landmarks removed from the map
  double landmark_noise_m = 0;   // σ of landmark position noise
};

struct RunSpec {
  std::string map;     // file name of the map (no directory), as it appears in the tables
  std::string map_path;
  std::string method;  // deadreck | maplite | altpilot-l | altpilot
  std::string mode;    // kMode*
  Condition condition;
  int scenario = 0;    // index of the start/goal pair on this map
  uint64_t seed = 1;   // sensors, odometry, corruption and filter
};

// One tick of a run, in the frame of the map the car was given.
struct TracePoint {
  double distance_m = 0;          // driven (truth)
  double true_x = 0, true_y = 0;  // the truth put through the corruption transform
  double est_x = 0, est_y = 0;    // the filter's mean
  double error_m = 0;             // ‖est − true‖
  double sigma_m = 0;             // posterior spread: sqrt(position variance)
};

struct RunRecord {
  RunSpec spec;
  std::string goal_category;  // kNearIntersection | kNotNearIntersection
  double route_length_m = 0;
  double distance_m = 0;      // driven (truth)
  // Metrics; empty where a metric does not apply to the mode/method or could not be measured.
  std::optional<double> ape_m;                 // mean over the run (global: after convergence)
  std::optional<double> recall_at_1, recall_at_3, recall_at_5;  // means over the run
  std::optional<double> dclr_5_m, dclr_10_m, dclr_20_m;         // means over the run
  std::optional<double> variance_m2;           // mean posterior position variance
  std::optional<double> converge_m;            // global: driven until converged (empty: never)
  std::optional<double> reach_m;               // closed loop: final truth position → goal
  std::string state;                           // closed loop: ARRIVED / FAILED / ...
  std::string error;                           // the run could not be carried out (why)
  double wall_s = 0;
  std::vector<TracePoint> trace;               // kept for plots (may be subsampled)
};

}  // namespace altpilot::eval

#endif  // ALTPILOT_CLIENTS_EVAL_EVAL_TYPES_H_
