#ifndef ALTPILOT_CLIENTS_CLI_MISSION_RUNNER_H_
#define ALTPILOT_CLIENTS_CLI_MISSION_RUNNER_H_

#include <cstdint>
#include <functional>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "absl/status/statusor.h"
#include "altpilot/v1/pilot.pb.h"
#include "clients/cli/stack.h"
#include "common/geo/geodesy.h"
#include "common/geo/se2.h"
#include "nlohmann/json.hpp"

// One mission in simulation, through the services over gRPC: the simulator is reset on the true
// map, the map service is given the (optionally corrupted) map the simulator writes, the pilot
// drives from a start to a goal, and the truth is used only to score the run afterwards.
namespace altpilot::cli {

struct MissionSpec {
  std::string map_path;
  std::optional<Eigen::Vector2d> goal_xy;      // map frame of `map_path`
  std::optional<geo::LatLon> goal_latlon;
  std::optional<geo::LatLon> start_latlon;     // default: a seeded road pose ≥ min_route_m from the goal
  std::optional<geo::Pose2> start_pose;        // map frame of `map_path`, on a road (instead of start_latlon)
  double min_route_m = 300;
  std::string method = "altpilot";
  double noise_pct = 0;                        // map scale corruption
  double fp_pct = 0, fn_pct = 0;               // false positive / negative landmarks
  double landmark_noise_m = 0;                 // σ of landmark position noise
  // The simulator's oracle world: the map is the world, near-oracle camera features, odometry
  // drifting in scale and heading only (plumbing tests of the services, not measurements).
  bool oracle_world = false;
  uint64_t seed = 1;
  bool global_start = false;
  int particles = 0;                           // 0: the localization default
  double max_sim_s = 600;
  double reach_radius_m = 2.0;                 // `reached`: ARRIVED and the truth this close to the goal
  std::string work_dir;                        // the given map goes here (default: a temp dir)
  // Starts the mission instead of the pilot's StartMission (the demo submits a sentence to the
  // goal gateway): gets the request RunMission prepared (options set; the goal set when the spec
  // has one) and returns the pilot's first status. With it the spec needs a start but no goal.
  std::function<absl::StatusOr<v1::MissionStatus>(const v1::StartMissionRequest&)> start_mission;
  // Record the drive as MCAP here (clients/cli/drive_recorder.h; empty: no recording), with these
  // localization overrides ("key=value" below localization.) noted for `altpilot replay`.
  std::string record_path;
  std::vector<std::string> localization_overrides;
  // Called with every status of the mission that carries the truth (tick > 0), e.g. to score it.
  std::function<void(const v1::MissionStatus&)> on_status;
};

// The localization settings of the oracle world (MissionSpec::oracle_world), as config overrides:
// the filter as it was built for near-oracle camera features and a map that is the world: their
// detection thresholds, Algorithm 1's landmark term with every frame counted, the uncapped ESDF
// and visibility in the particle's scaled frame, the frame-streak innovation test and global
// recovery at once (the mixture, the evidence length, the ESDF cap, map-scale visibility, the
// sequential test's rates and the local recovery model the realistic world;
// docs/localization.md). The closed-loop plumbing tests drive on it.
std::vector<std::string> OracleWorldOverrides();

// The localization ones of `key=value` config overrides, without their "localization." prefix.
std::vector<std::string> LocalizationOverrides(const std::vector<std::string>& overrides);

struct MissionResult {
  std::string state, reason;
  bool reached = false;
  double final_goal_error_m = 0, ape_mean_m = 0, distance_m = 0, route_length_m = 0;
  double converged_after_m = -1;  // driven (truth) until median-free convergence test first passed
  uint64_t ticks = 0;
  uint32_t collisions = 0;  // the vehicle's collision sensor (MissionStatus.collisions)
  double sim_s = 0, wall_s = 0;
  geo::Pose2 start;
  Eigen::Vector2d goal = Eigen::Vector2d::Zero();
  nlohmann::json latency;  // per stage: p50, p90, p99, max (ms)
  uint64_t recorded_messages = 0;  // with MissionSpec::record_path
  nlohmann::json ToJson() const;
};

// The drive's localization scores, tick by tick (shared by RunMission and `altpilot replay`): the
// mean position error against the truth, and where the convergence test (position variance
// < 10 m² and the particles' median within 5 m of the truth) first passed.
class EstimateScore {
 public:
  void Add(const v1::PoseEstimate& estimate, const v1::Pose2& truth, double truth_distance_m);
  double ape_mean_m() const { return n_ > 0 ? sum_ / n_ : 0; }
  double converged_after_m() const { return converged_after_m_; }
  int ticks() const { return n_; }

 private:
  double sum_ = 0;
  int n_ = 0;
  double converged_after_m_ = -1;
};

// Picks the start, resets the simulator, loads the map service, runs the mission on `stack`'s
// pilot and scores it. Progress lines go to `log`. INVALID_ARGUMENT for a goal/start off the map
// or unreachable (with the distance), UNAVAILABLE when a service does not answer.
absl::StatusOr<MissionResult> RunMission(const MissionSpec& spec, Stack& stack, std::ostream& log);

}  // namespace altpilot::cli

#endif  // ALTPILOT_CLIENTS_CLI_MISSION_RUNNER_H_
