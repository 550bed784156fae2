#include "clients/cli/mission_runner.h"

#include "clients/cli/drive_recorder.h"

#include <algorithm>
#include <cstdlib>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <map>
#include <sstream>
#include <unistd.h>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "altpilot/v1/map.grpc.pb.h"
#include "altpilot/v1/pilot.grpc.pb.h"
#include "altpilot/v1/sim.grpc.pb.h"
#include "common/rpc/client.h"
#include "common/rpc/status.h"
#include "services/map/road_map.h"
#include "services/planner/route_planner.h"

namespace altpilot::cli {

std::vector<std::string> OracleWorldOverrides() {
  return {"localization.observation.agreement_min_similarity=0.7", "localization.observation.miss_penalty=0.1",
          "localization.filter.innovation_precision=0.9", "localization.filter.innovation_chance=0.05",
          "localization.observation.mixture_landmarks=false", "localization.observation.evidence_length_m=0",
          "localization.filter.sequential_innovation=false", "localization.filter.recovery_global_after_m=0",
          "localization.observation.esdf_road_cap_m=0", "localization.observation.scale_free_visibility=false",
          "localization.observation.shared_sensor_scale=false"};
}

std::vector<std::string> LocalizationOverrides(const std::vector<std::string>& overrides) {
  std::vector<std::string> out;
  constexpr std::string_view kPrefix = "localization.";
  for (const std::string& o : overrides) {
    if (o.compare(0, kPrefix.size(), kPrefix) == 0) out.push_back(o.substr(kPrefix.size()));
  }
  return out;
}

namespace {

using std::chrono::milliseconds;

constexpr double kMaxSnapM = 30.0;

// A pose on the road near `p`, heading in a legal direction (the first one).
absl::StatusOr<geo::Pose2> OnRoad(const map::RoadMap& m, const Eigen::Vector2d& p, const char* what) {
  auto rp = m.index().Nearest(p);
  if (!rp || rp->distance_m > kMaxSnapM) {
    return absl::InvalidArgumentError(absl::StrCat(what, " (", p.x(), ", ", p.y(), ") is ",
                                                   rp ? rp->distance_m : 1e9, " m from the nearest road (at most ",
                                                   kMaxSnapM, " m)"));
  }
  const map::RoadEdge& e = m.graph().edges[rp->edge];
  return geo::Pose2(rp->point, e.forward ? rp->heading : rp->heading + M_PI);
}

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5))];
}

std::string StateName(v1::MissionState s) {
  std::string n = v1::MissionState_Name(s);
  const std::string prefix = "MISSION_STATE_";
  return n.rfind(prefix, 0) == 0 ? n.substr(prefix.size()) : n;
}

// The display subsample grouped greedily (within 10 m and 1 rad of a group's first pose), the
// three largest groups as "share@distance-to-truth/heading-difference": what a trace needs to see
// which hypotheses a global start keeps alive.
std::string ClusterSummary(const v1::PoseEstimate& e, const v1::Pose2& truth) {
  const auto& ps = e.particles();
  std::vector<int> group(ps.size(), -1);
  std::vector<std::pair<int, int>> sizes;  // (count, first member)
  for (int i = 0; i < ps.size(); ++i) {
    if (group[i] >= 0) continue;
    int n = 0;
    for (int j = i; j < ps.size(); ++j) {
      if (group[j] >= 0) continue;
      const double dth = std::remainder(ps[j].theta() - ps[i].theta(), 2 * M_PI);
      if (std::hypot(ps[j].x() - ps[i].x(), ps[j].y() - ps[i].y()) < 10.0 && std::abs(dth) < 1.0) {
        group[j] = i;
        ++n;
      }
    }
    sizes.push_back({n, i});
  }
  std::sort(sizes.begin(), sizes.end(), std::greater<>());
  std::ostringstream out;
  out << "[";
  for (size_t k = 0; k < sizes.size() && k < 3; ++k) {
    const auto& p = ps[sizes[k].second];
    out << (k ? " " : "") << std::setprecision(2) << static_cast<double>(sizes[k].first) / ps.size() << "@"
        << std::setprecision(4) << std::hypot(p.x() - truth.x(), p.y() - truth.y()) << "/"
        << std::setprecision(2) << std::remainder(p.theta() - truth.theta(), 2 * M_PI);
  }
  out << "]";
  return out.str();
}

}  // namespace

