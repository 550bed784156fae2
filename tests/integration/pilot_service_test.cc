// The service-level test: every service on its own port over real gRPC, a mission driven by the
// pilot on a generated town in simulation; the car must arrive near the goal (truth). Each service
// in turn is killed mid-mission and started again: without one the car needs to drive, it must
// stop within a second of sim time, then resume and arrive when the service is back; without the
// others it drives on.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <sstream>
#include <thread>

#include <filesystem>

#include <gtest/gtest.h>

#include "altpilot/v1/goal.grpc.pb.h"
#include "altpilot/v1/pilot.grpc.pb.h"
#include "clients/cli/mission_runner.h"
#include "clients/cli/stack.h"
#include "common/config.h"
#include "common/rpc/client.h"
#include "services/map/road_map.h"
#include "services/map/sqlite_landmark_store.h"
#include "services/map/testing/osm_fixtures.h"
#include "services/map/town_generator.h"

namespace altpilot {
namespace {

using std::chrono::milliseconds;

class PilotServiceTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    town_ = new std::string(map::testing::TempPath("pilot_town.osm"));
    map::TownOptions o;
    o.seed = 4;
    o.size_m = 400;
    o.oneway_street_fraction = 0.0;
    ASSERT_TRUE(map::WriteTownOsm(o, *town_).ok());
    dir_ = new std::string(map::testing::TempPath("pilot_work"));
  }
  static void TearDownTestSuite() {
    std::remove(town_->c_str());
    delete town_;
    delete dir_;
  }
  void SetUp() override {
    cli::StackOptions so;
    so.store_path = ":memory:";
    auto s = cli::Stack::Start(so);
    ASSERT_TRUE(s.ok()) << s.status();
    stack_ = std::move(*s);
  }

  // A goal about `route_m` of road from a fixed start (a road point of the town).
  cli::MissionSpec Spec(double min_route_m) const {
    cli::MissionSpec spec;
    spec.map_path = *town_;
    auto m = map::RoadMap::Load(*town_);
    EXPECT_TRUE(m.ok());
    spec.goal_xy = (*m)->index().Nearest({60, 40})->point;
    spec.min_route_m = min_route_m;
    spec.seed = 2;
    spec.max_sim_s = 240;
    spec.work_dir = *dir_;
    // The services' plumbing on the oracle world; accuracy on the realistic one is the
    // evaluation's (README, "Evaluation").
    spec.oracle_world = true;
    return spec;
  }

  static std::string* town_;
  static std::string* dir_;
  std::unique_ptr<cli::Stack> stack_;
};

std::string* PilotServiceTest::town_ = nullptr;
std::string* PilotServiceTest::dir_ = nullptr;

TEST_F(PilotServiceTest, DrivesAMissionToTheGoalOverGrpc) {
  std::ostringstream log;
  auto r = cli::RunMission(Spec(150), *stack_, log);
  ASSERT_TRUE(r.ok()) << r.status() << "\n" << log.str();
  std::printf("%s\nmission: %s, %.2f m from the goal (truth), APE %.2f m, %.0f m driven, %.1f s simulated in %.1f s\n",
              log.str().c_str(), r->state.c_str(), r->final_goal_error_m, r->ape_mean_m, r->distance_m, r->sim_s,
              r->wall_s);
  EXPECT_EQ(r->state, "ARRIVED") << r->reason;
  EXPECT_LT(r->final_goal_error_m, 3.0);
  EXPECT_GT(r->distance_m, 100.0);
  EXPECT_LT(r->ape_mean_m, 3.0);

  // The gateway kept the mission for a display opened late: its track, a sample per tick and the
  // states it went through.
  auto gateway = v1::GoalService::NewStub(rpc::MakeChannel(stack_->goal_gateway()));
  grpc::ClientContext ctx;
  ctx.AddMetadata("authorization", "Bearer " + stack_->rider_token());
  v1::GetVehicleHistoryRequest req;
  req.set_vehicle_id("car-1");
  v1::VehicleHistory history;
  ASSERT_TRUE(gateway->GetVehicleHistory(&ctx, req, &history).ok());
  EXPECT_EQ(history.state(), v1::MISSION_STATE_ARRIVED);
  EXPECT_GE(history.samples_size(), static_cast<int>(r->ticks) * 9 / 10);  // a status may be coalesced
  EXPECT_GT(history.track_size(), static_cast<int>(r->distance_m / 2));  // points at least 1 m apart
  ASSERT_GE(history.states_size(), 3);
  EXPECT_EQ(history.states(history.states_size() - 1).state(), v1::MISSION_STATE_ARRIVED);
  ASSERT_EQ(history.missions_size(), 1);
}

