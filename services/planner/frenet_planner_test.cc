// Frenet sampling: limits of every feasible candidate, obstacle avoidance, stopping, fallbacks.
#include "services/planner/frenet_planner.h"

#include <cmath>

#include <gtest/gtest.h>

#include "services/planner/internal/frenet_polynomials.h"
#include "services/planner/internal/polyline.h"
#include "services/planner/internal/reference_line.h"

namespace altpilot::planner {
namespace {

Route MakeRoute(const std::vector<Eigen::Vector2d>& corners) {
  Route r;
  r.polyline = internal::Densify(corners, 1.0);
  r.stations = internal::ArcLengths(r.polyline);
  r.length_m = r.stations.back();
  r.goal_on_road = r.polyline.back();
  return r;
}

Route StraightRoute(double length) { return MakeRoute({{0, 0}, {length, 0}}); }

// Counter-clockwise arc of `radius` about (0, radius), starting at the origin heading east.
Route ArcRoute(double radius, double angle_rad) {
  std::vector<Eigen::Vector2d> pts;
  const int n = static_cast<int>(std::ceil(radius * angle_rad));
  for (int i = 0; i <= n; ++i) {
    const double a = angle_rad * i / n;
    pts.emplace_back(radius * std::sin(a), radius - radius * std::cos(a));
  }
  return MakeRoute(pts);
}

// Clearance of a straight corridor |y| < half_width.
ClearanceFn Corridor(double half_width) {
  return [half_width](const Eigen::Vector2d& p) { return half_width - std::abs(p.y()); };
}

// Clearance of the ring road radius ± half_width about (0, radius).
ClearanceFn RingCorridor(double radius, double half_width) {
  return
      [=](const Eigen::Vector2d& p) { return half_width - std::abs((p - Eigen::Vector2d(0, radius)).norm() - radius); };
}

FrenetPlanner Planner(const FrenetOptions& o = {}) {
  auto p = FrenetPlanner::Create(o);
  EXPECT_TRUE(p.ok()) << p.status();
  return *p;
}

// Every feasible candidate obeys every limit at every point, including the clearance of all discs.
void ExpectFeasibleCandidatesRespectLimits(const FrenetPlanner& planner, const Route& route, const PlanningInput& in,
                                           const ClearanceFn& clearance, int* feasible, int* clearance_rejects) {
  const FrenetOptions& o = planner.options();
  auto candidates = planner.Candidates(route, in, clearance);
  ASSERT_TRUE(candidates.ok()) << candidates.status();
  const double required = 0.5 * o.limits.width_m + o.clearance_margin_m;
  for (const FrenetCandidate& c : *candidates) {
    if (c.rejection == Rejection::kClearance) ++*clearance_rejects;
    if (c.rejection != Rejection::kNone) continue;
    ++*feasible;
    ASSERT_GE(c.trajectory.points.size(), 2u);
    // The first point is the given start state; everything after it was chosen. The kinematic
    // limits hold over the candidate's horizon, the clearance over the whole trajectory.
    for (size_t i = 1; i < c.trajectory.points.size(); ++i) {
      const TrajectoryPoint& p = c.trajectory.points[i];
      SCOPED_TRACE(::testing::Message() << "d_end " << c.lateral_offset_m << " T " << c.horizon_s << " v "
                                        << c.target_speed_m_s << " t " << p.t_s);
      for (double off : o.clearance_offsets_m) {
        const Eigen::Vector2d disc = p.position + off * Eigen::Vector2d(std::cos(p.yaw_rad), std::sin(p.yaw_rad));
        EXPECT_GE(clearance(disc), required);
      }
      if (p.t_s > c.horizon_s + 1e-9) continue;
      EXPECT_LE(std::abs(p.curvature_1_m), o.limits.MaxCurvature() + 1e-9);
      EXPECT_LE(p.speed_m_s, o.limits.max_speed_m_s + 1e-9);
      EXPECT_LE(p.accel_m_s2, o.accel_limit_fraction * o.limits.max_accel_m_s2 + 1e-9);
      EXPECT_GE(p.accel_m_s2, -o.accel_limit_fraction * o.limits.max_brake_m_s2 - 1e-9);
      EXPECT_LE(p.speed_m_s * p.speed_m_s * std::abs(p.curvature_1_m), o.max_lateral_accel_m_s2 + 1e-9);
      EXPECT_GE(p.s_d, -0.01);
    }
  }
}

TEST(PlannerFrenet, EveryFeasibleCandidateRespectsTheLimitsAndStaysOnTheRoad) {
  const FrenetPlanner planner = Planner();
  int feasible = 0, clearance_rejects = 0;
  // A narrow straight road (the car may be at most 1 m off its centre) from several states.
  const Route straight = StraightRoute(300);
  for (double v : {0.0, 4.0, 9.0, 14.5}) {
    for (double y : {0.0, 0.6, -0.9}) {
      ExpectFeasibleCandidatesRespectLimits(planner, straight, {geo::Pose2(20, y, 0.05), v, 0.0, 20.0}, Corridor(2.2),
                                            &feasible, &clearance_rejects);
    }
  }
  // A tight ring (R = 12 m, κ = 0.083) entered too fast: curvature and lateral acceleration bite.
  const Route ring = ArcRoute(12, 12.0);
  for (double v : {3.0, 6.5, 7.5}) {
    ExpectFeasibleCandidatesRespectLimits(planner, ring, {geo::Pose2(0, 0, 0), v, 0.0, 0.0}, RingCorridor(12, 3.0),
                                          &feasible, &clearance_rejects);
  }
  EXPECT_GT(feasible, 100);
  EXPECT_GT(clearance_rejects, 100);
}

TEST(PlannerFrenet, CountsRejectionsByReasonAndFlagsLimitViolations) {
  const FrenetPlanner planner = Planner();
  // Well inside a long tight ring (R = 12 m, 2 turns), a little fast for it.
  const Route ring = ArcRoute(12, 12.0);
  const geo::Pose2 pose(12 * std::sin(1.0), 12 - 12 * std::cos(1.0), 1.0);
  auto plan = planner.Plan(ring, {pose, 6.5, 0.0, 12.0}, RingCorridor(12, 3.0));
  ASSERT_TRUE(plan.ok()) << plan.status();
  int sum = 0;
  for (int r = 1; r < kRejectionCount; ++r) sum += plan->rejections[r];
  EXPECT_EQ(sum, plan->rejected);
  EXPECT_GT(plan->sampled, plan->rejected);
  EXPECT_GT(plan->rejected_for(Rejection::kLateralAcceleration), 0);
  // The desired speed respects the ring's comfortable curve speed sqrt(a_lat · R).
  EXPECT_LE(plan->desired_speed_m_s, std::sqrt(2.0 * 12.0) + 0.2);
}

TEST(PlannerFrenet, ObstacleOnTheCenterlineMakesThePathSwerve) {
  const FrenetPlanner planner = Planner();
  const Route route = StraightRoute(200);
  const PlanningInput in{geo::Pose2(0, 0, 0), 6.0, 0.0, 0.0};
  const Eigen::Vector2d pole(20.0, -0.2);
  auto with_pole = [&](const Eigen::Vector2d& p) { return std::min(4.0 - std::abs(p.y()), (p - pole).norm() - 0.1); };
  auto free = planner.Plan(route, in, Corridor(4.0));
  auto blocked = planner.Plan(route, in, with_pole);
  ASSERT_TRUE(free.ok() && blocked.ok());
  ASSERT_FALSE(free->emergency_stop);
  ASSERT_FALSE(blocked->emergency_stop);
  double free_max = 0, blocked_max = 0, closest = 1e9;
  for (const auto& p : free->trajectory.points) free_max = std::max(free_max, std::abs(p.position.y()));
  for (const auto& p : blocked->trajectory.points) {
    blocked_max = std::max(blocked_max, std::abs(p.position.y()));
    closest = std::min(closest, (p.position - pole).norm());
  }
  EXPECT_LT(free_max, 0.05);
  EXPECT_GT(blocked->chosen.lateral_offset_m, 1.0);  // around the pole on its free (left) side
  EXPECT_GT(blocked_max, 1.0);
  EXPECT_GT(closest, 1.2);
  EXPECT_GT(blocked->rejected_for(Rejection::kClearance), 0);
  // It still goes forward, past the pole.
  EXPECT_GT(blocked->trajectory.points.back().position.x(), pole.x());
}

TEST(PlannerFrenet, StopsAtTheRouteEnd) {
  const FrenetPlanner planner = Planner();
  const Route route = StraightRoute(25);
  auto plan = planner.Plan(route, {geo::Pose2(5, 0, 0), 5.0, 0.0, 5.0}, Corridor(4.0));
  ASSERT_TRUE(plan.ok());
  ASSERT_FALSE(plan->emergency_stop);
  EXPECT_TRUE(plan->stopping);
  EXPECT_NEAR(plan->remaining_m, 20.0, 1e-9);
  const TrajectoryPoint& last = plan->trajectory.points.back();
  EXPECT_NEAR(last.position.x(), 25.0, 0.05);
  EXPECT_NEAR(last.speed_m_s, 0.0, 1e-6);
  for (const auto& p : plan->trajectory.points) EXPECT_LE(p.position.x(), 25.0 + 0.05);
  // Far from the end, no stopping; the desired speed obeys v² ≤ 2·a_comfort·remaining.
  const Route long_route = StraightRoute(60);
  auto cruise = planner.Plan(long_route, {geo::Pose2(0, 0, 0), 3.0, 0.0, 0.0}, Corridor(4.0));
  ASSERT_TRUE(cruise.ok());
  EXPECT_FALSE(cruise->stopping);
  EXPECT_NEAR(cruise->desired_speed_m_s, 8.0, 1e-9);
  auto near_end = planner.Plan(long_route, {geo::Pose2(45, 0, 0), 3.0, 0.0, 45.0}, Corridor(4.0));
  ASSERT_TRUE(near_end.ok());
  EXPECT_NEAR(near_end->desired_speed_m_s, std::sqrt(2 * 1.5 * 15.0), 0.1);
}

TEST(PlannerFrenet, ASpeedCapLowersTheDesiredSpeedAndEveryCandidatesEndSpeed) {
  const FrenetPlanner planner = Planner();
  const Route route = StraightRoute(200);
  auto capped = planner.Plan(route, {geo::Pose2(0, 0, 0), 3.0, 0.0, 0.0, 4.0}, Corridor(4.0));
  ASSERT_TRUE(capped.ok()) << capped.status();
  EXPECT_NEAR(capped->desired_speed_m_s, 4.0, 1e-9);
  EXPECT_FALSE(capped->emergency_stop);
  EXPECT_LE(capped->trajectory.points.back().speed_m_s, 4.0 + 1.0 + 1e-9);  // the sampled offsets around it
  auto above_cruise = planner.Plan(route, {geo::Pose2(0, 0, 0), 3.0, 0.0, 0.0, 20.0}, Corridor(4.0));
  ASSERT_TRUE(above_cruise.ok());
  EXPECT_NEAR(above_cruise->desired_speed_m_s, 8.0, 1e-9) << "a cap above cruise changes nothing";
  EXPECT_TRUE(absl::IsInvalidArgument(planner.Plan(route, {geo::Pose2(0, 0, 0), 3, 0, 0, -1}, nullptr).status()));
  EXPECT_TRUE(absl::IsInvalidArgument(planner.Plan(route, {geo::Pose2(0, 0, 0), 3, 0, 0, NAN}, nullptr).status()));
}

TEST(PlannerFrenet, AllCandidatesRejectedGivesAnEmergencyStop) {
  const FrenetPlanner planner = Planner();
  auto wall = [](const Eigen::Vector2d& p) { return p.x() > 8.0 ? -1.0 : 4.0; };
  auto plan = planner.Plan(StraightRoute(100), {geo::Pose2(0, 0, 0), 8.0, 0.0, 0.0}, wall);
  ASSERT_TRUE(plan.ok()) << plan.status();
  EXPECT_TRUE(plan->emergency_stop);
  EXPECT_TRUE(plan->trajectory.emergency_stop);
  EXPECT_EQ(plan->rejected, plan->sampled);
  EXPECT_GT(plan->rejected_for(Rejection::kClearance), 0);
  const auto& pts = plan->trajectory.points;
  ASSERT_GE(pts.size(), 2u);
  EXPECT_NEAR(pts.back().speed_m_s, 0.0, 1e-9);
  EXPECT_NEAR(pts.back().position.x(), 8.0 * 8.0 / (2 * 6.0), 1e-6);  // full braking at 6 m/s²
}

TEST(PlannerFrenet, UnknownClearanceIsAllowedButCosts) {
  const FrenetPlanner planner = Planner();
  const Route route = StraightRoute(100);
  const PlanningInput in{geo::Pose2(0, 0, 0), 5.0, 0.0, 0.0};
  auto unknown = planner.Plan(route, in, [](const Eigen::Vector2d&) { return NAN; });
  auto none = planner.Plan(route, in, nullptr);
  ASSERT_TRUE(unknown.ok() && none.ok());
  EXPECT_FALSE(unknown->emergency_stop);
  EXPECT_EQ(unknown->rejected, none->rejected);
  EXPECT_NEAR(unknown->trajectory.cost, none->trajectory.cost + planner.options().w_unknown, 1e-9);
}

TEST(PlannerFrenet, StartsFromRestOffTheLineAndIsDeterministic) {
  const FrenetPlanner planner = Planner();
  const Route route = StraightRoute(100);
  const PlanningInput in{geo::Pose2(2, 0.8, 0.0), 0.0, 0.0, 2.0};
  auto a = planner.Plan(route, in, Corridor(4.0));
  auto b = planner.Plan(route, in, Corridor(4.0));
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_FALSE(a->emergency_stop);
  EXPECT_GT(a->trajectory.points.back().position.x(), 3.0);  // it gets going
  ASSERT_EQ(a->trajectory.points.size(), b->trajectory.points.size());
  for (size_t i = 0; i < a->trajectory.points.size(); ++i) {
    EXPECT_EQ(a->trajectory.points[i].position, b->trajectory.points[i].position);
    EXPECT_EQ(a->trajectory.points[i].speed_m_s, b->trajectory.points[i].speed_m_s);
  }
}

TEST(PlannerFrenet, BadInputAndOptionsAreInvalidArgument) {
  const FrenetPlanner planner = Planner();
  const Route route = StraightRoute(50);
  EXPECT_TRUE(absl::IsInvalidArgument(planner.Plan(route, {geo::Pose2(NAN, 0, 0), 1, 0, 0}, nullptr).status()));
  EXPECT_TRUE(absl::IsInvalidArgument(planner.Plan(route, {geo::Pose2(0, 0, 0), -1, 0, 0}, nullptr).status()));
  EXPECT_TRUE(absl::IsInvalidArgument(planner.Plan(Route{}, {geo::Pose2(0, 0, 0), 1, 0, 0}, nullptr).status()));
  FrenetOptions o;
  o.horizons_s = {};
  EXPECT_TRUE(absl::IsInvalidArgument(FrenetPlanner::Create(o).status()));
  o = {};
  o.w_offset = -1;
  EXPECT_TRUE(absl::IsInvalidArgument(FrenetPlanner::Create(o).status()));
  o = {};
  o.limits.max_steer_rad = 2.0;
  EXPECT_TRUE(absl::IsInvalidArgument(FrenetPlanner::Create(o).status()));
}

TEST(PlannerFrenet, PolynomialsMeetTheirBoundaryConditions) {
  const auto q = internal::Polynomial::Quintic(1.0, 2.0, -0.5, 10.0, 0.5, 0.2, 3.0);
  EXPECT_NEAR(q.Value(0), 1.0, 1e-12);
  EXPECT_NEAR(q.D1(0), 2.0, 1e-12);
  EXPECT_NEAR(q.D2(0), -0.5, 1e-12);
  EXPECT_NEAR(q.Value(3), 10.0, 1e-9);
  EXPECT_NEAR(q.D1(3), 0.5, 1e-9);
  EXPECT_NEAR(q.D2(3), 0.2, 1e-9);
  const auto r = internal::Polynomial::Quartic(0.0, 3.0, 1.0, 8.0, 0.0, 4.0);
  EXPECT_NEAR(r.D1(0), 3.0, 1e-12);
  EXPECT_NEAR(r.D2(0), 1.0, 1e-12);
  EXPECT_NEAR(r.D1(4), 8.0, 1e-9);
  EXPECT_NEAR(r.D2(4), 0.0, 1e-9);
}

TEST(PlannerFrenet, ReferenceLineRoundsCornersWithFilletsThatDoNotSlide) {
  const Route l_shape = MakeRoute({{0, 0}, {50, 0}, {50, 50}});
  const internal::ReferenceLineOptions o{0.5, 6.0, 2.6, 2.0, 2};
  const auto line = internal::ReferenceLine::Build(l_shape.polyline, l_shape.stations, 0.0, 100.0, 0.0, o);
  double max_kappa = 0, apex = 1e9;
  for (double s = 0; s <= line.length(); s += 0.25) {
    max_kappa = std::max(max_kappa, std::abs(line.At(s).curvature));
    apex = std::min(apex, (line.At(s).point - Eigen::Vector2d(50, 0)).norm());
  }
  EXPECT_LT(max_kappa, 1.0 / 6.0 * 1.1);                                  // the fillet's curvature, not a kink
  EXPECT_NEAR(apex, 6.0 * (std::sqrt(2.0) - 1), 0.3);                     // cuts the corner by R(√2 − 1)
  EXPECT_TRUE(line.At(10).point.isApprox(Eigen::Vector2d(10, 0), 1e-9));  // straights stay put
  EXPECT_NEAR(line.At(10).heading, 0.0, 1e-9);
  EXPECT_NEAR(line.FromRouteStation(100.0), line.length(), 1e-6);
  // Sliding the window start does not move the fillet.
  const auto later = internal::ReferenceLine::Build(l_shape.polyline, l_shape.stations, 40.0, 100.0, 0.0, o);
  for (double route_s : {46.0, 50.0, 54.0, 60.0}) {
    EXPECT_LT((line.At(line.FromRouteStation(route_s)).point - later.At(later.FromRouteStation(route_s)).point).norm(),
              0.05)
        << "at route station " << route_s;
  }
  // An OSM-style curve (vertices every 5°) keeps its radius.
  const Route arc = ArcRoute(25, M_PI / 2);
  std::vector<Eigen::Vector2d> coarse;
  for (int deg = 0; deg <= 90; deg += 5)
    coarse.push_back({25 * std::sin(deg * M_PI / 180), 25 - 25 * std::cos(deg * M_PI / 180)});
  const Route osm_arc = MakeRoute(coarse);
  const auto curve = internal::ReferenceLine::Build(osm_arc.polyline, osm_arc.stations, 0.0, osm_arc.length_m, 0.0, o);
  for (double s = 10; s < curve.length() - 10; s += 1.0) EXPECT_NEAR(curve.At(s).curvature, 1.0 / 25, 0.01) << s;
  (void)arc;
}

}  // namespace
}  // namespace altpilot::planner