nlohmann::json MissionResult::ToJson() const {
  nlohmann::json j;
  j["state"] = state;
  j["reason"] = reason;
  j["reached"] = reached;
  j["final_goal_error_m"] = final_goal_error_m;
  j["ape_mean_m"] = ape_mean_m;
  j["distance_m"] = distance_m;
  j["route_length_m"] = route_length_m;
  j["converged_after_m"] = converged_after_m < 0 ? nlohmann::json(nullptr) : nlohmann::json(converged_after_m);
  j["ticks"] = ticks;
  j["collisions"] = collisions;
  j["sim_s"] = sim_s;
  j["wall_s"] = wall_s;
  j["sim_to_wall"] = wall_s > 0 ? sim_s / wall_s : 0.0;
  j["start"] = {start.x(), start.y(), start.theta()};
  j["goal"] = {goal.x(), goal.y()};
  j["latency_ms"] = latency;
  return j;
}

void EstimateScore::Add(const v1::PoseEstimate& estimate, const v1::Pose2& truth, double truth_distance_m) {
  const auto& e = estimate.pose().pose();
  sum_ += std::hypot(e.x() - truth.x(), e.y() - truth.y());
  ++n_;
  if (converged_after_m_ < 0 && estimate.position_variance_m2() < 10.0) {
    std::vector<double> d;
    for (const auto& p : estimate.particles()) d.push_back(std::hypot(p.x() - truth.x(), p.y() - truth.y()));
    if (!d.empty() && Percentile(d, 0.5) < 5.0) converged_after_m_ = truth_distance_m;
  }
}

