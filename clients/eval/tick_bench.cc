#include "clients/eval/tick_bench.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>
#include <vector>

#include "absl/strings/str_cat.h"
#include "clients/eval/route_follower.h"
#include "clients/eval/run_backend.h"
#include "clients/eval/scenarios.h"
#include "services/map/road_map.h"

namespace altpilot::eval {
namespace {

using Clock = std::chrono::steady_clock;

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const size_t lo = static_cast<size_t>(pos);
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - lo) * (v[hi] - v[lo]);
}

const char* const kStages[] = {"vehicle", "perception", "localization", "planner", "tick"};

struct Side {
  std::map<std::string, std::vector<double>> ms;     // per stage, per tick
  std::map<std::string, std::vector<double>> bytes;  // request + response per stage, per tick
  double wall_s = 0;
  double sim_s = 0;
};

// One drive of `ticks` through `backend`: the same requests whichever backend it is.
absl::StatusOr<Side> Drive(RunBackend& backend, const TickBenchOptions& o, const Scenario& scenario,
                           const std::string& work_dir) {
  v1::ResetRequest reset;
  reset.set_map_path(o.map_path);
  reset.mutable_start_pose()->set_x(scenario.start.x());
  reset.mutable_start_pose()->set_y(scenario.start.y());
  reset.mutable_start_pose()->set_theta(scenario.start.theta());
  reset.set_seed(o.seed);
  reset.add_points()->set_x(scenario.goal.x());
  reset.mutable_points(0)->set_y(scenario.goal.y());
  reset.set_given_map_dir(work_dir);
  v1::ResetResponse world;
  if (auto s = backend.Reset(reset, &world); !s.ok()) return s;
  if (auto s = backend.LoadMap(world.given_osm_path()); !s.ok()) return s;
  v1::InitializeRequest init;
  init.mutable_config()->set_method("altpilot");
  init.mutable_config()->mutable_filter()->set_seed(o.seed);
  init.mutable_config()->mutable_filter()->set_particles(static_cast<uint32_t>(o.particles));
  init.mutable_config()->set_use_given_landmarks(true);
  for (int i = 0; i < world.given_landmarks_size(); ++i) {
    auto* l = init.mutable_config()->add_landmarks();
    l->set_id(absl::StrCat("lm-", i));
    *l->mutable_position_map() = world.given_landmarks(i).position();
    l->set_tag(world.given_landmarks(i).tag());
  }
  *init.mutable_around()->mutable_pose() = world.start_pose_given();
  for (double v : {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.01}) init.mutable_around()->add_covariance(v);
  v1::PoseEstimate estimate;
  if (auto s = backend.Initialize(init, &estimate); !s.ok()) return s;
  v1::PlanRouteRequest route_req;
  *route_req.mutable_start() = world.start_pose_given();
  if (world.points_given_size() != 1) return absl::InternalError("tick bench: the goal was not mapped onto the car's map");
  *route_req.mutable_goal_xy() = world.points_given(0);
  v1::Route route;
  if (auto s = backend.PlanRoute(route_req, &route); !s.ok()) return s;
  v1::Truth truth;
  if (auto s = backend.GetTruth(&truth); !s.ok()) return s;

  RouteFollower follower(scenario.route);
  Side side;
  const auto wall0 = Clock::now();
  for (int tick = 0; tick < o.ticks; ++tick) {
    const auto& tp = truth.pose();
    const DriveCommand c = follower.Command(geo::Pose2(tp.x(), tp.y(), tp.theta()), truth.speed_m_s());
    v1::StepRequest step;
    step.mutable_command()->set_steer(c.steer);
    step.mutable_command()->set_throttle(c.throttle);
    step.mutable_command()->set_brake(c.brake);
    step.set_dt_s(o.dt_s);
    const auto t0 = Clock::now();
    v1::ProcessRequest perceive;
    if (auto s = backend.Step(step, perceive.mutable_frame()); !s.ok()) return s;
    const auto t1 = Clock::now();
    *perceive.mutable_landmarks() = estimate.landmark_queries();
    perceive.set_ground_samples(estimate.ground_samples());
    v1::UpdateRequest update;
    if (auto s = backend.Process(perceive, update.mutable_perception()); !s.ok()) return s;
    const auto t2 = Clock::now();
    update.set_session_id(estimate.session_id());
    *update.mutable_odometry_delta() = perceive.frame().odometry_delta();
    update.set_time_s(perceive.frame().time_s());
    update.set_wheel_speed_m_s(perceive.frame().speed_m_s());
    if (auto s = backend.Update(update, &estimate); !s.ok()) return s;
    const auto t3 = Clock::now();
    v1::PlanRequest plan;
    plan.set_route_id(route.route_id());
    *plan.mutable_pose() = estimate.pose();
    plan.set_speed_m_s(perceive.frame().speed_m_s());
    *plan.mutable_esdf() = update.perception().esdf();
    plan.set_dt_s(tick == 0 ? 0.0 : o.dt_s);
    v1::PlanResponse planned;
    if (auto s = backend.Plan(plan, &planned); !s.ok()) return s;
    const auto t4 = Clock::now();
    auto ms = [](Clock::time_point a, Clock::time_point b) {
      return std::chrono::duration<double, std::milli>(b - a).count();
    };
    side.ms["vehicle"].push_back(ms(t0, t1));
    side.ms["perception"].push_back(ms(t1, t2));
    side.ms["localization"].push_back(ms(t2, t3));
    side.ms["planner"].push_back(ms(t3, t4));
    side.ms["tick"].push_back(ms(t0, t4));
    // What crosses the wire between the services (protobuf bytes; framing left out).
    const double vehicle = static_cast<double>(step.ByteSizeLong() + perceive.frame().ByteSizeLong());
    const double perception = static_cast<double>(perceive.ByteSizeLong() + update.perception().ByteSizeLong());
    const double localization = static_cast<double>(update.ByteSizeLong() + estimate.ByteSizeLong());
    const double planner = static_cast<double>(plan.ByteSizeLong() + planned.ByteSizeLong());
    side.bytes["vehicle"].push_back(vehicle);
    side.bytes["perception"].push_back(perception);
    side.bytes["localization"].push_back(localization);
    side.bytes["planner"].push_back(planner);
    side.bytes["total"].push_back(vehicle + perception + localization + planner);
    side.sim_s += o.dt_s;
    if (auto s = backend.GetTruth(&truth); !s.ok()) return s;
  }
  side.wall_s = std::chrono::duration<double>(Clock::now() - wall0).count();
  return side;
}

