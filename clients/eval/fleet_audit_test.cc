#include "clients/eval/fleet_audit.h"

#include <gtest/gtest.h>

namespace altpilot::eval {
namespace {

v1::Point2 P(double x, double y) {
  v1::Point2 p;
  p.set_x(x);
  p.set_y(y);
  return p;
}

// A world of three objects: a bench the map has right, a fountain the map calls "atm" (re-tagged),
// and a mailbox the map lacks; the fleet drove past all three.
struct Scene {
  v1::ResetResponse world;
  geo::MapProjection frame = *geo::MapProjection::ForCenter({48.2, 16.37});
  std::vector<std::pair<double, double>> driven;
  Scene() {
    const std::pair<const char*, v1::Point2> objects[] = {{"bench", P(0, 5)}, {"fountain", P(50, 5)},
                                                          {"mailbox", P(100, 5)}};
    for (const auto& [tag, at] : objects) {
      auto* w = world.add_world_landmarks();
      w->set_tag(tag);
      *w->mutable_position() = at;
      w->set_mapped(true);
    }
    auto* bench = world.add_given_landmarks();
    bench->set_tag("bench");
    *bench->mutable_position() = P(1, 5);
    bench->set_world_landmark(0);
    auto* atm = world.add_given_landmarks();
    atm->set_tag("atm");
    *atm->mutable_position() = P(50, 6);
    atm->set_world_landmark(1);
    atm->set_relabeled(true);
    for (double x = -20; x <= 120; x += 2) driven.emplace_back(x, 0);
  }
  map::Finding About(int given, map::FindingKind kind) const {
    map::Finding f;
    f.kind = kind;
    f.landmark_id = GivenLandmarkId(given);
    f.proposed_position = frame.ToLatLon(Eigen::Vector2d(world.given_landmarks(given).position().x(),
                                                         world.given_landmarks(given).position().y()));
    return f;
  }
};

TEST(ScoreFindings, EachKindIsScoredAgainstWhatTheSimulatorDid) {
  Scene s;
  map::Finding relabel = s.About(1, map::FindingKind::kMislabeled);
  relabel.proposed_tag = "fountain";
  map::Finding wrong_relabel = s.About(0, map::FindingKind::kMislabeled);  // the bench is right
  wrong_relabel.proposed_tag = "atm";
  map::Finding candidate;
  candidate.kind = map::FindingKind::kCandidateNew;
  candidate.proposed_tag = "mailbox";
  candidate.proposed_position = s.frame.ToLatLon(Eigen::Vector2d(101, 4));
  const FleetOutcome out = ScoreFindings(s.world, {relabel, wrong_relabel, candidate}, s.driven, s.frame);
  const FindingScore& ml = out.scores.at(map::FindingKind::kMislabeled);
  EXPECT_EQ(ml.proposed, 2);
  EXPECT_EQ(ml.correct, 1);
  EXPECT_EQ(ml.relevant, 1);
  EXPECT_EQ(ml.recalled, 1);
  const FindingScore& nw = out.scores.at(map::FindingKind::kCandidateNew);
  EXPECT_EQ(nw.proposed, 1);
  EXPECT_EQ(nw.correct, 1);
  EXPECT_EQ(nw.relevant, 1);  // the mailbox
  EXPECT_EQ(nw.recalled, 1);
}

TEST(ScoreFindings, AFindingOfAnotherKindDoesNotRecallAnError) {
  // The re-tagged landmark called missing: right that its tag is not there (precision), but it is
  // a mislabeled landmark, not a missing one: recalled for neither.
  Scene s;
  const FleetOutcome out = ScoreFindings(s.world, {s.About(1, map::FindingKind::kMissing)}, s.driven, s.frame);
  const FindingScore& missing = out.scores.at(map::FindingKind::kMissing);
  EXPECT_EQ(missing.correct, 1);
  EXPECT_EQ(missing.relevant, 0);
  EXPECT_EQ(missing.recalled, 0);
  EXPECT_EQ(out.scores.at(map::FindingKind::kMislabeled).recalled, 0);
}

TEST(ScoreFindings, ErrorsNoDrivePassedAreNotCounted) {
  Scene s;
  s.driven = {{1000, 1000}};
  const FleetOutcome out = ScoreFindings(s.world, {}, s.driven, s.frame);
  for (const auto& [kind, score] : out.scores) EXPECT_EQ(score.relevant, 0) << map::FindingKindName(kind);
}

}  // namespace
}  // namespace altpilot::eval
