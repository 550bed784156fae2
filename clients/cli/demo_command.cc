// `altpilot demo`: the built-in main job. Generates a town, starts every service on free ports
// (real gRPC over loopback), and a rider asks for a place in words ("take me somewhere I can
// sit"): the sentence goes to the goal gateway, which resolves it to the nearest matching landmark
// by route from the rider's phone position and starts the mission on the pilot. The car starts
// globally (it does not know where it is: the filter starts uniform over the town; --known-start
// tells it the start with a small covariance). With --ask "" the goal is a road point away from
// any intersection instead. Prints what happened and where it went.
#include <atomic>
#include <chrono>
#include <csignal>
#include <thread>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>

#include "absl/strings/str_cat.h"
#include "absl/synchronization/mutex.h"
#include "altpilot/v1/pilot.grpc.pb.h"
#include "altpilot/v1/goal.grpc.pb.h"
#include "clients/cli/commands.h"
#include "clients/cli/map_catalog.h"
#include "clients/cli/mission_runner.h"
#include "common/rpc/client.h"
#include "common/rpc/status.h"
#include "services/goal_gateway/goal_resolver.h"
#include "services/planner/route_planner.h"
#include "clients/cli/stack.h"
#include "services/map/road_map.h"
#include "services/map/town_generator.h"

namespace altpilot::cli {
namespace {

struct DemoFlags {
  uint64_t seed = 1;
  double size_m = 600;
  std::string dir;
  std::string method = "altpilot";
  bool known_start = false;
  std::string ask = "take me somewhere I can sit";
  double min_route_m = 300;
  bool dashboard = false;       // keep serving the dashboard after the mission, until Ctrl-C
  bool wait_for_goal = false;   // the goal comes from the dashboard (or any gateway client)
  bool oracle_world = false;    // the simulator's oracle world (MissionSpec::oracle_world)
  std::string record;           // MCAP recording of the drive (MissionSpec::record_path)
};

// Ctrl-C while the demo runs: cancels the mission (so the summary still prints) and ends the wait
// for the dashboard. Signals are blocked in every thread and taken by one.
class Interrupts {
 public:
  Interrupts() {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &set, nullptr);
    std::thread([this, set] {
      int sig = 0;
      sigwait(&set, &sig);
      interrupted_.store(true);
      const std::string pilot = pilot_address();
      if (pilot.empty()) std::_Exit(128 + sig);  // nothing started yet
      auto rpc = v1::PilotService::NewStub(rpc::MakeChannel(pilot));  // generated gRPC client
      v1::CancelMissionRequest cancel;
      v1::MissionStatus ignored;
      auto ctx = rpc::MakeClientContext(std::chrono::milliseconds(2000));
      (void)rpc->CancelMission(ctx.get(), cancel, &ignored);
    }).detach();
  }
  void set_pilot(const std::string& address) {
    absl::MutexLock lock(&mu_);
    pilot_ = address;
  }
  bool interrupted() const { return interrupted_.load(); }

