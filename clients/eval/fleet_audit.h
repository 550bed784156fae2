#ifndef ALTPILOT_CLIENTS_EVAL_FLEET_AUDIT_H_
#define ALTPILOT_CLIENTS_EVAL_FLEET_AUDIT_H_

#include <map>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "altpilot/v1/localization.pb.h"
#include "altpilot/v1/sim.pb.h"
#include "clients/eval/eval_types.h"
#include "clients/eval/open_loop_run.h"
#include "clients/eval/run_backend.h"
#include "clients/eval/scenarios.h"
#include "services/map/landmark_audit.h"

// The map that heals, evaluated (`altpilot eval … --fleet-drives K`, docs/landmark_audit.md): K
// audited drives through one corrupted world, the landmark audit over their evidence (the map
// service's own aggregate), every finding applied (the evaluation's auto-apply policy), and the
// findings scored against the corruption the simulator knows.
namespace altpilot::eval {

// Precision and recall of one kind of finding.
struct FindingScore {
  int proposed = 0;  // findings made
  int correct = 0;   // of those, right about the world
  int relevant = 0;  // errors of this kind the fleet passed (within 20 m of a drive)
  int recalled = 0;  // of those, found
};

struct FleetOutcome {
  std::vector<v1::SessionLandmark> healed;  // the given landmarks with the findings applied
  std::map<map::FindingKind, FindingScore> scores;
  std::vector<map::Finding> findings;
  int drives = 0;
  int evidence_batches = 0;
};

// `world`: the run whose world (map, condition, seed) the fleet drives; drive k follows
// scenarios[k % size] from a known start with ALT-Pilot and its own sensor seed.
absl::StatusOr<FleetOutcome> RunFleet(const RunSpec& world, const std::vector<Scenario>& scenarios, int drives,
                                      RunBackend& backend, const std::string& work_dir,
                                      const OpenLoopOptions& options, const map::AuditOptions& audit = {});

// The scoring alone, given the simulator's world and the fleet's truth trajectories (given map
// frame): what RunFleet does after the drives. Findings name given landmarks by GivenLandmarkId.
FleetOutcome ScoreFindings(const v1::ResetResponse& world, const std::vector<map::Finding>& findings,
                           const std::vector<std::pair<double, double>>& driven, const geo::MapProjection& frame);

// What the fleet phase of an evaluation found, over its worlds.
struct FleetReport {
  std::map<std::string, std::map<map::FindingKind, FindingScore>> by_map;  // by map file name
  std::map<std::string, std::map<map::FindingKind, int>> applied;          // findings applied, by map
  int worlds = 0, drives = 0, evidence_batches = 0;
  std::vector<std::string> errors;  // worlds whose fleet could not be run (their healed runs fail)
};

// findings.csv: map, kind, proposed, correct, precision, recall (one row per map and kind; empty
// precision / recall where nothing was proposed / nothing was there to find).
std::string FindingsCsv(const std::map<std::string, std::map<map::FindingKind, FindingScore>>& by_map);

}  // namespace altpilot::eval

#endif  // ALTPILOT_CLIENTS_EVAL_FLEET_AUDIT_H_