nlohmann::json Stages(const Side& side) {
  nlohmann::json j = nlohmann::json::object();
  for (const char* stage : kStages) {
    const std::vector<double>& v = side.ms.at(stage);
    j[stage] = {{"p50", Quantile(v, 0.5)}, {"p90", Quantile(v, 0.9)}, {"p99", Quantile(v, 0.99)},
                {"max", Quantile(v, 1.0)}};
  }
  return j;
}

}  // namespace

absl::StatusOr<nlohmann::json> RunTickBench(const TickBenchOptions& o) {
  if (o.map_path.empty()) return absl::InvalidArgumentError("tick bench: a map is required");
  if (o.ticks < 10 || o.ticks > 100000) return absl::InvalidArgumentError("tick bench: ticks must be in [10, 100000]");
  if (o.particles < 1 || o.particles > 1000000) {
    return absl::InvalidArgumentError("tick bench: particles must be in [1, 1000000]");
  }
  auto map = map::RoadMap::Load(o.map_path);
  if (!map.ok()) return map.status();
  ScenarioOptions so;
  so.min_route_m = 150;
  so.max_route_m = 3000;
  so.min_intersections = 1;
  auto scenarios = MakeScenarios(*map, 1, o.seed, so);
  if (!scenarios.ok()) return scenarios.status();
  const std::string dir =
      (std::filesystem::temp_directory_path() / absl::StrCat("altpilot-tick-bench-", getpid())).string();
  std::filesystem::create_directories(dir + "/in_process");
  std::filesystem::create_directories(dir + "/grpc");
  struct Cleanup {
    std::string dir;
    ~Cleanup() {
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
    }
  } cleanup{dir};
  auto in_process = MakeInProcessBackend();
  if (!in_process.ok()) return in_process.status();
  auto local = Drive(**in_process, o, (*scenarios)[0], dir + "/in_process");
  if (!local.ok()) return local.status();
  auto grpc = MakeGrpcBackend();
  if (!grpc.ok()) return grpc.status();
  auto remote = Drive(**grpc, o, (*scenarios)[0], dir + "/grpc");
  if (!remote.ok()) return remote.status();
  nlohmann::json j;
  j["map"] = o.map_path;
  j["ticks"] = o.ticks;
  j["particles"] = o.particles;
  j["in_process"] = Stages(*local);
  j["grpc"] = Stages(*remote);
  nlohmann::json bytes = nlohmann::json::object();
  for (const auto& [stage, v] : remote->bytes) bytes[stage] = Quantile(v, 0.5);
  j["bytes_per_tick"] = bytes;
  j["sim_to_wall_in_process"] = local->wall_s > 0 ? local->sim_s / local->wall_s : 0.0;
  j["sim_to_wall_grpc"] = remote->wall_s > 0 ? remote->sim_s / remote->wall_s : 0.0;
  j["speedup_in_process"] = Quantile(remote->ms.at("tick"), 0.5) / std::max(1e-9, Quantile(local->ms.at("tick"), 0.5));
  return j;
}

}  // namespace altpilot::eval
