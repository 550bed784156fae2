// The planner's proto conversion: the ESDF's layout and frame, and the validation of Plan inputs.
#include "services/planner/server/serialization.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace altpilot::planner::server {
namespace {

// 3 rows (along y) × 4 columns (along x) at 0.5 m from (x, y) = (1, -1): cell (r, c) = 10·r + c.
v1::Grid2 NumberedGrid() {
  v1::Grid2 g;
  g.mutable_origin()->set_x(1.0);
  g.mutable_origin()->set_y(-1.0);
  g.set_resolution_m(0.5);
  g.set_rows(3);
  g.set_cols(4);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) g.add_data(static_cast<float>(10 * r + c));
  }
  return g;
}

v1::PlanRequest ValidRequest() {
  v1::PlanRequest r;
  r.set_route_id("route-1");
  r.mutable_pose()->mutable_pose()->set_x(3.0);
  r.set_speed_m_s(2.0);
  r.set_dt_s(0.1);
  return r;
}

TEST(PlannerSerialization, EsdfColumnsRunAlongXAndRowsAlongY) {
  auto grid = EsdfFromProto(NumberedGrid(), "esdf");
  ASSERT_TRUE(grid.ok()) << grid.status();
  EXPECT_EQ(grid->At(1.1, -0.9), 0.0);   // row 0, col 0
  EXPECT_EQ(grid->At(2.9, -0.9), 3.0);   // row 0, col 3: x picks the column
  EXPECT_EQ(grid->At(1.1, 0.4), 20.0);   // row 2, col 0: y picks the row
  EXPECT_EQ(grid->At(2.2, -0.2), 12.0);  // row 1, col 2
  EXPECT_TRUE(std::isnan(grid->At(3.01, 0.0)));
  EXPECT_TRUE(std::isnan(grid->At(2.0, -1.01)));
  EXPECT_TRUE(std::isnan(grid->At(1e300, 0.0)));
}

TEST(PlannerSerialization, ClearanceReadsTheGridInTheVehicleFrameOfThePose) {
  auto grid = EsdfFromProto(NumberedGrid(), "esdf");
  ASSERT_TRUE(grid.ok());
  // The car at (10, 20) facing north: vehicle x (forward) is map +y, vehicle y (left) is map −x.
  const geo::Pose2 pose(10.0, 20.0, M_PI / 2);
  const ClearanceFn f = MakeClearance(std::make_shared<const EsdfGrid>(*grid), pose);
  ASSERT_TRUE(f);
  // Vehicle (2.2, −0.2) = row 1, col 2 → map (10 + 0.2, 20 + 2.2).
  EXPECT_EQ(f({10.2, 22.2}), 12.0);
  // Vehicle (2.9, 0.4) = row 2, col 3.
  EXPECT_EQ(f({9.6, 22.9}), 23.0);
  EXPECT_TRUE(std::isnan(f({10.0, 20.0})));  // the rear axle is behind the grid
  EXPECT_FALSE(MakeClearance(nullptr, pose));
}

TEST(PlannerSerialization, ValidPlanRequestConverts) {
  v1::PlanRequest r = ValidRequest();
  *r.mutable_esdf() = NumberedGrid();
  auto t = FromProto(r);
  ASSERT_TRUE(t.ok()) << t.status();
  EXPECT_EQ(t->pose.x(), 3.0);
  EXPECT_EQ(t->speed_m_s, 2.0);
  EXPECT_EQ(t->dt_s, 0.1);
  EXPECT_EQ(t->max_speed_m_s, 0.0);
  r.set_max_speed_m_s(4.0);
  EXPECT_EQ(FromProto(r)->max_speed_m_s, 4.0);
  ASSERT_NE(t->esdf, nullptr);
  EXPECT_EQ(t->esdf->data.size(), 12u);
  r.mutable_esdf()->Clear();  // present but without cells: no clearance checks
  t = FromProto(r);
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t->esdf, nullptr);
}

void ExpectInvalid(const v1::PlanRequest& r, const std::string& field) {
  auto t = FromProto(r);
  ASSERT_FALSE(t.ok()) << "accepted a request with a bad " << field;
  EXPECT_EQ(t.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(t.status().message().find(field), std::string::npos) << t.status();
}

TEST(PlannerSerialization, BadPlanInputsNameTheirField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  v1::PlanRequest r = ValidRequest();
  r.mutable_pose()->mutable_pose()->set_theta(nan);
  ExpectInvalid(r, "pose");
  r = ValidRequest();
  r.clear_pose();
  ExpectInvalid(r, "pose");
  r = ValidRequest();
  r.set_speed_m_s(std::numeric_limits<double>::infinity());
  ExpectInvalid(r, "speed_m_s");
  r.set_speed_m_s(-1.0);
  ExpectInvalid(r, "speed_m_s");
  r = ValidRequest();
  r.set_dt_s(-0.1);
  ExpectInvalid(r, "dt_s");
  r.set_dt_s(nan);
  ExpectInvalid(r, "dt_s");
  r = ValidRequest();
  r.set_max_speed_m_s(-1.0);
  ExpectInvalid(r, "max_speed_m_s");
  r.set_max_speed_m_s(nan);
  ExpectInvalid(r, "max_speed_m_s");

  r = ValidRequest();
  *r.mutable_esdf() = NumberedGrid();
  r.mutable_esdf()->add_data(0.0f);
  ExpectInvalid(r, "esdf");
  *r.mutable_esdf() = NumberedGrid();
  r.mutable_esdf()->set_resolution_m(0.0);
  ExpectInvalid(r, "esdf.resolution_m");
  *r.mutable_esdf() = NumberedGrid();
  r.mutable_esdf()->mutable_origin()->set_theta(0.1);
  ExpectInvalid(r, "esdf");
  // More than 16M cells is refused before the data size is looked at.
  *r.mutable_esdf() = NumberedGrid();
  r.mutable_esdf()->set_rows(5000);
  r.mutable_esdf()->set_cols(5000);
  ExpectInvalid(r, "esdf");
}

TEST(PlannerSerialization, GoalNeedsOneOfXyOrLatLon) {
  auto projection = geo::MapProjection::ForCenter({48.41, 15.6});
  ASSERT_TRUE(projection.ok());
  v1::PlanRouteRequest r;
  EXPECT_EQ(GoalFromProto(r, *projection).status().code(), absl::StatusCode::kInvalidArgument);
  r.mutable_goal_latlon()->set_lat(48.411);
  r.mutable_goal_latlon()->set_lon(15.6);
  auto g = GoalFromProto(r, *projection);
  ASSERT_TRUE(g.ok()) << g.status();
  EXPECT_NEAR(g->y(), 111.0, 2.0);  // 0.001° of latitude north of the origin
  EXPECT_NEAR(g->x(), 0.0, 1.0);
  r.mutable_goal_latlon()->set_lat(95.0);
  EXPECT_EQ(GoalFromProto(r, *projection).status().code(), absl::StatusCode::kInvalidArgument);
  r.mutable_goal_xy()->set_x(std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(GoalFromProto(r, *projection).status().code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace altpilot::planner::server
