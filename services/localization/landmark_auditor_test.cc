#include "services/localization/landmark_auditor.h"

#include <cmath>

#include <gtest/gtest.h>

#include "services/localization/localizer.h"

namespace altpilot::localization {
namespace {

geo::MapProjection Frame() { return *geo::MapProjection::ForCenter({48.41, 15.60}); }

LandmarkEntry Entry(const std::string& id, const std::string& tag, double x, double y) {
  LandmarkEntry e;
  e.id = id;
  e.tag = tag;
  e.position = {x, y};
  return e;
}

// The vehicle-frame point of map point `p` seen from `pose`.
Eigen::Vector2f Seen(const geo::Pose2& pose, const Eigen::Vector2d& p) {
  return (pose.inverse() * p).cast<float>();
}

// A drive along the x axis from x = 0 to 60 m, one update per 0.5 m.
struct Drive {
  LandmarkAuditor auditor{AuditorOptions{}, CameraView{}, Frame()};
  std::vector<LandmarkEntry> entries;
  std::vector<const LandmarkEntry*> all() const {
    std::vector<const LandmarkEntry*> out;
    for (const auto& e : entries) out.push_back(&e);
    return out;
  }
};

TEST(LandmarkAuditor, MatchedLandmarkGivesOnePassWithItsOffset) {
  Drive d;
  d.entries = {Entry("b1", "bench", 30, 4)};
  for (double x = 0; x <= 60; x += 0.5) {
    const geo::Pose2 pose(x, 0, 0);
    AuditMatch m{"bench", d.all(), 0.45f, Seen(pose, {32, 3}), true};  // the bench is 2 m east, 1 m south
    d.auditor.Add(pose, 1.0, true, d.all(), {m});
  }
  const map::EvidenceBatch b = d.auditor.Take(/*flush=*/true);
  ASSERT_EQ(b.passes.size(), 1u);
  const map::LandmarkPass& p = b.passes[0];
  EXPECT_EQ(p.landmark_id, "b1");
  EXPECT_EQ(p.tag, "bench");
  EXPECT_GT(p.expected_frames, 10);
  EXPECT_EQ(p.matched_frames, p.expected_frames);
  EXPECT_NEAR(p.offset_east_m, 2.0, 1e-4);
  EXPECT_NEAR(p.offset_north_m, -1.0, 1e-4);
  EXPECT_GT(p.detection_probability, 0.9);
  EXPECT_NEAR(p.closest_range_m, std::hypot(4.0, 4.0), 0.5);  // last seen from x = 24.5 (FOV edge)
  EXPECT_TRUE(b.detections.empty());  // the bench explained every detection
}

TEST(LandmarkAuditor, UnseenLandmarkIsAPassWithoutMatches) {
  Drive d;
  d.entries = {Entry("b1", "bench", 30, 4)};
  for (double x = 0; x <= 60; x += 0.5) d.auditor.Add(geo::Pose2(x, 0, 0), 1.0, true, d.all(), {});
  const map::EvidenceBatch b = d.auditor.Take(false);  // left behind by the end of the drive
  ASSERT_EQ(b.passes.size(), 1u);
  EXPECT_EQ(b.passes[0].matched_frames, 0);
  EXPECT_GT(b.passes[0].detection_probability, 0.9);
}

TEST(LandmarkAuditor, MatchFarOutsideTheGateDoesNotExplainTheLandmark) {
  Drive d;
  d.entries = {Entry("b1", "bench", 30, 4)};
  for (double x = 0; x <= 25; x += 0.5) {
    const geo::Pose2 pose(x, 0, 0);
    AuditMatch m{"bench", d.all(), 0.45f, Seen(pose, {30, -12}), true};  // 16 m away
    d.auditor.Add(pose, 1.0, true, d.all(), {m});
  }
  const map::EvidenceBatch b = d.auditor.Take(true);
  ASSERT_EQ(b.passes.size(), 1u);
  EXPECT_EQ(b.passes[0].matched_frames, 0);
  ASSERT_EQ(b.detections.size(), 1u);  // ... and is an unexplained bench there
  EXPECT_EQ(b.detections[0].tag, "bench");
  const Eigen::Vector2d at = Frame().ToMap(b.detections[0].position);
  EXPECT_NEAR(at.x(), 30, 0.05);
  EXPECT_NEAR(at.y(), -12, 0.05);
}

TEST(LandmarkAuditor, UnexplainedDetectionKeepsTheBestTagAtAPlace) {
  Drive d;
  d.entries = {Entry("b1", "bench", 200, 0)};  // far away: nothing explains what is seen here
  std::vector<LandmarkEntry> fountains = {Entry("f1", "fountain", 500, 500)};
  for (double x = 0; x <= 20; x += 0.5) {
    const geo::Pose2 pose(x, 0, 0);
    AuditMatch bench{"bench", d.all(), 0.42f, Seen(pose, {25, -6}), true};
    AuditMatch fountain{"fountain", {&fountains[0]}, 0.55f, Seen(pose, {25.5, -6}), true};
    AuditMatch weak{"fountain", {&fountains[0]}, 0.30f, Seen(pose, {10, 8}), true};  // below the threshold
    d.auditor.Add(pose, 1.0, true, d.all(), {bench, fountain, weak});
  }
  const map::EvidenceBatch b = d.auditor.Take(true);
  ASSERT_EQ(b.detections.size(), 1u);
  EXPECT_EQ(b.detections[0].tag, "fountain");
  EXPECT_NEAR(b.detections[0].similarity, 0.55, 1e-6);
  EXPECT_EQ(b.detections[0].frames, 41);
}

TEST(LandmarkAuditor, NothingIsGatheredWhileNotConsistent) {
  Drive d;
  d.entries = {Entry("b1", "bench", 30, 4)};
  for (double x = 0; x <= 60; x += 0.5) d.auditor.Add(geo::Pose2(x, 0, 0), 1.0, false, d.all(), {});
  EXPECT_TRUE(d.auditor.Take(true).passes.empty());
  // A pass is cut short when the filter stops being consistent: what it had is reported.
  for (double x = 0; x <= 20; x += 0.5) d.auditor.Add(geo::Pose2(x, 0, 0), 1.0, true, d.all(), {});
  d.auditor.Add(geo::Pose2(20.5, 0, 0), 1.0, false, d.all(), {});
  const map::EvidenceBatch b = d.auditor.Take(false);
  ASSERT_EQ(b.passes.size(), 1u);
  EXPECT_GT(b.passes[0].expected_frames, 0);
}

TEST(LandmarkAuditor, EvidenceIsHandedOutOnce) {
  Drive d;
  d.entries = {Entry("b1", "bench", 30, 4)};
  for (double x = 0; x <= 60; x += 0.5) d.auditor.Add(geo::Pose2(x, 0, 0), 1.0, true, d.all(), {});
  EXPECT_EQ(d.auditor.Take(false).passes.size(), 1u);
  EXPECT_TRUE(d.auditor.Take(true).passes.empty());
}

TEST(LandmarkAuditor, ValidatesOptions) {
  EXPECT_TRUE(ValidateAuditorOptions({}).ok());
  AuditorOptions o;
  o.match_min_similarity = 1.5;
  EXPECT_FALSE(ValidateAuditorOptions(o).ok());
  o = {};
  o.end_after_updates = 0;
  EXPECT_FALSE(ValidateAuditorOptions(o).ok());
  o = {};
  o.gate_m = std::nan("");
  EXPECT_FALSE(ValidateAuditorOptions(o).ok());
}

}  // namespace
}  // namespace altpilot::localization