 private:
  std::string pilot_address() {
    absl::MutexLock lock(&mu_);
    return pilot_;
  }
  std::atomic<bool> interrupted_{false};
  absl::Mutex mu_;
  std::string pilot_;
};

// Waits until someone (the dashboard, an app) has started a mission on the pilot; its first status.
absl::StatusOr<v1::MissionStatus> WaitForMission(Stack& stack, const Interrupts& interrupts) {
  auto pilot = v1::PilotService::NewStub(rpc::MakeChannel(stack.pilot()));  // generated gRPC client
  while (!interrupts.interrupted()) {
    v1::GetMissionRequest get;
    v1::MissionStatus status;
    auto ctx = rpc::MakeClientContext(std::chrono::milliseconds(2000));
    if (pilot->GetMission(ctx.get(), get, &status).ok() && !status.mission_id().empty() &&
        status.state() != v1::MISSION_STATE_IDLE) {
      return status;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  return absl::CancelledError("interrupted while waiting for a goal");
}

// A goal on a road at least 30 m from every intersection (the paper's "not near" goals), seeded.
absl::StatusOr<Eigen::Vector2d> GoalAwayFromIntersections(const map::RoadMap& m, uint64_t seed) {
  for (const geo::Pose2& p : m.SamplePoses(500, seed * 31 + 7, false)) {
    auto rp = m.index().Nearest(p.translation());
    if (!rp) continue;
    auto hit = m.index().NearestIntersection(rp->point);
    if (hit && hit->distance_m >= 30.0) return rp->point;
  }
  return absl::NotFoundError("no road point of the town is 30 m from every intersection");
}

// A rider position (a road pose) from which the place `ask` resolves to is at least `min_route_m`
// of route away, so the drive is worth watching; resolved here on the true town only to choose
// the start (the mission's goal is resolved by the gateway, on the car's map).
absl::StatusOr<geo::Pose2> RiderStart(const std::shared_ptr<const map::RoadMap>& m, const std::string& ask,
                                      double min_route_m, uint64_t seed, std::ostream& log) {
  auto catalog = OpenSearchCatalog(*m, "", "wordnet");
  if (!catalog.ok()) return catalog.status();
  auto parser = goal_gateway::GoalTextParser::Create({}, std::nullopt);
  if (!parser.ok()) return parser.status();
  goal_gateway::InProcessGoalWorld world(m, catalog->get());
  auto resolver = goal_gateway::GoalResolver::Create(&world, parser->get(), {});
  if (!resolver.ok()) return resolver.status();
  planner::RoutePlannerOptions route_options;
  route_options.uturn_at_dead_ends = false;  // as the planner service
  auto routes = planner::RoutePlanner::Create(m, route_options);
  if (!routes.ok()) return routes.status();
  std::optional<geo::Pose2> best;
  double best_route = -1;
  for (const geo::Pose2& p : m->SamplePoses(60, seed * 17 + 3, false)) {
    auto rp = m->index().Nearest(p.translation());
    if (!rp) continue;
    goal_gateway::GoalRequest q;
    q.text = ask;
    q.from = m->projection().ToLatLon(rp->point);
    auto r = resolver->get()->Resolve(q);
    if (!r.ok()) return r.status();  // nothing matches the sentence anywhere: say so now
    if (!r->landmark || r->landmark->route_m <= best_route) continue;
    // The gateway measures from the rider's position either way along the road; the car must be
    // able to drive there facing the way it starts (it does not reverse).
    const map::RoadEdge& e = m->graph().edges[rp->edge];
    for (double heading : {rp->heading, rp->heading + M_PI}) {
      if (heading != rp->heading && !e.backward) continue;
      if (heading == rp->heading && !e.forward) continue;
      const geo::Pose2 start(rp->point, heading);
      if (!routes->PlanRoute(start, r->goal_on_road).ok()) continue;
      best_route = r->landmark->route_m;
      best = start;
      break;
    }
    if (best_route >= min_route_m) break;
  }
  if (!best) return absl::NotFoundError(absl::StrCat("no road position of the town has a route to '", ask, "'"));
  if (best_route < min_route_m) log << "note     the farthest '" << ask << "' found is " << best_route << " m away\n";
  return *best;
}

// Submits the sentence to the gateway over gRPC with the mission options RunMission prepared (an
// operator may set them), from the rider's phone position; returns the pilot's first status.
absl::StatusOr<v1::MissionStatus> SubmitThroughGateway(Stack& stack, const std::string& ask,
                                                       const geo::LatLon& rider,
                                                       const v1::StartMissionRequest& prepared, std::ostream& log) {
  auto gateway = v1::GoalService::NewStub(rpc::MakeChannel(stack.goal_gateway()));  // generated gRPC client
  v1::GoalRequest q;
  q.set_text(ask);
  q.set_from_lat(rider.lat);
  q.set_from_lon(rider.lon);
  q.set_accept_ambiguous(true);
  *q.mutable_options() = prepared.options();
  v1::GoalRecord record;
  auto ctx = rpc::MakeClientContext(std::chrono::milliseconds(30000));
  ctx->AddMetadata("authorization", "Bearer " + stack.operator_token());
  if (auto s = rpc::FromGrpcStatus(gateway->Submit(ctx.get(), q, &record), "goal gateway"); !s.ok()) return s;
  const v1::GoalResolution& r = record.resolution();
  log << "goal     \"" << ask << "\" -> goal(\"" << r.description() << "\") by " << r.backend() << " -> '"
      << r.landmark().landmark().tag() << "' " << r.landmark().landmark().id() << " (score " << r.landmark().score()
      << ", " << r.landmark().route_m() << " m by road); goal " << record.id() << (r.ambiguous() ? " [ambiguous: " : "")
      << (r.ambiguous() ? r.note() + "]" : "") << "\n";
  for (int i = 1; i < r.candidates_size() && i < 4; ++i) {
    log << "         also '" << r.candidates(i).landmark().tag() << "' (" << r.candidates(i).score() << ")\n";
  }
  return record.mission();
}

absl::Status RunDemo(const DemoFlags& f) {
  const auto t0 = std::chrono::steady_clock::now();
  Interrupts interrupts;
  std::string dir = f.dir;
  if (dir.empty()) dir = (std::filesystem::temp_directory_path() / absl::StrCat("altpilot-demo-", getpid())).string();
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return absl::PermissionDeniedError(absl::StrCat("cannot create ", dir, ": ", ec.message()));
  const std::string osm = dir + "/town.osm";
  map::TownOptions town;
  town.seed = f.seed;
  town.size_m = f.size_m;
  auto stats = map::WriteTown(town, osm);
  if (!stats.ok()) return stats.status();
  std::cout << std::fixed << std::setprecision(2) << "town     " << stats->town_name << ": " << stats->road_ways
            << " streets, " << stats->road_km << " km, " << stats->landmarks << " landmarks, " << stats->buildings
            << " buildings -> " << osm << "\n";
  auto m = map::RoadMap::Load(osm);
  if (!m.ok()) return m.status();
  MissionSpec spec;
  if (f.ask.empty()) {
    auto goal = GoalAwayFromIntersections(**m, f.seed);
    if (!goal.ok()) return goal.status();
    spec.goal_xy = *goal;
  } else {
    auto start = RiderStart(*m, f.ask, f.min_route_m, f.seed, std::cout);
    if (!start.ok()) return start.status();
    spec.start_pose = *start;
  }

  spec.oracle_world = f.oracle_world;
  spec.record_path = f.record;
  if (f.oracle_world) spec.localization_overrides = LocalizationOverrides(OracleWorldOverrides());
  StackOptions so;
  if (f.oracle_world) {
    auto config = LoadDeploymentConfig("", OracleWorldOverrides());
    if (!config.ok()) return config.status();
    so.config = *std::move(config);
  }
  so.store_path = dir + "/landmarks.db";
  so.goals_store_path = dir + "/goals.db";
  auto stack = Stack::Start(so);
  if (!stack.ok()) return stack.status();
  for (const std::string& line : (*stack)->Describe()) std::cout << "service  " << line << "\n";
  interrupts.set_pilot((*stack)->pilot());

  if (f.wait_for_goal) {
    Stack* st = stack->get();
    const std::string open = (*stack)->dashboard_url().empty() ? (*stack)->rest_url() : (*stack)->dashboard_url();
    spec.start_mission = [st, open, &interrupts](const v1::StartMissionRequest& prepared) {
      // The rider's goal starts the mission the demo prepared (its start, method, seed, truth).
      if (auto* gateway = st->gateway_instance()) gateway->SetMissionOptions(prepared.options());
      std::cout << "waiting  for a goal from the dashboard or any gateway client: " << open
                << "?token=" << st->rider_token() << std::endl;
      return WaitForMission(*st, interrupts);
    };
  } else if (!f.ask.empty()) {
    Stack* st = stack->get();
    const geo::LatLon rider = (*m)->projection().ToLatLon(spec.start_pose->translation());
    const std::string ask = f.ask;
    spec.start_mission = [st, ask, rider](const v1::StartMissionRequest& prepared) {
      return SubmitThroughGateway(*st, ask, rider, prepared, std::cout);
    };
  }
  spec.map_path = osm;
  spec.global_start = !f.known_start;
  spec.seed = f.seed;
  spec.method = f.method;
  spec.work_dir = dir;
  auto r = RunMission(spec, **stack, std::cout);
  if (!r.ok()) return r.status();
  const std::string result_path = dir + "/result.json";
  std::ofstream(result_path) << r->ToJson().dump(2) << "\n";
  std::cout << "result   " << r->state << (r->reached ? ", reached" : ", NOT reached") << ": stopped "
            << r->final_goal_error_m << " m from the goal (truth) after " << r->distance_m << " m on a "
            << r->route_length_m << " m route; converged after " << r->converged_after_m << " m"
            << (f.known_start ? "" : " from a global start") << "; mean position error " << r->ape_mean_m << " m; "
            << r->collisions << " collisions\n";
  std::cout << "speed    " << r->ticks << " ticks, " << r->sim_s << " s simulated in " << r->wall_s << " s ("
            << (r->wall_s > 0 ? r->sim_s / r->wall_s : 0) << "x real time); tick p50 "
            << r->latency.value("tick", nlohmann::json::object()).value("p50", 0.0) << " ms\n";
  std::cout << "outputs  " << result_path << " (the run as JSON), " << osm << " (the town), " << dir
            << "/given.osm (the car's map)\n";
  std::cout << "done     in " << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()
            << " s" << std::endl;
  if (f.dashboard) {
    std::cout << "serving  " << ((*stack)->dashboard_url().empty() ? "(dashboard not built) " + (*stack)->rest_url()
                                                                 : (*stack)->dashboard_url())
              << " until Ctrl-C" << std::endl;
    while (!interrupts.interrupted()) std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  if (r->state != "ARRIVED") return absl::AbortedError(absl::StrCat("the mission ended ", r->state, ": ", r->reason));
  if (!r->reached) {
    return absl::AbortedError(absl::StrCat("the car stopped where it believed the goal was, but the truth is ",
                                           r->final_goal_error_m, " m away: localization converged on the wrong place"));
  }
  return absl::OkStatus();
}

}  // namespace

void RegisterDemoCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("demo", "The built-in demo: a generated town, one mission through every service");
  auto flags = std::make_shared<DemoFlags>();
  cmd->add_option("--seed", flags->seed, "Town and mission seed");
  cmd->add_option("--size", flags->size_m, "Town size in meters")->check(CLI::Range(200.0, 5000.0));
  cmd->add_option("--method", flags->method, "Localization: altpilot | altpilot-l | maplite | deadreck")
      ->check(CLI::IsMember({"altpilot", "altpilot-l", "maplite", "deadreck"}));
  cmd->add_flag("--known-start", flags->known_start,
                 "Start the filter around the true start (±1 m) instead of uniform over the town");
  cmd->add_option("--ask", flags->ask,
                  "What the rider asks for, resolved by the goal gateway (\"\" = a road point away from intersections)");
  cmd->add_option("--min-route", flags->min_route_m, "Start at least this far by road from what is asked for (m)")
      ->check(CLI::Range(0.0, 100000.0));
  cmd->add_flag("--dashboard", flags->dashboard, "Keep serving the dashboard after the mission, until Ctrl-C");
  cmd->add_flag("--wait-for-goal", flags->wait_for_goal,
                "Prepare the world, then wait for a goal from the dashboard (or any gateway client)");
  cmd->add_flag("--oracle-world", flags->oracle_world,
                "The simulator's oracle world (the map is the world, near-oracle camera features): a plumbing check, "
                "not a measurement");
  cmd->add_option("--record", flags->record,
                  "Record the drive as MCAP (Foxglove's schemas and the raw sensor frames; "
                  "`altpilot replay` reads it)");
  cmd->add_option("--dir", flags->dir, "Where to write the town, the landmark store and the result (default: a temp dir)");
  cmd->callback([flags] { Exit(RunDemo(*flags)); });
}

}  // namespace altpilot::cli
