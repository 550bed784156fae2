// Stanley steering and the PID speed loop on simulated plants; one-step tracking decisions.
#include "services/planner/controllers.h"

#include <cmath>

#include <gtest/gtest.h>

#include "services/sim/vehicle_model.h"

namespace altpilot::planner {
namespace {

constexpr double kDt = 0.1;  // control period (s)

geo::Pose2 FrontAxle(const geo::Pose2& rear, double wheelbase) {
  return geo::Pose2(rear * Eigen::Vector2d(wheelbase, 0.0), rear.theta());
}

// Drives the simulator's kinematic bicycle (steering slew-limited) with Stanley on `path` at a
// constant speed; returns the front axle's distance error per step from `error_of`.
template <typename ErrorOf>
std::vector<double> DriveStanley(const std::vector<PathPoint>& path, geo::Pose2 start, double speed, double seconds,
                                 ErrorOf error_of) {
  const sim::VehicleOptions vehicle;
  sim::VehicleState state{start, speed, 0.0};
  std::vector<double> errors;
  for (int k = 0; k < static_cast<int>(seconds / kDt); ++k) {
    const StanleyResult r = StanleySteer(FrontAxle(state.pose, vehicle.wheelbase_m), state.speed_m_s, path, {});
    state = sim::StepVehicle(state, {r.steer_rad, 0.0, 0.0}, kDt, vehicle);
    state.speed_m_s = speed;  // the test holds the speed; only steering is under test
    errors.push_back(error_of(FrontAxle(state.pose, vehicle.wheelbase_m).translation()));
  }
  return errors;
}

double MaxAbsFrom(const std::vector<double>& v, size_t from) {
  double m = 0;
  for (size_t i = from; i < v.size(); ++i) m = std::max(m, std::abs(v[i]));
  return m;
}

TEST(PlannerStanley, ConvergesOntoAStraightLineFromAnOffset) {
  std::vector<PathPoint> line;
  for (int i = 0; i <= 400; ++i) line.push_back({{0.5 * i, 0.0}, 0.0});
  const auto errors =
      DriveStanley(line, geo::Pose2(0, 1.5, 0.3), 5.0, 14.0, [](const Eigen::Vector2d& p) { return p.y(); });
  EXPECT_GT(std::abs(errors.front()), 1.0);
  EXPECT_LT(MaxAbsFrom(errors, 80), 0.2);  // after 8 s and until 14 s
  EXPECT_LT(std::abs(errors.back()), 0.05);
}

TEST(PlannerStanley, ConvergesOntoACircleArcFromAnOffset) {
  const double radius = 20.0;
  const Eigen::Vector2d centre(0.0, radius);
  std::vector<PathPoint> circle;
  for (int i = 0; i <= 1000; ++i) {
    const double a = i * 0.5 / radius;  // arc length 0.5 m per point, counter-clockwise from the origin
    circle.push_back({centre + radius * Eigen::Vector2d(std::sin(a), -std::cos(a)), a});
  }
  // Start 1 m outside the circle, heading along it.
  const auto errors = DriveStanley(circle, geo::Pose2(-2.7, -1.0, 0.0), 5.0, 16.0,
                                   [&](const Eigen::Vector2d& p) { return (p - centre).norm() - radius; });
  EXPECT_GT(std::abs(errors.front()), 0.8);
  EXPECT_LT(MaxAbsFrom(errors, 100), 0.2);  // after 10 s and until 16 s
}

TEST(PlannerStanley, SteersTowardThePathAndClamps) {
  std::vector<PathPoint> line{{{0, 0}, 0.0}, {{50, 0}, 0.0}};
  const StanleyResult on = StanleySteer(geo::Pose2(10, 0, 0), 5.0, line, {});
  EXPECT_NEAR(on.steer_rad, 0.0, 1e-12);
  EXPECT_NEAR(on.station_m, 10.0, 1e-12);
  const StanleyResult left = StanleySteer(geo::Pose2(10, 1.0, 0), 5.0, line, {});
  EXPECT_NEAR(left.cross_track_m, 1.0, 1e-12);
  EXPECT_NEAR(left.steer_rad, std::atan2(-1.5 * 1.0, 1.0 + 5.0), 1e-12);  // δ = ψe + atan2(k·e, k_soft + v)
  const StanleyResult yawed = StanleySteer(geo::Pose2(10, 0, -0.2), 5.0, line, {});
  EXPECT_NEAR(yawed.heading_error_rad, 0.2, 1e-12);
  EXPECT_NEAR(yawed.steer_rad, 0.2, 1e-12);
  const StanleyResult far = StanleySteer(geo::Pose2(10, -30, 0), 0.0, line, {});
  EXPECT_NEAR(far.steer_rad, 0.6, 1e-12);  // clamped
}

// τ·ẏ = −y + u + w: a first-order plant with a constant disturbance w (like drag).
double Settle(const PidGains& gains, double setpoint, double seconds) {
  Pid pid(gains);
  double y = 0.0;
  const double tau = 2.0, w = -0.8, dt = 0.05;
  for (int k = 0; k < static_cast<int>(seconds / dt); ++k) {
    const double u = pid.Step(setpoint - y, dt);
    y += dt / tau * (-y + u + w);
  }
  return setpoint - y;
}

TEST(PlannerPid, SettlesAFirstOrderPlantWithoutSteadyStateError) {
  const PidGains pi{2.0, 1.0, 0.1, -10.0, 10.0};
  EXPECT_LT(std::abs(Settle(pi, 3.0, 30.0)), 1e-3);
  // Without the integral term the disturbance leaves a steady-state error.
  EXPECT_GT(std::abs(Settle({2.0, 0.0, 0.1, -10.0, 10.0}, 3.0, 30.0)), 0.3);
}

TEST(PlannerPid, ConditionalIntegrationPreventsWindup) {
  Pid pid({1.0, 1.0, 0.0, -1.0, 1.0});
  // A large error saturates the output: after the first steps the integral stops growing.
  for (int k = 0; k < 100; ++k) EXPECT_NEAR(pid.Step(5.0, 0.1), 1.0, 1e-12);
  EXPECT_LT(pid.integral(), 0.1);
  // When the error reverses the output leaves saturation at once.
  EXPECT_LT(pid.Step(-0.5, 0.1), 0.0);
  // Integrating back out of saturation is allowed.
  Pid low({1.0, 1.0, 0.0, -1.0, 1.0});
  for (int k = 0; k < 50; ++k) low.Step(-5.0, 0.1);
  const double before = low.integral();
  low.Step(0.5, 0.1);
  EXPECT_GT(low.integral(), before);
  // Bad time steps change nothing.
  const double kept = low.integral();
  low.Step(1.0, 0.0);
  low.Step(1.0, NAN);
  EXPECT_EQ(low.integral(), kept);
}

Trajectory StraightTrajectory(double x0, double v0, double accel, double seconds) {
  Trajectory t;
  for (int k = 0; k <= static_cast<int>(seconds / kDt); ++k) {
    const double time = k * kDt, v = std::max(0.0, v0 + accel * time);
    TrajectoryPoint p;
    p.t_s = time;
    p.position = {x0 + v0 * time + 0.5 * accel * time * time, 0.0};
    p.speed_m_s = v;
    p.accel_m_s2 = accel;
    t.points.push_back(p);
  }
  return t;
}

TEST(PlannerTracking, ThrottleBrakeAndFullStopDecisions) {
  const TrackingOptions o;
  const Pid pid(o.speed_pid);
  // Faster trajectory ahead: throttle, no brake.
  auto go = TrackTrajectory(geo::Pose2(0, 0, 0), 2.0, StraightTrajectory(0, 2.0, 1.0, 4.0), o, pid, kDt);
  EXPECT_GT(go.command.throttle, 0.0);
  EXPECT_EQ(go.command.brake, 0.0);
  EXPECT_NEAR(go.target_speed_m_s, 2.5, 1e-9);  // 0.5 s ahead
  // Slower trajectory: brake, no throttle.
  auto slow = TrackTrajectory(geo::Pose2(0, 0, 0), 8.0, StraightTrajectory(0, 5.0, -1.0, 4.0), o, pid, kDt);
  EXPECT_GT(slow.command.brake, 0.0);
  EXPECT_EQ(slow.command.throttle, 0.0);
  // Arrived where the trajectory stands still: full brake.
  auto stop = TrackTrajectory(geo::Pose2(0, 0, 0), 0.1, StraightTrajectory(0, 0.0, 0.0, 4.0), o, pid, kDt);
  EXPECT_TRUE(stop.full_brake);
  EXPECT_EQ(stop.command.brake, 1.0);
  // Emergency stops and empty trajectories brake fully.
  Trajectory emergency = StraightTrajectory(0, 5.0, -6.0, 1.0);
  emergency.emergency_stop = true;
  EXPECT_EQ(TrackTrajectory(geo::Pose2(0, 0, 0), 5.0, emergency, o, pid, kDt).command.brake, 1.0);
  EXPECT_EQ(TrackTrajectory(geo::Pose2(0, 0, 0), 5.0, Trajectory{}, o, pid, kDt).command.brake, 1.0);
  // Steering comes from the front-axle path: a car left of the trajectory steers right.
  auto left = TrackTrajectory(geo::Pose2(0, 1.0, 0), 5.0, StraightTrajectory(0, 5.0, 0.0, 4.0), o, pid, kDt);
  EXPECT_LT(left.command.steer, 0.0);
  EXPECT_NEAR(left.cross_track_m, 1.0, 1e-9);
  EXPECT_TRUE(ValidateTrackingOptions(o).ok());
  TrackingOptions bad;
  bad.speed_pid.output_min = 5.0;
  EXPECT_TRUE(absl::IsInvalidArgument(ValidateTrackingOptions(bad)));
}

// Rear-axle path: 20 m east, a 90° left arc of radius 6 m, then north.
Eigen::Vector2d CornerPath(double s, double* yaw, double* curvature) {
  const double radius = 6.0, arc = radius * M_PI / 2;
  if (s < 20) {
    *yaw = *curvature = 0.0;
    return {s, 0};
  }
  if (s < 20 + arc) {
    const double a = (s - 20) / radius;
    *yaw = a;
    *curvature = 1 / radius;
    return {20 + radius * std::sin(a), radius - radius * std::cos(a)};
  }
  *yaw = M_PI / 2;
  *curvature = 0.0;
  return {20 + radius, radius + (s - 20 - arc)};
}

TEST(PlannerTracking, FollowsATrajectoryIntoATightArc) {
  const double v = 3.0;
  const TrackingOptions o;
  const sim::VehicleOptions vehicle;
  sim::VehicleState state{geo::Pose2(0, 0, 0), v, 0.0};
  Pid pid(o.speed_pid);
  double worst = 0.0, last = 0.0;
  for (int step = 0; step < 150; ++step) {
    // The trajectory from the path point nearest the car, at constant speed.
    double s_near = 0.0, best = 1e9, yaw = 0.0, curvature = 0.0;
    for (double s = 0; s < 60; s += 0.02) {
      const double d = (CornerPath(s, &yaw, &curvature) - state.pose.translation()).norm();
      if (d < best) best = d, s_near = s;
    }
    if (s_near > 18 && s_near < 32) worst = std::max(worst, best);
    last = best;
    Trajectory t;
    for (int i = 0; i <= 40; ++i) {
      TrajectoryPoint p;
      p.t_s = i * kDt;
      p.position = CornerPath(s_near + v * p.t_s, &p.yaw_rad, &p.curvature_1_m);
      p.speed_m_s = v;
      t.points.push_back(p);
    }
    const TrackingResult r = TrackTrajectory(state.pose, state.speed_m_s, t, o, pid, kDt);
    pid = r.pid;
    state = sim::StepVehicle(state, {r.command.steer, 0.0, 0.0}, kDt, vehicle);
    state.speed_m_s = v;
  }
  // The steering slew (0.8 rad/s) lags at the curvature steps; afterwards the error dies out.
  EXPECT_LT(worst, 0.45);
  EXPECT_LT(last, 0.05);
  EXPECT_GT(state.pose.y(), 20.0);  // it made the turn
}

}  // namespace
}  // namespace altpilot::planner
