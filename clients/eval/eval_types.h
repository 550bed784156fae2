#ifndef ALTPILOT_CLIENTS_EVAL_EVAL_TYPES_H_
#define ALTPILOT_CLIENTS_EVAL_EVAL_TYPES_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

// What one evaluation run is and what it measured (docs/evaluation.md). The runner fills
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
  double warp_m = 0;             // amplitude of a smooth random displacement of the road network
};

struct RunSpec {
  std::string map;     // file name of the map (no directory), as it appears in the tables
  std::string map_path;
  std::string method;  // a localization method name (localization::MethodNames())
  std::string mode;    // kMode*
  Condition condition;
  int scenario = 0;    // index of the start/goal pair on this map
  uint64_t seed = 1;   // sensors, odometry, corruption and filter
  int index = -1;      // position in the evaluation's full run list (the same on every shard)
  // A fleet evaluation (--fleet-drives): "before" on the corrupted map, "healed" after the audited
  // drives; empty otherwise.
  std::string phase{};
  // The sensors' seed when it differs from `seed` (an audited drive through the same world).
  std::optional<uint64_t> drive_seed{};
};

// One tick of a run, in the frame of the map the car was given.
struct TracePoint {
  double distance_m = 0;          // driven (truth)
  double true_x = 0, true_y = 0;  // the truth put through the corruption transform
  double est_x = 0, est_y = 0;    // the filter's mean
  double error_m = 0;             // ‖est − true‖
  double sigma_m = 0;             // posterior spread: sqrt(position variance)
};
// Trace values are rounded to this many decimals when recorded, so that a record written to
// runs.jsonl and read back (eval merge) is bit-identical to the one in memory.
inline constexpr double kTraceResolution = 1000.0;

struct RunRecord {
  RunSpec spec;
  std::string goal_category;  // kNearIntersection | kNotNearIntersection
  double route_length_m = 0;
  double distance_m = 0;      // driven (truth)
  // Metrics; empty where a metric does not apply to the mode/method or could not be measured.
  std::optional<double> ape_m;                 // mean over the run (global: after convergence)
  std::optional<double> ape_median_m;          // median over the same ticks
  std::optional<double> max_error_m;           // largest error over the same ticks
  // Consistency over every tick: % of ticks with the truth inside the estimate's 95 % position
  // ellipse, and ticks the filter said LOCALIZED while more than 10 m from the truth.
  std::optional<double> inside_95_pct;
  std::optional<double> confident_wrong_ticks;
  bool went_lost = false;                      // health LOST at any tick
  std::optional<double> recall_at_1, recall_at_3, recall_at_5;  // means over the run
  std::optional<double> dclr_5_m, dclr_10_m, dclr_20_m;         // means over the run
  std::optional<double> truth_dclr_10_m;       // DCLR(10) of the truth itself: the landmark spacing
  std::optional<double> variance_m2;           // mean posterior position variance
  // Convergence (metrics.h ConvergenceOptions, every mode): converged 0/1, and the distance driven
  // when it did (empty: never; censored at distance_m).
  std::optional<bool> converged;
  std::optional<double> converge_m;
  std::optional<double> reach_m;               // closed loop: final truth position → goal
  std::optional<double> collisions;            // closed loop: the vehicle's collision sensor's count
  std::string state;                           // closed loop: ARRIVED / FAILED / ...
  std::string reason;                          // closed loop: why the mission ended (the pilot's words)
  std::string error;                           // the run could not be carried out (why)
  double wall_s = 0;
  std::vector<TracePoint> trace;               // kept for plots (may be subsampled)
};

}  // namespace altpilot::eval

#endif  // ALTPILOT_CLIENTS_EVAL_EVAL_TYPES_H_
