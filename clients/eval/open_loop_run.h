#ifndef ALTPILOT_CLIENTS_EVAL_OPEN_LOOP_RUN_H_
#define ALTPILOT_CLIENTS_EVAL_OPEN_LOOP_RUN_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "clients/eval/eval_types.h"
#include "clients/eval/run_backend.h"
#include "clients/eval/route_follower.h"
#include "clients/eval/scenarios.h"

// One open-loop localization run (Tables I, II, IV): the simulator's car follows the true route of
// a scenario (RouteFollower on the truth), every frame goes sim → perception → localization through
// `backend`, and only the estimate is scored. Mode kModeOpenLoop starts the filter around the true
// start (±1 m, ±0.1 rad); kModeGlobal starts it uniform over the map and scores convergence.
namespace altpilot::eval {

struct OpenLoopOptions {
  double dt_s = 0.2;
  FollowerOptions follower;
  int max_ticks = 0;  // 0: enough for the route at the follower's minimum speed, plus margin
  int particles = 0;  // 0: the localization service's default
};

// What a fleet evaluation (fleet_audit.h) adds to a run: the landmarks the car is given in place
// of the simulator's (a healed map), and the landmark audit's evidence and world it gathers.
struct RunExtras {
  const std::vector<v1::SessionLandmark>* landmarks = nullptr;  // null: the given map's
  bool audit = false;
  std::vector<v1::EvidenceBatch>* evidence = nullptr;  // with audit: every batch of the drive
  v1::ResetResponse* world = nullptr;                  // the simulator's answer to Reset
};

// The id the car's localization knows given landmark `index` of the simulator's Reset by.
std::string GivenLandmarkId(int index);

// `work_dir` receives the car's (given) map; it must be writable and unique to the run.
absl::StatusOr<RunRecord> RunOpenLoop(const RunSpec& spec, const Scenario& scenario, RunBackend& backend,
                                      const std::string& work_dir, const OpenLoopOptions& options = {},
                                      const RunExtras& extras = {});

}  // namespace altpilot::eval

#endif  // ALTPILOT_CLIENTS_EVAL_OPEN_LOOP_RUN_H_
