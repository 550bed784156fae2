#include "services/map/landmark_audit.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"

namespace altpilot::map {
namespace {

const geo::LatLon kOrigin{52.5145, 13.3501};

geo::LatLon Offset(const geo::LatLon& p, double east_m, double north_m) {
  auto frame = geo::MapProjection::ForCenter(p);
  return frame->ToLatLon(Eigen::Vector2d(east_m, north_m));
}

double Meters(const geo::LatLon& a, const geo::LatLon& b) {
  auto frame = geo::MapProjection::ForCenter(a);
  return frame->ToMap(b).norm();
}

Landmark MakeLandmark(const std::string& id, const std::string& tag, double east_m, double north_m) {
  Landmark lm;
  lm.id = id;
  lm.tag = tag;
  lm.position = Offset(kOrigin, east_m, north_m);
  lm.revision = 1;
  return lm;
}

LandmarkPass Pass(const std::string& id, const std::string& tag, bool seen, double east = 0, double north = 0) {
  LandmarkPass p;
  p.landmark_id = id;
  p.tag = tag;
  p.expected_frames = 10;
  p.detection_probability = 0.8;
  p.matched_frames = seen ? 4 : 0;
  p.offset_east_m = seen ? east : 0;
  p.offset_north_m = seen ? north : 0;
  p.closest_range_m = 8;
  return p;
}

EvidenceBatch Batch(int drive, std::vector<LandmarkPass> passes, std::vector<UnexplainedDetection> detections = {}) {
  EvidenceBatch b;
  b.vehicle_id = "car-1";
  b.drive_id = absl::StrCat("drive-", drive);
  b.sequence = 1;
  b.passes = std::move(passes);
  b.detections = std::move(detections);
  return b;
}

const Finding* Find(const std::vector<Finding>& findings, const std::string& id) {
  for (const Finding& f : findings) {
    if (f.id == id) return &f;
  }
  return nullptr;
}

TEST(LandmarkAudit, ExistingLandmarkSeenOnMostPassesHasNoFinding) {
  LandmarkAudit audit;
  const Landmark bench = MakeLandmark("lm_1", "bench", 0, 0);
  for (int d = 0; d < 10; ++d) ASSERT_TRUE(audit.Add(Batch(d, {Pass("lm_1", "bench", d % 3 != 0, 0.5, -0.4)}), 1));
  EXPECT_TRUE(audit.Findings({bench}, {}).empty());
}

TEST(LandmarkAudit, LandmarkNeverSeenIsLikelyMissingWithinFivePasses) {
  LandmarkAudit audit;
  const Landmark gone = MakeLandmark("lm_2", "fountain", 0, 0);
  int flagged_at = -1;
  for (int d = 0; d < 8 && flagged_at < 0; ++d) {
    audit.Add(Batch(d, {Pass("lm_2", "fountain", false)}), 1);
    const auto findings = audit.Findings({gone}, {});
    if (const Finding* f = Find(findings, "likely_missing:lm_2")) {
      flagged_at = d + 1;
      EXPECT_GE(f->confidence, 0.9);
      EXPECT_EQ(f->seen, 0);
      EXPECT_EQ(f->passes, d + 1);
    }
  }
  EXPECT_GE(flagged_at, 3);  // not on one or two passes (AuditOptions::min_passes)
  EXPECT_LE(flagged_at, 5);
}

TEST(LandmarkAudit, PassesThatCouldNotSeeItSayNothing) {
  LandmarkAudit audit;
  const Landmark far = MakeLandmark("lm_3", "bench", 0, 0);
  for (int d = 0; d < 20; ++d) {
    LandmarkPass p = Pass("lm_3", "bench", false);
    p.detection_probability = 0.05;  // seen at the edge of the camera's range only
    audit.Add(Batch(d, {p}), 1);
  }
  EXPECT_TRUE(audit.Findings({far}, {}).empty());
}

TEST(LandmarkAudit, ReplayedBatchChangesNothing) {
  LandmarkAudit audit;
  const Landmark gone = MakeLandmark("lm_2", "fountain", 0, 0);
  const EvidenceBatch b = Batch(0, {Pass("lm_2", "fountain", false)});
  ASSERT_TRUE(audit.Add(b, 1));
  for (int i = 0; i < 10; ++i) EXPECT_FALSE(audit.Add(b, 1));
  EXPECT_EQ(audit.batch_count(), 1u);
  EXPECT_TRUE(audit.Findings({gone}, {}).empty());  // one pass, however often it is sent
}

TEST(LandmarkAudit, ConsistentOffsetIsMisplacedWithTheProposedPosition) {
  LandmarkAudit audit;
  const Landmark lm = MakeLandmark("lm_4", "post box", 0, 0);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 1.0);
  for (int d = 0; d < 6; ++d) {
    audit.Add(Batch(d, {Pass("lm_4", "post box", true, 6 + noise(rng), -3 + noise(rng))}), 1);
  }
  const auto findings = audit.Findings({lm}, {});
  const Finding* f = Find(findings, "likely_misplaced:lm_4");
  ASSERT_NE(f, nullptr);
  EXPECT_GE(f->confidence, 0.9);
  const double moved = Meters(lm.position, f->proposed_position);
  EXPECT_NEAR(moved, std::hypot(6, 3), 1.5);
  EXPECT_GT(f->position_sd_m, 0);
}

TEST(LandmarkAudit, ScatteredOffsetsAroundZeroAreNotMisplaced) {
  LandmarkAudit audit;
  const Landmark lm = MakeLandmark("lm_5", "bench", 0, 0);
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0, 3.0);
  for (int d = 0; d < 8; ++d) audit.Add(Batch(d, {Pass("lm_5", "bench", true, noise(rng), noise(rng))}), 1);
  EXPECT_EQ(Find(audit.Findings({lm}, {}), "likely_misplaced:lm_5"), nullptr);
}

