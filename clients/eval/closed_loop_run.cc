#include "clients/eval/closed_loop_run.h"

#include <cstdlib>
#include <iostream>
#include <sstream>

#include "clients/cli/mission_runner.h"
#include "clients/cli/stack.h"
#include "clients/eval/metrics.h"
#include "clients/eval/tick_sample.h"

namespace altpilot::eval {

absl::StatusOr<RunRecord> RunClosedLoop(const RunSpec& spec, const Scenario& scenario, const std::string& work_dir) {
  if (spec.mode != kModeClosedLoop) return absl::InvalidArgumentError("not a closed-loop run");
  cli::StackOptions so;
  so.store_path = ":memory:";
  so.import_landmarks = false;
  so.services.erase("goal_gateway");  // missions to points: no goals to resolve
  auto stack = cli::Stack::Start(so);
  if (!stack.ok()) return stack.status();
  cli::MissionSpec m;
  m.map_path = spec.map_path;
  m.goal_xy = scenario.goal;
  m.start_pose = scenario.start;
  m.method = spec.method;
  m.noise_pct = spec.condition.noise_pct;
  m.fp_pct = spec.condition.fp_pct;
  m.fn_pct = spec.condition.fn_pct;
  m.landmark_noise_m = spec.condition.landmark_noise_m;
  m.seed = spec.seed;
  // Time enough for the route at a crawl, not for wandering the town.
  m.max_sim_s = 120 + scenario.route_length_m / 2.0;
  m.work_dir = work_dir;
  // Scored tick by tick with the open-loop runs' definitions (no landmarks: Recall/DCLR are
  // open-loop metrics).
  RunMetrics metrics({});
  m.on_status = [&metrics](const v1::MissionStatus& st) {
    metrics.Add(MakeTickSample(st.estimate(), st.truth_pose(), st.truth_distance_m()));
  };
  // The mission's progress lines are not the evaluation's output; ALTPILOT_EVAL_TRACE=1 sends them
  // (state changes with their reasons) to stderr, and ALTPILOT_DRIVE_TRACE=1 adds a line per tick.
  std::ostringstream log;
  const bool trace = std::getenv("ALTPILOT_EVAL_TRACE") != nullptr;
  auto r = cli::RunMission(m, **stack, trace ? std::cerr : static_cast<std::ostream&>(log));
  (*stack)->Shutdown();
  if (!r.ok()) return r.status();
  RunRecord record;
  record.spec = spec;
  record.goal_category = scenario.goal_category;
  record.route_length_m = scenario.route_length_m;
  metrics.Fill(false, &record);
  record.trace.clear();  // the figures plot open-loop runs only
  record.distance_m = r->distance_m;
  record.reach_m = r->final_goal_error_m;
  record.collisions = r->collisions;
  record.state = r->state;
  record.reason = r->reason;
  record.wall_s = r->wall_s;
  return record;
}

}  // namespace altpilot::eval