// With the audit on, the pilot's mission sends the localization's evidence to the map service
// through its spool: the map service has stored batches, and the spool is empty afterwards.
TEST_F(PilotServiceTest, AnAuditedMissionSendsItsEvidenceToTheMapService) {
  const std::string spool = map::testing::TempPath("pilot_spool");
  const std::string store = map::testing::TempPath("pilot_audit_landmarks.db");
  std::filesystem::remove_all(spool);
  for (const char* suffix : {"", "-wal", "-shm"}) std::remove((store + suffix).c_str());
  auto config = Config::FromYaml("pilot:\n  audit: {map: auto, spool_dir: " + spool + ", vehicle_id: car-7}\n");
  ASSERT_TRUE(config.ok()) << config.status();
  cli::StackOptions so;
  so.store_path = store;
  so.config = *config;
  auto s = cli::Stack::Start(so);
  ASSERT_TRUE(s.ok()) << s.status();
  std::ostringstream log;
  auto r = cli::RunMission(Spec(150), **s, log);
  ASSERT_TRUE(r.ok()) << r.status() << "\n" << log.str();
  EXPECT_EQ(r->state, "ARRIVED") << r->reason;
  // The mission's thread spools the passes still open after its last status: wait for it to end.
  ASSERT_NE((*s)->pilot_instance(), nullptr);
  ASSERT_TRUE((*s)->pilot_instance()->Wait(milliseconds(30000)).ok());
  // Delivered by the sender thread: the spool empties, and the map service's store has the batches
  // under this vehicle's id.
  for (int i = 0; i < 100 && !std::filesystem::is_empty(spool); ++i) std::this_thread::sleep_for(milliseconds(100));
  EXPECT_TRUE(std::filesystem::is_empty(spool));
  auto reader = map::SqliteLandmarkStore::Open(store);  // WAL: a second reader beside the service
  ASSERT_TRUE(reader.ok()) << reader.status();
  auto evidence = (*reader)->ListEvidence();
  ASSERT_TRUE(evidence.ok()) << evidence.status();
  ASSERT_FALSE(evidence->empty()) << "no evidence reached the map service";
  for (const auto& [body, revision] : *evidence) {
    auto batch = map::EvidenceFromJson(body);
    ASSERT_TRUE(batch.ok()) << batch.status();
    EXPECT_EQ(batch->vehicle_id, "car-7");
  }
  reader->reset();
  s->reset();
  std::filesystem::remove_all(spool);
  for (const char* suffix : {"", "-wal", "-shm"}) std::remove((store + suffix).c_str());
}

// One service killed mid-mission and started again (same ports, nothing kept in memory).
struct Fault {
  const char* service;
  // The car cannot drive without it: a stop must start within 1 s of sim time. Without the others
  // (the map service, whose data the services hold; the gateway, which only relays) it drives on.
  bool needed_to_drive;
};

void PrintTo(const Fault& fault, std::ostream* os) { *os << fault.service; }

class ServiceFaultTest : public PilotServiceTest, public ::testing::WithParamInterface<Fault> {
 protected:
  void SetUp() override {
    // A store on disk, and the map loaded at start: what a restarted map service comes back with.
    store_ = map::testing::TempPath(std::string("fault_landmarks_") + GetParam().service + ".db");
    std::remove(store_.c_str());
    cli::StackOptions so;
    so.store_path = store_;
    so.map_osm = *town_;
    auto s = cli::Stack::Start(so);
    ASSERT_TRUE(s.ok()) << s.status();
    stack_ = std::move(*s);
  }
  void TearDown() override {
    stack_.reset();
    for (const char* suffix : {"", "-wal", "-shm"}) std::remove((store_ + suffix).c_str());
  }
  std::string store_;
};