absl::StatusOr<MissionResult> RunMission(const MissionSpec& spec, Stack& stack, std::ostream& log) {
  const auto wall0 = std::chrono::steady_clock::now();
  auto loaded = map::RoadMap::Load(spec.map_path);
  if (!loaded.ok()) return loaded.status();
  const map::RoadMap& m = **loaded;
  MissionResult r;

  // The goal and the start, on the true map.
  std::optional<Eigen::Vector2d> goal;
  if (spec.goal_xy) {
    goal = *spec.goal_xy;
  } else if (spec.goal_latlon) {
    auto xy = m.projection().ToMapChecked(*spec.goal_latlon);
    if (!xy.ok()) return xy.status();
    goal = *xy;
  } else if (!spec.start_mission) {
    return absl::InvalidArgumentError("give a goal: --goal-latlon LAT,LON or --goal-xy X,Y");
  } else if (!spec.start_pose && !spec.start_latlon) {
    return absl::InvalidArgumentError("a mission whose goal is chosen when it starts needs a start");
  }
  if (goal) {
    if (auto g = OnRoad(m, *goal, "the goal"); !g.ok()) return g.status();
  }
  planner::RoutePlannerOptions route_options;
  route_options.uturn_at_dead_ends = false;  // as the planner service: the car drives forward only
  auto routes = planner::RoutePlanner::Create(*loaded, route_options);
  if (!routes.ok()) return routes.status();
  const auto reachable = [&](const geo::Pose2& from) -> absl::Status {
    if (goal && !routes->PlanRoute(from, *goal).ok()) {
      return absl::InvalidArgumentError("the goal cannot be reached from the start on this road network");
    }
    return absl::OkStatus();
  };
  geo::Pose2 start;
  if (spec.start_pose) {
    start = *spec.start_pose;
    if (auto s = reachable(start); !s.ok()) return s;
  } else if (spec.start_latlon) {
    auto xy = m.projection().ToMapChecked(*spec.start_latlon);
    if (!xy.ok()) return xy.status();
    auto s = OnRoad(m, *xy, "the start");
    if (!s.ok()) return s.status();
    start = *s;
    if (auto st = reachable(start); !st.ok()) return st;
  } else {
    // A seeded road pose with at least min_route_m of route to the goal (else the longest found).
    double best = -1;
    for (const geo::Pose2& p : m.SamplePoses(200, spec.seed, false)) {
      auto route = routes->PlanRoute(p, *goal);
      if (!route.ok() || route->length_m <= best) continue;
      best = route->length_m;
      start = p;
      if (best >= spec.min_route_m) break;
    }
    if (best < 0) return absl::InvalidArgumentError("no road pose on this map has a route to the goal");
    if (best < spec.min_route_m) log << "note     the longest route to the goal found is " << best << " m\n";
    // On the centerline, so the car starts where a driver would.
    auto s = OnRoad(m, start.translation(), "the start");
    if (s.ok() && std::cos(s->theta() - start.theta()) > 0) start = geo::Pose2(s->translation(), start.theta());
  }
  r.start = start;

  // The simulator on the true map, and the given map for the car's map service.
  std::string dir = spec.work_dir;
  if (dir.empty()) {
    dir = (std::filesystem::temp_directory_path() / absl::StrCat("altpilot-mission-", getpid(), "-", spec.seed)).string();
  }
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return absl::PermissionDeniedError(absl::StrCat("cannot create ", dir, ": ", ec.message()));
  auto sim_rpc = v1::SimService::NewStub(rpc::MakeChannel(stack.sim()));
  v1::ResetRequest reset;
  reset.set_map_path(spec.map_path);
  reset.mutable_start_pose()->set_x(start.x());
  reset.mutable_start_pose()->set_y(start.y());
  reset.mutable_start_pose()->set_theta(start.theta());
  reset.set_seed(spec.seed);
  reset.mutable_corruption()->set_scale_pct(spec.noise_pct);
  reset.mutable_corruption()->set_false_positive_pct(spec.fp_pct);
  reset.mutable_corruption()->set_false_negative_pct(spec.fn_pct);
  reset.mutable_corruption()->set_landmark_noise_sigma_m(spec.landmark_noise_m);
  reset.set_given_map_dir(dir);
  if (spec.oracle_world) {
    reset.mutable_corruption()->set_oracle_map(true);
    reset.set_oracle_features(true);
    v1::OdometrySettings* od = reset.mutable_odometry();
    od->set_yaw_scale_sigma(0);
    od->set_yaw_noise_rad_per_sqrt_rad(0);
    od->set_slip_per_m_s(0);
    od->set_lateral_slip_s(0);
    od->set_speed_bias_sigma(0);
    od->set_speed_noise_m_s(0);
    od->set_failure_rate_per_km(0);
  }
  // The goal is put through the corruption that moves the truth by the simulator itself (scale,
  // warp and the given map's frame shift): answered in points_given.
  if (goal) {
    reset.add_points()->set_x(goal->x());
    reset.mutable_points(0)->set_y(goal->y());
  }
  v1::ResetResponse world;
  auto ctx = rpc::MakeClientContext(milliseconds(120000));
  if (auto s = rpc::FromGrpcStatus(sim_rpc->Reset(ctx.get(), reset, &world), "sim service"); !s.ok()) return s;
  log << "sim      world with " << world.landmark_objects() << " landmark objects (" << world.build_ms()
      << " ms); the car's map: " << world.given_osm_path() << "\n";

  auto map_rpc = v1::MapService::NewStub(rpc::MakeChannel(stack.map()));
  v1::LoadMapRequest load;
  load.set_path(world.given_osm_path());
  v1::MapInfo info;
  ctx = rpc::MakeClientContext(milliseconds(120000));
  if (auto s = rpc::FromGrpcStatus(map_rpc->LoadMap(ctx.get(), load, &info), "map service"); !s.ok()) return s;
  std::ifstream in(world.given_landmarks_path());
  std::stringstream geojson;
  geojson << in.rdbuf();
  v1::ImportGeoJsonRequest import;
  import.set_geojson(geojson.str());
  v1::ImportGeoJsonResponse imported;
  ctx = rpc::MakeClientContext(milliseconds(60000));
  if (auto s = rpc::FromGrpcStatus(map_rpc->ImportGeoJson(ctx.get(), import, &imported), "map service"); !s.ok()) return s;
  log << "map      " << info.road_km() << " km of road, " << imported.created() + imported.updated()
      << " landmarks\n";

  // Everything the car is told is in the given map's frame.
  v1::StartMissionRequest mission;
  if (goal) {
    if (world.points_given_size() != 1) {
      return absl::InternalError("the simulator did not map the goal onto the given map (points_given)");
    }
    const Eigen::Vector2d goal_given(world.points_given(0).x(), world.points_given(0).y());
    r.goal = goal_given;
    mission.mutable_goal()->mutable_xy()->set_x(goal_given.x());
    mission.mutable_goal()->mutable_xy()->set_y(goal_given.y());
  }
  v1::MissionOptions* o = mission.mutable_options();
  o->set_method(spec.method);
  o->set_global_start(spec.global_start);
  o->set_report_truth(true);
  o->set_seed(spec.seed);
  o->set_max_sim_s(spec.max_sim_s);
  if (spec.particles > 0) o->set_particles(static_cast<uint32_t>(spec.particles));
  if (!spec.global_start) {
    const v1::Pose2& s = world.start_pose_given();
    o->mutable_start()->mutable_pose()->set_x(s.x());
    o->mutable_start()->mutable_pose()->set_y(s.y());
    o->mutable_start()->mutable_pose()->set_theta(s.theta());
    for (double v : {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.01}) o->mutable_start()->add_covariance(v);
  }

  std::shared_ptr<DriveRecorder> recorder;  // shared with the pilot's observer (its mission thread)
  if (!spec.record_path.empty()) {
    pilot::server::Pilot* pilot = stack.pilot_instance();
    if (pilot == nullptr) return absl::FailedPreconditionError("--record needs the pilot to run in this process");
    RecordingInfo rec;
    rec.given_map_path = world.given_osm_path();
    v1::ListLandmarksRequest list;
    ctx = rpc::MakeClientContext(milliseconds(60000));
    if (auto s = rpc::FromGrpcStatus(map_rpc->ListLandmarks(ctx.get(), list, &rec.landmarks), "map service"); !s.ok()) {
      return s;
    }
    rec.settings = {{"map", spec.map_path},
                    {"method", spec.method},
                    {"seed", std::to_string(spec.seed)},
                    {"global_start", spec.global_start ? "true" : "false"},
                    {"noise_pct", absl::StrCat(spec.noise_pct)},
                    {"oracle_world", spec.oracle_world ? "true" : "false"},
                    {"particles", std::to_string(spec.particles)},
                    {"localization_overrides", absl::StrJoin(spec.localization_overrides, "\n")}};
    auto opened = DriveRecorder::Open(spec.record_path, rec);
    if (!opened.ok()) return opened.status();
    recorder = std::move(*opened);
    pilot->SetTickObserver([recorder](const pilot::server::TickRecord& t) { recorder->OnTick(t); });
  }
  // Whatever happens below, the pilot stops calling into the recorder before it goes away.
  struct Unobserve {
    Stack& stack;
    bool armed;
    ~Unobserve() {
      if (armed && stack.pilot_instance() != nullptr) stack.pilot_instance()->SetTickObserver(nullptr);
    }
  } unobserve{stack, recorder != nullptr};

  auto pilot_rpc = v1::PilotService::NewStub(rpc::MakeChannel(stack.pilot()));
  grpc::ClientContext watch_ctx;
  watch_ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(static_cast<int>(spec.max_sim_s * 20 + 600)));
  auto reader = pilot_rpc->Watch(&watch_ctx, v1::WatchMissionRequest());
  v1::MissionStatus started;
  absl::Status start_status;
  if (spec.start_mission) {
    auto first = spec.start_mission(mission);
    start_status = first.status();
    if (first.ok()) started = std::move(*first);
  } else {
    ctx = rpc::MakeClientContext(milliseconds(10000));
    start_status = rpc::FromGrpcStatus(pilot_rpc->StartMission(ctx.get(), mission, &started), "pilot service");
  }
  if (!start_status.ok()) {
    watch_ctx.TryCancel();
    (void)reader->Finish();
    return start_status;
  }
  if (!goal && started.goal().has_xy()) r.goal = Eigen::Vector2d(started.goal().xy().x(), started.goal().xy().y());
  log << "mission  " << started.mission_id() << ": " << (spec.global_start ? "global start" : "known start") << ", "
      << spec.method << ", goal (" << r.goal.x() << ", " << r.goal.y() << ")" << std::endl;

  v1::MissionStatus st;
  EstimateScore score;
  std::map<std::string, std::vector<double>> lat;
  std::string last_state, last_reason;
  const bool trace = std::getenv("ALTPILOT_DRIVE_TRACE") != nullptr;
  while (reader->Read(&st)) {
    if (st.mission_id() != started.mission_id()) continue;
    if (st.tick() > 0 && st.has_truth()) {
      if (spec.on_status) spec.on_status(st);
      const auto& e = st.estimate().pose().pose();
      const double err = std::hypot(e.x() - st.truth_pose().x(), e.y() - st.truth_pose().y());
      score.Add(st.estimate(), st.truth_pose(), st.truth_distance_m());
      if (trace) {
        log << "tick " << st.tick() << " t=" << st.time_s() << " d=" << st.truth_distance_m() << " err=" << err
            << " var=" << st.estimate().position_variance_m2() << " " << v1::LocalizationHealth_Name(st.estimate().health())
            << " agr q=" << st.estimate().landmark_queries_size() << " v=" << st.speed_m_s() << " truth=("
            << st.truth_pose().x() << "," << st.truth_pose().y() << "," << st.truth_pose().theta() << ") est=("
            << e.x() << "," << e.y() << "," << e.theta() << ") rem=" << st.remaining_m() << " cmd=("
            << st.command().steer() << "," << st.command().throttle() << "," << st.command().brake() << ") "
            << "clusters=" << ClusterSummary(st.estimate(), st.truth_pose()) << " " << st.reason() << "\n";
      }
      lat["vehicle"].push_back(st.latency().vehicle_ms());
      lat["perception"].push_back(st.latency().perception_ms());
      lat["localization"].push_back(st.latency().localization_ms());
      lat["planner"].push_back(st.latency().planner_ms());
      lat["tick"].push_back(st.latency().tick_ms());
    }
    // A line per state change, and per new reason (the planner's "creeping" and back again toggle
    // from tick to tick: the return to no reason is not news).
    const std::string state = StateName(st.state());
    if (state != last_state || (!st.reason().empty() && st.reason() != last_reason)) {
      last_reason = st.reason();
      const auto& e = st.estimate().pose().pose();
      log << "state    " << state << " at " << st.time_s() << " s, " << st.distance_m() << " m";
      if (st.has_truth()) {
        log << " (estimate " << std::hypot(e.x() - st.truth_pose().x(), e.y() - st.truth_pose().y())
            << " m from the truth)";
      }
      // Flushed: the progress of a mission is read as it happens (a pipe, a log shipper).
      log << (st.reason().empty() ? "" : ": " + st.reason()) << std::endl;
      last_state = state;
    }
    if (st.state() == v1::MISSION_STATE_ARRIVED || st.state() == v1::MISSION_STATE_FAILED ||
        st.state() == v1::MISSION_STATE_CANCELLED) break;
  }
  watch_ctx.TryCancel();
  (void)reader->Finish();
  if (recorder != nullptr) {
    // The mission has ended: wait for its thread (the last tick's record) before closing the file.
    if (auto* pilot = stack.pilot_instance(); pilot != nullptr) (void)pilot->Wait(milliseconds(30000));
    stack.pilot_instance()->SetTickObserver(nullptr);
    if (absl::Status s = recorder->Close(); !s.ok()) return s;
    r.recorded_messages = recorder->messages();
    log << "record   " << spec.record_path << ": " << r.recorded_messages << " messages";
    if (const uint64_t dropped = recorder->dropped_ticks(); dropped > 0) {
      log << ", " << dropped << " ticks dropped (the disk was too slow)";
    }
    log << "\n";
  }
  r.state = StateName(st.state());
  r.reason = st.reason();
  r.ticks = st.tick();
  r.collisions = st.collisions();
  r.sim_s = st.time_s();
  r.distance_m = st.truth_distance_m();
  r.route_length_m = st.route_length_m();
  r.ape_mean_m = score.ape_mean_m();
  r.converged_after_m = score.converged_after_m();
  const Eigen::Vector2d target = st.has_goal_on_road() ? Eigen::Vector2d(st.goal_on_road().x(), st.goal_on_road().y())
                                                        : r.goal;
  r.final_goal_error_m = (Eigen::Vector2d(st.truth_pose().x(), st.truth_pose().y()) - target).norm();
  r.reached = st.state() == v1::MISSION_STATE_ARRIVED && r.final_goal_error_m <= spec.reach_radius_m;
  for (const auto& [stage, v] : lat) {
    r.latency[stage] = {{"p50", Percentile(v, 0.5)}, {"p90", Percentile(v, 0.9)}, {"p99", Percentile(v, 0.99)},
                        {"max", Percentile(v, 1.0)}};
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return r;
}

}  // namespace altpilot::cli