UnexplainedDetection Detection(const std::string& tag, double east, double north) {
  UnexplainedDetection d;
  d.position = Offset(kOrigin, east, north);
  d.tag = tag;
  d.similarity = 0.45;
  d.frames = 3;
  return d;
}

TEST(LandmarkAudit, AnotherTagSeenAtAnUnseenLandmarkIsMislabeled) {
  LandmarkAudit audit;
  const Landmark lm = MakeLandmark("lm_6", "bench", 10, 10);
  for (int d = 0; d < 5; ++d) {
    audit.Add(Batch(d, {Pass("lm_6", "bench", false)}, {Detection("fountain", 11 + 0.3 * d, 9.5)}), 1);
  }
  const auto findings = audit.Findings({lm}, {});
  ASSERT_EQ(findings.size(), 1u);
  EXPECT_EQ(findings[0].id, "likely_mislabeled:lm_6");
  EXPECT_EQ(findings[0].proposed_tag, "fountain");
  EXPECT_EQ(findings[0].detections, 5);
}

TEST(LandmarkAudit, ItsOwnTagSeenFartherThanTheGateIsMisplacedThere) {
  LandmarkAudit audit;
  const Landmark lm = MakeLandmark("lm_7", "bench", 0, 0);
  for (int d = 0; d < 5; ++d) {
    audit.Add(Batch(d, {Pass("lm_7", "bench", false)}, {Detection("bench", 15 + 0.2 * d, 4)}), 1);
  }
  const auto findings = audit.Findings({lm}, {});
  ASSERT_EQ(findings.size(), 1u);
  EXPECT_EQ(findings[0].id, "likely_misplaced:lm_7");
  EXPECT_NEAR(Meters(lm.position, findings[0].proposed_position), std::hypot(15.4, 4), 1.0);
}

TEST(LandmarkAudit, RepeatedUnexplainedDetectionsOverDrivesAreACandidate) {
  LandmarkAudit audit;
  for (int d = 0; d < 4; ++d) audit.Add(Batch(d, {}, {Detection("drinking water", 40 + 0.5 * d, -20)}), 1);
  // Clutter: one detection per drive, each somewhere else.
  for (int d = 0; d < 4; ++d) audit.Add(Batch(10 + d, {}, {Detection("drinking water", 100 * d, 300)}), 1);
  const auto findings = audit.Findings({}, {});
  ASSERT_EQ(findings.size(), 1u);
  EXPECT_EQ(findings[0].kind, FindingKind::kCandidateNew);
  EXPECT_EQ(findings[0].proposed_tag, "drinking water");
  EXPECT_EQ(findings[0].drives, 4);
  EXPECT_LT(Meters(Offset(kOrigin, 40.75, -20), findings[0].proposed_position), 0.5);
  // The id is the founding detection's: more evidence does not rename it.
  const std::string id = findings[0].id;
  audit.Add(Batch(20, {}, {Detection("drinking water", 41, -21)}), 1);
  EXPECT_EQ(audit.Findings({}, {}).at(0).id, id);
}