TEST_P(ServiceFaultTest, TheMissionSurvivesAServiceKilledAndRestarted) {
  const Fault fault = GetParam();
  cli::MissionSpec spec = Spec(250);
  spec.max_sim_s = 300;
  auto pilot = v1::PilotService::NewStub(rpc::MakeChannel(stack_->pilot()));
  std::ostringstream log;
  // RunMission blocks until the end, so drive it on a thread and inject the fault from here.
  absl::StatusOr<cli::MissionResult> result;
  std::thread runner([&] { result = cli::RunMission(spec, *stack_, log); });

  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(600));
  auto reader = pilot->Watch(&ctx, v1::WatchMissionRequest());
  v1::MissionStatus st;
  double killed_at = -1, stopped_at = -1, safe_at = -1, resumed_at = -1, restart_at = -1;
  double max_speed_down = 0;  // while the service was down
  std::string stop_reason, final_state;
  while (reader->Read(&st)) {
    if (st.state() == v1::MISSION_STATE_ARRIVED || st.state() == v1::MISSION_STATE_FAILED ||
        st.state() == v1::MISSION_STATE_CANCELLED) {
      if (killed_at < 0 && st.tick() == 0) continue;  // the previous mission's final status
      final_state = v1::MissionState_Name(st.state());
      break;
    }
    if (killed_at < 0) {
      if (st.state() == v1::MISSION_STATE_DRIVING && st.speed_m_s() > 4.0) {
        ASSERT_TRUE(stack_->Stop(fault.service).ok());
        killed_at = st.time_s();
      }
      continue;
    }
    if (restart_at < 0) max_speed_down = std::max(max_speed_down, st.speed_m_s());
    if (safe_at < 0 && st.safe_stop()) {
      safe_at = st.time_s();
      stop_reason = st.reason();
    }
    if (safe_at >= 0 && stopped_at < 0 && st.speed_m_s() < 0.1) stopped_at = st.time_s();
    // Restart 1 s after the standstill, or after 5 s of driving on without the service.
    const double restart_after = fault.needed_to_drive ? (stopped_at < 0 ? 1e9 : stopped_at + 1.0) : killed_at + 5.0;
    if (restart_at < 0 && st.time_s() > restart_after) {
      ASSERT_TRUE(stack_->Restart(fault.service).ok());
      restart_at = st.time_s();
    }
    if (restart_at >= 0 && resumed_at < 0 && !st.safe_stop() && st.speed_m_s() > 1.0) resumed_at = st.time_s();
    if (killed_at >= 0 && restart_at < 0 && st.time_s() > killed_at + 60) break;  // never stopped
  }
  ctx.TryCancel();
  (void)reader->Finish();
  if (final_state.empty()) {
    v1::CancelMissionRequest cancel;
    v1::MissionStatus cancelled;
    auto cctx = rpc::MakeClientContext(milliseconds(5000));
    (void)pilot->CancelMission(cctx.get(), cancel, &cancelled);
  }
  runner.join();
  std::printf("%s killed at %.1f s (sim): safe stop at %.1f s, standstill at %.1f s, top speed while down %.1f m/s; "
              "restarted at %.1f s, moving again at %.1f s; mission %s, %.2f m from the goal (truth)\n",
              fault.service, killed_at, safe_at, stopped_at, max_speed_down, restart_at, resumed_at,
              final_state.c_str(), result.ok() ? result->final_goal_error_m : -1.0);
  ASSERT_GE(killed_at, 0) << "the car never drove faster than 4 m/s\n" << log.str();
  if (fault.needed_to_drive) {
    ASSERT_GE(safe_at, 0) << "no safe stop after " << fault.service << " died";
    EXPECT_LE(safe_at - killed_at, 1.0) << "the stop must start within a second of sim time";
    ASSERT_GE(stopped_at, 0) << "the car did not come to a standstill";
    EXPECT_LE(stopped_at - killed_at, 3.0) << "from ≤ 8 m/s a controlled stop takes ≤ 2 s";
    EXPECT_NE(stop_reason.find(fault.service), std::string::npos) << stop_reason;
  } else {
    EXPECT_LT(safe_at, 0) << "stopped without " << fault.service << ": " << stop_reason;
  }
  ASSERT_GE(restart_at, 0) << "the service was never restarted\n" << log.str();
  ASSERT_TRUE(result.ok()) << result.status() << "\n" << log.str();
  EXPECT_EQ(result->state, "ARRIVED") << result->reason << "\n" << log.str();
  EXPECT_LT(result->final_goal_error_m, 3.0);
}

INSTANTIATE_TEST_SUITE_P(EveryService, ServiceFaultTest,
                         ::testing::Values(Fault{"perception", true}, Fault{"localization", true},
                                           Fault{"planner", true}, Fault{"map", false},
                                           Fault{"goal_gateway", false}),
                         [](const ::testing::TestParamInfo<Fault>& p) { return std::string(p.param.service); });

}  // namespace
}  // namespace altpilot
