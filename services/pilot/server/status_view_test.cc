#include "services/pilot/server/status_view.h"

#include <gtest/gtest.h>

namespace altpilot::pilot::server {
namespace {

v1::MissionStatus Status(const std::string& mission, int route_points, int particles, int queries) {
  v1::MissionStatus s;
  s.set_mission_id(mission);
  for (int i = 0; i < route_points; ++i) {
    auto* p = s.add_route();
    p->set_x(i);
    p->set_y(2 * i);
  }
  for (int i = 0; i < particles; ++i) s.mutable_estimate()->add_particles()->set_x(i);
  for (int i = 0; i < queries; ++i) {
    auto* q = s.mutable_estimate()->add_landmark_queries();
    q->set_id("lm" + std::to_string(i));
    q->add_feature(0.5f);
  }
  return s;
}

TEST(StatusViewTest, DefaultSendsEverything) {
  StatusView view{v1::WatchMissionRequest()};
  for (int i = 0; i < 3; ++i) {
    v1::MissionStatus s = Status("m1", 50, 200, 7);
    view.Apply(&s);
    EXPECT_EQ(s.route_size(), 50);
    EXPECT_FALSE(s.route_unchanged());
    EXPECT_EQ(s.estimate().particles_size(), 200);
    EXPECT_EQ(s.estimate().landmark_queries_size(), 7);
  }
}

TEST(StatusViewTest, ThinsParticlesEvenlyAndDropsQueries) {
  v1::WatchMissionRequest req;
  req.set_max_particles(50);
  req.set_omit_landmark_queries(true);
  StatusView view(req);
  v1::MissionStatus s = Status("m1", 10, 200, 7);
  view.Apply(&s);
  ASSERT_EQ(s.estimate().particles_size(), 50);
  for (int i = 0; i < 50; ++i) EXPECT_EQ(s.estimate().particles(i).x(), 4 * i) << i;  // every 4th
  EXPECT_EQ(s.estimate().landmark_queries_size(), 0);
  v1::MissionStatus few = Status("m1", 10, 30, 0);
  view.Apply(&few);
  EXPECT_EQ(few.estimate().particles_size(), 30);  // fewer than asked: all of them
}

TEST(StatusViewTest, RouteOnlyWhenItChanges) {
  v1::WatchMissionRequest req;
  req.set_route_on_change(true);
  StatusView view(req);
  v1::MissionStatus first = Status("m1", 20, 0, 0);
  view.Apply(&first);
  EXPECT_EQ(first.route_size(), 20);
  EXPECT_FALSE(first.route_unchanged());
  v1::MissionStatus same = Status("m1", 20, 0, 0);
  view.Apply(&same);
  EXPECT_EQ(same.route_size(), 0);
  EXPECT_TRUE(same.route_unchanged());
  // A replan (another polyline), a dropped route, a new mission with the same polyline: sent.
  v1::MissionStatus replanned = Status("m1", 21, 0, 0);
  view.Apply(&replanned);
  EXPECT_EQ(replanned.route_size(), 21);
  EXPECT_FALSE(replanned.route_unchanged());
  v1::MissionStatus dropped = Status("m1", 0, 0, 0);
  view.Apply(&dropped);
  EXPECT_FALSE(dropped.route_unchanged());  // empty and said to be new: the route is gone
  v1::MissionStatus again = Status("m1", 0, 0, 0);
  view.Apply(&again);
  EXPECT_TRUE(again.route_unchanged());
  v1::MissionStatus next = Status("m2", 21, 0, 0);
  view.Apply(&next);
  EXPECT_EQ(next.route_size(), 21);
  EXPECT_FALSE(next.route_unchanged());
}

}  // namespace
}  // namespace altpilot::pilot::server
