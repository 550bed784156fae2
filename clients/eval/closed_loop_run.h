#ifndef ALTPILOT_CLIENTS_EVAL_CLOSED_LOOP_RUN_H_
#define ALTPILOT_CLIENTS_EVAL_CLOSED_LOOP_RUN_H_

#include <string>

#include "absl/status/statusor.h"
#include "clients/eval/eval_types.h"
#include "clients/eval/scenarios.h"

// One closed-loop run (Table III): the car drives to the scenario's goal on its own estimate
// through every service over gRPC (a fresh cli::Stack per run, so no landmark of another run is in
// its store), from a known start; reach_m is the truth's distance to the goal when the pilot ends
// the mission (ARRIVED or FAILED), in the frame of the map the car was given.
namespace altpilot::eval {

absl::StatusOr<RunRecord> RunClosedLoop(const RunSpec& spec, const Scenario& scenario, const std::string& work_dir);

}  // namespace altpilot::eval

#endif  // ALTPILOT_CLIENTS_EVAL_CLOSED_LOOP_RUN_H_
