// The service-level test: every service on its own port over real gRPC, a mission driven by the
// pilot on a generated town in simulation; the car must arrive near the goal (truth), and when the
// perception service dies mid-mission the car must stop and then resume when it is back.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <gtest/gtest.h>

#include "altpilot/v1/pilot.grpc.pb.h"
#include "clients/cli/mission_runner.h"
#include "clients/cli/stack.h"
#include "common/rpc/client.h"
#include "services/map/road_map.h"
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
}

TEST_F(PilotServiceTest, StopsWhenPerceptionDiesAndResumesWhenItIsBack) {
  // Start a long mission and watch it.
  cli::MissionSpec spec = Spec(250);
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
  std::string stop_reason;
  while (reader->Read(&st)) {
    if (st.state() == v1::MISSION_STATE_ARRIVED || st.state() == v1::MISSION_STATE_FAILED ||
        st.state() == v1::MISSION_STATE_CANCELLED) {
      if (killed_at >= 0 || st.tick() > 0) break;
      continue;  // the previous mission's final status
    }
    if (killed_at < 0 && st.state() == v1::MISSION_STATE_DRIVING && st.speed_m_s() > 4.0) {
      stack_->StopPerception();
      killed_at = st.time_s();
      continue;
    }
    if (killed_at >= 0 && safe_at < 0 && st.safe_stop()) {
      safe_at = st.time_s();
      stop_reason = st.reason();
    }
    if (safe_at >= 0 && stopped_at < 0 && st.speed_m_s() < 0.1) stopped_at = st.time_s();
    if (stopped_at >= 0 && restart_at < 0 && st.time_s() > stopped_at + 1.0) {
      ASSERT_TRUE(stack_->RestartPerception().ok());
      restart_at = st.time_s();
    }
    if (restart_at >= 0 && !st.safe_stop() && st.speed_m_s() > 1.0) {
      resumed_at = st.time_s();
      ctx.TryCancel();
      break;
    }
  }
  (void)reader->Finish();
  v1::CancelMissionRequest cancel;
  v1::MissionStatus cancelled;
  auto cctx = rpc::MakeClientContext(milliseconds(5000));
  (void)pilot->CancelMission(cctx.get(), cancel, &cancelled);
  runner.join();
  std::printf("perception killed at %.1f s: safe stop at %.1f s, standstill at %.1f s; restarted at %.1f s, moving again at %.1f s\n",
              killed_at, safe_at, stopped_at, restart_at, resumed_at);
  ASSERT_GE(killed_at, 0) << "the car never drove faster than 4 m/s\n" << log.str();
  ASSERT_GE(safe_at, 0) << "no safe stop after perception died";
  EXPECT_LE(safe_at - killed_at, 1.0) << "the stop must start within a second of sim time";
  ASSERT_GE(stopped_at, 0) << "the car did not come to a standstill";
  EXPECT_LE(stopped_at - killed_at, 3.0) << "from ≤ 8 m/s a controlled stop takes ≤ 2 s";
  ASSERT_GE(resumed_at, 0) << "the car did not resume after perception came back";
  EXPECT_NE(stop_reason.find("perception"), std::string::npos) << stop_reason;
}

}  // namespace
}  // namespace altpilot
