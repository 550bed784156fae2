#include "services/pilot/mission_machine.h"

#include <array>
#include <cmath>

#include <gtest/gtest.h>

#include "services/perception/bev.h"
#include "services/pilot/creep_controller.h"

namespace altpilot::pilot {
namespace {

using localization::Health;

TickInput Tick(double t, double speed, Health h, Eigen::Vector2d est = {0, 0}) {
  TickInput in;
  in.time_s = t;
  in.speed_m_s = speed;
  in.have_estimate = true;
  in.health = h;
  in.estimate = est;
  return in;
}

// A started mission, localized at 5 m/s with a route to a goal 500 m ahead: the next Step drives.
TickInput StartDriving(MissionMachine& m) {
  m.Start();
  TickInput in = Tick(0, 5, Health::kLocalized);
  in.have_route = true;
  in.goal_on_road = {500, 0};
  return in;
}

TEST(MissionMachine, LocalizesThenPlansThenDrivesThenArrivesOnTheEstimate) {
  MissionMachine m({});
  EXPECT_EQ(m.Step(Tick(0, 0, Health::kLocalizing)).state, MissionState::kIdle);
  m.Start();
  TickDecision d = m.Step(Tick(0, 0, Health::kLocalizing));
  EXPECT_EQ(d.state, MissionState::kLocalizing);
  EXPECT_EQ(d.drive, DriveMode::kCreep);
  d = m.Step(Tick(1, 1, Health::kLocalized));
  EXPECT_TRUE(d.plan_route);
  EXPECT_EQ(d.state, MissionState::kLocalizing);
  TickInput in = Tick(2, 1, Health::kLocalized, {0, 0});
  in.have_route = true;
  in.goal_on_road = {100, 0};
  d = m.Step(in);
  EXPECT_EQ(d.state, MissionState::kDriving);
  EXPECT_EQ(d.drive, DriveMode::kFollowRoute);
  in.estimate = {99.7, 0};
  in.speed_m_s = 0.5;  // not yet standing
  EXPECT_EQ(m.Step(in).state, MissionState::kDriving);
  in.speed_m_s = 0.0;
  in.estimate = {99.0, 0};  // standing, but 1 m from the goal
  EXPECT_EQ(m.Step(in).state, MissionState::kDriving);
  in.estimate = {99.7, 0.1};
  d = m.Step(in);
  EXPECT_EQ(d.state, MissionState::kArrived);
  EXPECT_EQ(d.drive, DriveMode::kStop);
  EXPECT_EQ(m.Step(in).state, MissionState::kArrived) << "terminal states stay";
}

TEST(MissionMachine, ACollisionEndsTheMissionWhateverElseHappenedWhenConfiguredTo) {
  MissionMachine counting({});
  TickInput in = StartDriving(counting);
  ASSERT_EQ(counting.Step(in).state, MissionState::kDriving);
  in.collision = "bench";
  EXPECT_EQ(counting.Step(in).state, MissionState::kDriving) << "by default a collision is counted, not an end";

  MissionConfig c;
  c.end_on_collision = true;
  MissionMachine m(c);
  in = StartDriving(m);
  ASSERT_EQ(m.Step(in).state, MissionState::kDriving);
  in.distance_m = 120;
  in.collision = "a building";
  in.service_failure = "perception at 127.0.0.1:1 refused the request: the frame's LiDAR scan is empty";
  const TickDecision d = m.Step(in);
  EXPECT_EQ(d.state, MissionState::kFailed);
  EXPECT_EQ(d.drive, DriveMode::kStop);
  EXPECT_EQ(d.reason, "the car collided with a building after 120 m") << "the collision, not what followed from it";
}

TEST(MissionMachine, FailSafeStopsAndResumes) {
  MissionMachine m({});
  TickInput in = StartDriving(m);
  ASSERT_EQ(m.Step(in).state, MissionState::kDriving);
  in.service_failure = "perception at 127.0.0.1:1 did not answer";
  TickDecision d = m.Step(in);
  EXPECT_TRUE(d.safe_stop);
  EXPECT_EQ(d.drive, DriveMode::kStop);
  EXPECT_EQ(d.reason, in.service_failure);
  EXPECT_EQ(d.state, MissionState::kDriving) << "a stop, not an end";
  in.service_failure.clear();
  d = m.Step(in);
  EXPECT_FALSE(d.safe_stop);
  EXPECT_EQ(d.drive, DriveMode::kFollowRoute);
  in.health = Health::kLocalizing;  // too uncertain: hold
  in.position_variance_m2 = 80;
  d = m.Step(in);
  EXPECT_TRUE(d.safe_stop);
  EXPECT_EQ(d.state, MissionState::kDriving);
  in.health = Health::kLost;  // lost: drop the route, relocalize (stop first at speed)
  d = m.Step(in);
  EXPECT_TRUE(d.drop_route);
  EXPECT_EQ(d.state, MissionState::kLocalizing);
  EXPECT_EQ(d.drive, DriveMode::kStop);
  in.speed_m_s = 0.0;
  in.have_route = false;
  EXPECT_EQ(m.Step(in).drive, DriveMode::kCreep);
}

TEST(MissionMachine, AnUncertainEstimateAtAStandstillCreepsToRelocalize) {
  MissionMachine m({});
  TickInput in = StartDriving(m);
  ASSERT_EQ(m.Step(in).state, MissionState::kDriving);
  in.health = Health::kLocalizing;  // the spread grew past the LOCALIZED bound, and past driving's
  in.position_variance_m2 = 60;
  TickDecision d = m.Step(in);
  EXPECT_EQ(d.state, MissionState::kDriving) << "at speed: hold (stop) first";
  EXPECT_EQ(d.drive, DriveMode::kStop);
  EXPECT_FALSE(d.drop_route);
  in.speed_m_s = 0.0;  // stopped, still uncertain: the filter needs motion to get better
  d = m.Step(in);
  EXPECT_EQ(d.state, MissionState::kLocalizing);
  EXPECT_TRUE(d.drop_route);
  in.have_route = false;
  EXPECT_EQ(m.Step(in).drive, DriveMode::kCreep);
  in.health = Health::kLocalized;
  EXPECT_TRUE(m.Step(in).plan_route);
}

TEST(MissionMachine, AnUncertainButBoundedEstimateFollowsTheRouteSlower) {
  MissionConfig c;
  c.max_drive_variance_m2 = 40;
  c.uncertain_speed_m_s = 3;
  MissionMachine m(c);
  TickInput in = StartDriving(m);
  ASSERT_EQ(m.Step(in).state, MissionState::kDriving);
  EXPECT_EQ(m.Step(in).max_speed_m_s, 0) << "LOCALIZED: no cap";
  in.health = Health::kLocalizing;
  in.position_variance_m2 = 25;  // past LOCALIZED's bound, within driving's
  TickDecision d = m.Step(in);
  EXPECT_EQ(d.state, MissionState::kDriving);
  EXPECT_EQ(d.drive, DriveMode::kFollowRoute);
  EXPECT_EQ(d.max_speed_m_s, 3);
  EXPECT_FALSE(d.safe_stop);
  EXPECT_NE(d.reason.find("uncertain"), std::string::npos) << d.reason;
  in.position_variance_m2 = std::nan("");  // an unknown spread is no licence to drive
  EXPECT_EQ(m.Step(in).drive, DriveMode::kStop);
  in.position_variance_m2 = 41;
  d = m.Step(in);
  EXPECT_EQ(d.drive, DriveMode::kStop);
  EXPECT_TRUE(d.safe_stop);
  in.position_variance_m2 = 25;
  in.health = Health::kLost;  // LOST is never driven on, however tight the set
  d = m.Step(in);
  EXPECT_EQ(d.state, MissionState::kLocalizing);
  EXPECT_TRUE(d.drop_route);
}

TEST(MissionMachine, ArrivesStandingAtTheRouteEndBesideTheCenterline) {
  MissionMachine m({});
  TickInput in = StartDriving(m);
  ASSERT_EQ(m.Step(in).state, MissionState::kDriving);
  in.speed_m_s = 0;
  in.estimate = {499.9, 1.2};  // the planner stopped the car on the road beside the centerline
  EXPECT_EQ(m.Step(in).state, MissionState::kDriving) << "the route's end unknown: judged on the radius";
  in.remaining_m = 2.0;
  EXPECT_EQ(m.Step(in).state, MissionState::kDriving) << "short of the route's end";
  in.remaining_m = 0.1;
  in.estimate = {499.9, 3.5};
  EXPECT_EQ(m.Step(in).state, MissionState::kDriving) << "too far beside the goal";
  in.estimate = {499.9, 1.2};
  in.speed_m_s = 0.3;
  EXPECT_EQ(m.Step(in).state, MissionState::kDriving) << "still rolling";
  in.speed_m_s = 0;
  const TickDecision d = m.Step(in);
  EXPECT_EQ(d.state, MissionState::kArrived);
  EXPECT_NE(d.reason.find("1.2 m from the goal"), std::string::npos) << d.reason;
}

TEST(MissionMachine, AFailedReplanIsRetriedFurtherOn) {
  MissionConfig c;
  c.replan_retry_m = 20;
  MissionMachine m(c);
  TickInput in = StartDriving(m);
  in.distance_m = 100;
  ASSERT_EQ(m.Step(in).state, MissionState::kDriving);
  in.health = Health::kLost;
  ASSERT_TRUE(m.Step(in).drop_route);
  in.have_route = false;
  in.speed_m_s = 1;
  in.health = Health::kLocalized;  // relocalized
  ASSERT_TRUE(m.Step(in).plan_route);
  in.route_error = "no route to the goal: no legal route from (1, 2) on OSM way 3 (driving against its direction)";
  TickDecision d = m.Step(in);
  EXPECT_EQ(d.state, MissionState::kLocalizing) << "a re-plan's failure does not end the mission";
  EXPECT_EQ(d.drive, DriveMode::kCreep);
  EXPECT_NE(d.reason.find("re-planning after 20 m"), std::string::npos) << d.reason;
  in.route_error.clear();
  in.distance_m = 110;
  d = m.Step(in);
  EXPECT_FALSE(d.plan_route);
  EXPECT_EQ(d.drive, DriveMode::kCreep);
  in.distance_m = 121;
  EXPECT_TRUE(m.Step(in).plan_route);
  in.have_route = true;
  EXPECT_EQ(m.Step(in).state, MissionState::kDriving);
}

TEST(MissionMachine, ARouteThePlannerLostIsPlannedAgainFromTheEstimate) {
  MissionConfig c;
  c.replan_retry_m = 20;
  MissionMachine m(c);
  TickInput in = StartDriving(m);
  in.distance_m = 50;
  ASSERT_EQ(m.Step(in).drive, DriveMode::kFollowRoute);
  in.have_route = false;  // a restarted planner answered "unknown route"
  TickDecision d = m.Step(in);
  EXPECT_EQ(d.state, MissionState::kDriving) << "still localized: no relocalizing";
  EXPECT_EQ(d.drive, DriveMode::kStop);
  EXPECT_TRUE(d.plan_route);
  EXPECT_NE(d.reason.find("re-planning"), std::string::npos) << d.reason;
  in.route_error = "no route to the goal: unreachable";  // the re-plan failed: creep on and retry
  d = m.Step(in);
  EXPECT_EQ(d.state, MissionState::kLocalizing);
  EXPECT_FALSE(d.plan_route);
  in.route_error.clear();
  in.distance_m = 71;
  in.speed_m_s = 1;
  EXPECT_TRUE(m.Step(in).plan_route);
  in.have_route = true;
  EXPECT_EQ(m.Step(in).state, MissionState::kDriving);
}

TEST(MissionMachine, AnOutageThatDoesNotClearEndsTheMission) {
  MissionConfig c;
  c.max_outage_s = 10;
  MissionMachine m(c);
  TickInput in = StartDriving(m);
  ASSERT_EQ(m.Step(in).state, MissionState::kDriving);
  in.service_failure =
      "perception at 127.0.0.1:1 refused the request: the frame's LiDAR scan is empty (INVALID_ARGUMENT)";
  for (double t = 1; t <= 9; t += 1) {  // a stop, then a wait
    in.time_s = t;
    const TickDecision d = m.Step(in);
    EXPECT_EQ(d.state, MissionState::kDriving);
    EXPECT_TRUE(d.safe_stop);
  }
  in.service_failure.clear();  // it answered: the clock starts again
  in.time_s = 9.5;
  EXPECT_FALSE(m.Step(in).safe_stop);
  in.service_failure = "perception: again";
  in.time_s = 15;
  EXPECT_EQ(m.Step(in).state, MissionState::kDriving);
  in.time_s = 25.1;
  const TickDecision d = m.Step(in);
  EXPECT_EQ(d.state, MissionState::kFailed);
  EXPECT_NE(d.reason.find("stopped for 10 s without every service's answer: perception: again"), std::string::npos)
      << d.reason;
}

TEST(MissionMachine, AStandingCarThePlannerCannotMoveRelocalizes) {
  MissionConfig c;
  c.max_blocked_s = 5;
  MissionMachine m(c);
  TickInput in = StartDriving(m);
  ASSERT_EQ(m.Step(in).state, MissionState::kDriving);
  in.planner_blocked = true;  // braking for lack of a trajectory: not yet standing
  in.time_s = 1;
  EXPECT_EQ(m.Step(in).state, MissionState::kDriving);
  in.speed_m_s = 0;
  for (double t = 2; t <= 7; t += 1) {
    in.time_s = t;
    EXPECT_EQ(m.Step(in).state, MissionState::kDriving) << t;
  }
  in.time_s = 7.5;
  const TickDecision d = m.Step(in);
  EXPECT_EQ(d.state, MissionState::kLocalizing);
  EXPECT_TRUE(d.drop_route);
  EXPECT_NE(d.reason.find("relocalizing"), std::string::npos) << d.reason;
  in.have_route = false;
  in.planner_blocked = false;
  EXPECT_EQ(m.Step(in).drive, DriveMode::kCreep) << "creeps on before planning from the same estimate";
  EXPECT_FALSE(m.Step(in).plan_route);
  in.distance_m += 21;  // past replan_retry_m (20)
  in.speed_m_s = 1;
  EXPECT_TRUE(m.Step(in).plan_route);
}

TEST(MissionMachine, FailsForGoodOnRouteErrorsAndTimeouts) {
  MissionMachine m({});
  m.Start();
  TickInput in = Tick(0, 0, Health::kLocalized);
  in.route_error = "no route to the goal: unreachable";
  TickDecision d = m.Step(in);
  EXPECT_EQ(d.state, MissionState::kFailed);
  EXPECT_EQ(d.reason, in.route_error);
  MissionConfig c;
  c.max_sim_s = 10;
  MissionMachine slow(c);
  slow.Start();
  EXPECT_EQ(slow.Step(Tick(11, 0, Health::kLocalizing)).state, MissionState::kFailed);
  MissionMachine wandering({});
  wandering.Start();
  TickInput far = Tick(50, 2, Health::kLocalizing);
  far.distance_m = 399;
  EXPECT_EQ(wandering.Step(far).state, MissionState::kLocalizing);
  far.distance_m = 401;
  const TickDecision gave_up = wandering.Step(far);
  EXPECT_EQ(gave_up.state, MissionState::kFailed);
  EXPECT_NE(gave_up.reason.find("could not localize"), std::string::npos);
  MissionMachine cancelled({});
  cancelled.Start();
  cancelled.Cancel();
  EXPECT_EQ(cancelled.Step(Tick(0, 0, Health::kLocalizing)).state, MissionState::kCancelled);
  c.arrival_radius_m = -1;
  EXPECT_FALSE(ValidateMissionConfig(c).ok());
  MissionConfig bad;
  bad.arrival_offset_m = 0.1;  // below the radius
  EXPECT_FALSE(ValidateMissionConfig(bad).ok());
  bad = {};
  bad.max_drive_variance_m2 = std::nan("");
  EXPECT_FALSE(ValidateMissionConfig(bad).ok());
  bad = {};
  bad.uncertain_speed_m_s = 0;
  EXPECT_FALSE(ValidateMissionConfig(bad).ok());
  EXPECT_TRUE(ValidateMissionConfig({}).ok());
}

// A BEV ESDF like perception's (30 m x 15 m, car at the origin facing +x) whose cells hold the
// signed distance to the nearest edge of the roads given as boxes [x0, x1] x [y0, y1].
perception::Grid Roads(const std::vector<std::array<double, 4>>& boxes) {
  perception::Grid g;
  g.x_min = -10;
  g.y_min = -7.5;
  g.resolution_m = 0.25;
  g.rows = 120;
  g.cols = 60;
  g.data.assign(g.rows * g.cols, -1.0f);
  for (int r = 0; r < g.rows; ++r) {
    for (int c = 0; c < g.cols; ++c) {
      const Eigen::Vector2d p = g.CellCenter(r, c);
      float best = -1.0f;
      for (const auto& b : boxes) {
        const double inside = std::min({p.x() - b[0], b[1] - p.x(), p.y() - b[2], b[3] - p.y()});
        best = std::max(best, static_cast<float>(inside));
      }
      g.at(r, c) = best;
    }
  }
  return g;
}

TEST(CreepController, SteersTowardTheRoadMiddleAndStopsWithoutRoad) {
  // A 6 m road whose middle is 2 m to the left.
  perception::Grid g = Roads({{-10, 20, -1, 5}});
  CreepOptions o;
  const planner::Command c = CreepCommand(&g, 0.0, o);
  EXPECT_GT(c.steer, 0.05);
  EXPECT_GT(c.throttle, 0.5);
  const planner::Command fast = CreepCommand(&g, 4.0, o);
  EXPECT_GT(fast.brake, 0.0);
  std::fill(g.data.begin(), g.data.end(), -1.0f);
  EXPECT_GT(CreepCommand(&g, 1.0, o).brake, 0.0);
  EXPECT_GT(CreepCommand(nullptr, 1.0, o).brake, 0.0);
}

TEST(CreepController, TurnsWhereTheRoadGoesOnAndStopsAtADeadEnd) {
  CreepOptions o;
  // A T-junction: the car (at the origin) nears the end of its street (9 m ahead), where a 7 m
  // street runs off to the left only (x 2..9). (Nearer the end than this a car with a 5 m turning
  // radius would touch the far side: it stops instead, see DoesNotAimThroughAGapNarrowerThanTheCar.)
  const perception::Grid t = Roads({{-10, 9, -3.5, 3.5}, {2, 9, -3.5, 7.5}});
  planner::Command c = CreepCommand(&t, 1.0, o);
  EXPECT_GT(c.steer, 0.1) << "turns left into the side street";
  EXPECT_GT(c.throttle, 0.0);
  // The same to the right.
  const perception::Grid right = Roads({{-10, 9, -3.5, 3.5}, {2, 9, -7.5, 3.5}});
  EXPECT_LT(CreepCommand(&right, 1.0, o).steer, -0.1);
  // A straight street still goes straight.
  const perception::Grid straight = Roads({{-10, 20, -3.5, 3.5}});
  EXPECT_NEAR(CreepCommand(&straight, 1.0, o).steer, 0.0, 0.05);
  // A dead end 3 m ahead: no way on, a stop.
  const perception::Grid dead_end = Roads({{-10, 3, -3.5, 3.5}});
  const planner::Command stop = CreepCommand(&dead_end, 1.0, o);
  EXPECT_GT(stop.brake, 0.0);
  EXPECT_EQ(stop.throttle, 0.0);
}

TEST(CreepController, DoesNotAimThroughAGapNarrowerThanTheCar) {
  // A 7 m road with a wall across it 4 m ahead, open beyond, a 1.4 m gap in its middle: the road's
  // middle 6 m ahead is open and straight ahead, but the car does not fit through.
  perception::Grid mask = Roads({{-10, 20, -3.5, 3.5}});
  for (int r = 0; r < mask.rows; ++r) {
    for (int col = 0; col < mask.cols; ++col) {
      const Eigen::Vector2d p = mask.CellCenter(r, col);
      const bool wall = p.x() > 4.0 && p.x() < 4.5 && std::abs(p.y()) > 0.7;
      mask.at(r, col) = mask.at(r, col) > 0 && !wall ? 1.0f : 0.0f;
    }
  }
  const perception::Grid esdf = perception::ComputeEsdf(mask);
  CreepOptions o;
  const planner::Command c = CreepCommand(&esdf, 1.0, o);
  EXPECT_GT(c.brake, 0.0);
  EXPECT_EQ(c.throttle, 0.0);
  // With a 3 m gap the car drives through it.
  for (int r = 0; r < mask.rows; ++r) {
    for (int col = 0; col < mask.cols; ++col) {
      const Eigen::Vector2d p = mask.CellCenter(r, col);
      if (p.x() > 4.0 && p.x() < 4.5 && std::abs(p.y()) <= 1.5) mask.at(r, col) = 1.0f;
    }
  }
  const perception::Grid wide = perception::ComputeEsdf(mask);
  const planner::Command go = CreepCommand(&wide, 1.0, o);
  EXPECT_GT(go.throttle, 0.0);
  EXPECT_NEAR(go.steer, 0.0, 0.05);
}

TEST(MissionMachine, ACreepThatStandsTooLongFails) {
  MissionConfig cfg;
  cfg.max_creep_standing_s = 10;
  MissionMachine m(cfg);
  m.Start();
  EXPECT_EQ(m.Step(Tick(0, 1.0, Health::kLocalizing)).drive, DriveMode::kCreep);
  EXPECT_EQ(m.Step(Tick(5, 0.0, Health::kLocalizing)).state, MissionState::kLocalizing);
  EXPECT_EQ(m.Step(Tick(14, 0.0, Health::kLocalizing)).state, MissionState::kLocalizing);
  EXPECT_EQ(m.Step(Tick(15, 1.0, Health::kLocalizing)).state, MissionState::kLocalizing);  // moving again: reset
  EXPECT_EQ(m.Step(Tick(20, 0.0, Health::kLocalizing)).state, MissionState::kLocalizing);
  const TickDecision d = m.Step(Tick(31, 0.0, Health::kLocalizing));
  EXPECT_EQ(d.state, MissionState::kFailed);
  EXPECT_NE(d.reason.find("stuck while localizing"), std::string::npos) << d.reason;
}

}  // namespace
}  // namespace altpilot::pilot