TEST(LandmarkAudit, AKindSeenUnexplainedEverywhereIsClutterNotCandidates) {
  // Parked cars read as "car dealership" all over town, where the map has one: no candidates.
  LandmarkAudit audit;
  const Landmark dealer = MakeLandmark("lm_d", "car dealership", 0, 0);
  for (int d = 0; d < 4; ++d) {
    std::vector<UnexplainedDetection> seen;
    for (int spot = 0; spot < 20; ++spot) seen.push_back(Detection("car dealership", 100 + 40 * spot, 50));
    audit.Add(Batch(d, {}, seen), 1);
  }
  EXPECT_TRUE(audit.Findings({dealer}, {}).empty());
}

TEST(LandmarkAudit, ASecondObjectBesideASeenLandmarkIsACandidateNotARelabel) {
  LandmarkAudit audit;
  const Landmark bench = MakeLandmark("lm_b", "bench", 0, 0);
  for (int d = 0; d < 4; ++d) audit.Add(Batch(d, {Pass("lm_b", "bench", true)}, {Detection("fountain", 5, 1)}), 1);
  const auto findings = audit.Findings({bench}, {});
  ASSERT_EQ(findings.size(), 1u);
  EXPECT_EQ(findings[0].kind, FindingKind::kCandidateNew);
  EXPECT_EQ(findings[0].proposed_tag, "fountain");
}

TEST(LandmarkAudit, ItsOwnTagDetectedBesideALandmarkIsThatLandmark) {
  // Seen from a pose a few meters off, the landmark's own detections fall outside the car's gate:
  // they are no new landmark.
  LandmarkAudit audit;
  const Landmark bench = MakeLandmark("lm_b", "bench", 0, 0);
  for (int d = 0; d < 4; ++d) audit.Add(Batch(d, {Pass("lm_b", "bench", true)}, {Detection("bench", 7, 0)}), 1);
  EXPECT_TRUE(audit.Findings({bench}, {}).empty());
}

TEST(LandmarkAudit, OneDrivesDetectionsAloneAreNoCandidate) {
  LandmarkAudit audit;
  EvidenceBatch b = Batch(0, {});
  for (int i = 0; i < 6; ++i) b.detections.push_back(Detection("bench", 5, 5));
  audit.Add(b, 1);
  EXPECT_TRUE(audit.Findings({}, {}).empty());
}

TEST(LandmarkAudit, EvidenceBeforeALandmarksChangeIsSetAside) {
  LandmarkAudit audit;
  Landmark lm = MakeLandmark("lm_8", "bench", 0, 0);
  for (int d = 0; d < 6; ++d) audit.Add(Batch(d, {Pass("lm_8", "bench", false)}), 1);
  ASSERT_NE(Find(audit.Findings({lm}, {}), "likely_missing:lm_8"), nullptr);
  lm.revision = 7;  // moved by an operator after those drives
  EXPECT_TRUE(audit.Findings({lm}, {}).empty());
}

TEST(LandmarkAudit, DecisionsAreReported) {
  LandmarkAudit audit;
  const Landmark lm = MakeLandmark("lm_9", "bench", 0, 0);
  for (int d = 0; d < 6; ++d) audit.Add(Batch(d, {Pass("lm_9", "bench", false)}), 1);
  std::map<std::string, FindingDecision> decisions;
  decisions["likely_missing:lm_9"] = {"likely_missing:lm_9", FindingStatus::kRejected, "alice", 0, 0};
  const auto findings = audit.Findings({lm}, decisions);
  ASSERT_EQ(findings.size(), 1u);
  EXPECT_EQ(findings[0].status, FindingStatus::kRejected);
  EXPECT_EQ(findings[0].resolved_by, "alice");
}

TEST(LandmarkAudit, CalibrationLearnsTheFleetsDetectionAndClutterRates) {
  // 20 landmarks that are there, matched on 3 passes in 5 (the car claims 0.8 per pass: an
  // efficiency of 0.75), and 10 that are not, matched by clutter on 1 pass in 10.
  LandmarkAudit audit;
  std::vector<Landmark> landmarks;
  int drive = 0;
  for (int j = 0; j < 30; ++j) {
    const bool there = j < 20;
    landmarks.push_back(MakeLandmark(absl::StrCat("lm_", j), "bench", 30 * j, 0));
    for (int d = 0; d < 10; ++d) {
      const bool seen = there ? (d * 7 + j) % 5 < 3 : (d + j) % 10 == 0;
      audit.Add(Batch(drive++, {Pass(landmarks.back().id, "bench", seen)}), 1);
    }
  }
  const LandmarkAudit::Calibration c = audit.Calibrate(landmarks);
  EXPECT_EQ(c.landmarks, 30);
  EXPECT_NEAR(c.efficiency, 0.75, 0.1);
  EXPECT_NEAR(c.clutter, 0.125, 0.08);
  EXPECT_NEAR(c.prior_wrong, 1.0 / 3, 0.1);
  int missing_there = 0, missing_gone = 0;
  for (const Finding& f : audit.Findings(landmarks, {})) {
    if (f.kind != FindingKind::kMissing) continue;
    int j = 0;
    ASSERT_TRUE(absl::SimpleAtoi(f.landmark_id.substr(3), &j));
    (j < 20 ? missing_there : missing_gone) += 1;
  }
  EXPECT_EQ(missing_there, 0);
  EXPECT_EQ(missing_gone, 10);
}

TEST(EvidenceJson, RoundTripsAndRejectsDamage) {
  const EvidenceBatch b = Batch(3, {Pass("lm_1", "bench", true, 1.25, -0.5)}, {Detection("post box", 4, 5)});
  auto back = EvidenceFromJson(EvidenceToJson(b));
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->Key(), b.Key());
  ASSERT_EQ(back->passes.size(), 1u);
  EXPECT_EQ(back->passes[0].offset_east_m, 1.25);
  ASSERT_EQ(back->detections.size(), 1u);
  EXPECT_EQ(back->detections[0].tag, "post box");
  EXPECT_EQ(back->detections[0].position.lat, b.detections[0].position.lat);
  EXPECT_EQ(EvidenceFromJson("{\"vehicle\": 1}").status().code(), absl::StatusCode::kDataLoss);
  EXPECT_EQ(EvidenceFromJson("not json").status().code(), absl::StatusCode::kDataLoss);
}

TEST(ValidateEvidenceBatch, RejectsHostileInput) {
  EvidenceBatch ok = Batch(0, {Pass("lm_1", "bench", true)}, {Detection("bench", 1, 1)});
  EXPECT_TRUE(ValidateEvidenceBatch(ok).ok());
  EvidenceBatch b = ok;
  b.vehicle_id = "";
  EXPECT_FALSE(ValidateEvidenceBatch(b).ok());
  b = ok;
  b.drive_id = "a/b";
  EXPECT_FALSE(ValidateEvidenceBatch(b).ok());
  b = ok;
  b.passes[0].offset_east_m = std::nan("");
  EXPECT_FALSE(ValidateEvidenceBatch(b).ok());
  b = ok;
  b.passes[0].detection_probability = 1.5;
  EXPECT_FALSE(ValidateEvidenceBatch(b).ok());
  b = ok;
  b.passes[0].matched_frames = 11;
  EXPECT_FALSE(ValidateEvidenceBatch(b).ok());
  b = ok;
  b.detections[0].tag = "\xff\xfe";
  EXPECT_FALSE(ValidateEvidenceBatch(b).ok());
  b = ok;
  b.detections[0].position.lat = 95;
  EXPECT_FALSE(ValidateEvidenceBatch(b).ok());
  b = ok;
  b.passes.assign(kMaxEvidencePerBatch + 1, ok.passes[0]);
  EXPECT_FALSE(ValidateEvidenceBatch(b).ok());
}

}  // namespace
}  // namespace altpilot::map
