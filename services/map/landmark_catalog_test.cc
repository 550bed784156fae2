#include "services/map/landmark_catalog.h"

#include <gtest/gtest.h>

#include "services/map/sqlite_landmark_store.h"

namespace altpilot::map {
namespace {

std::unique_ptr<LandmarkCatalog> MakeCatalog(const std::string& encoder_kind) {
  auto store = SqliteLandmarkStore::Open(":memory:");
  EXPECT_TRUE(store.ok());
  text::TextEncoderOptions o;
  o.kind = encoder_kind;
  auto enc = text::MakeTextEncoder(o);
  EXPECT_TRUE(enc.ok()) << enc.status();
  auto c = LandmarkCatalog::Create(std::move(*store), std::shared_ptr<const text::TextEncoder>(std::move(*enc)));
  EXPECT_TRUE(c.ok()) << c.status();
  return std::move(*c);
}

Landmark Make(const std::string& tag, double dlat = 0) {
  Landmark lm;
  lm.tag = tag;
  lm.position = {48.2 + dlat, 16.37};
  return lm;
}

// The audit's state is its stored log replayed; a damaged row costs its own evidence only.
TEST(LandmarkCatalog, AuditEvidenceIsReplayedAtStartAndADamagedRowSkipped) {
  auto store = SqliteLandmarkStore::Open(":memory:");
  ASSERT_TRUE(store.ok());
  auto lm = (*store)->Create(Make("bench"));
  ASSERT_TRUE(lm.ok());
  for (int d = 0; d < 4; ++d) {
    EvidenceBatch b;
    b.vehicle_id = "car-1";
    b.drive_id = "d" + std::to_string(d);
    b.sequence = 1;
    b.passes.push_back({lm->landmark.id, "bench", 10, 0.9, 0, 0, 0, 6});
    ASSERT_TRUE(*(*store)->PutEvidence(b.Key(), EvidenceToJson(b), lm->revision));
  }
  ASSERT_TRUE(*(*store)->PutEvidence("car-1/bad/1", "{not json", lm->revision));
  text::TextEncoderOptions o;
  o.kind = "hashing";
  auto c = LandmarkCatalog::Create(std::move(*store), std::shared_ptr<const text::TextEncoder>(*text::MakeTextEncoder(o)));
  ASSERT_TRUE(c.ok()) << c.status();
  const std::vector<Finding> findings = (*c)->Findings(std::nullopt, {}, false);
  ASSERT_EQ(findings.size(), 1u);
  EXPECT_EQ(findings[0].id, "likely_missing:" + lm->landmark.id);
  EXPECT_EQ(findings[0].passes, 4);
  EXPECT_EQ((*c)->audit_counts().batches, 5u);  // stored, the damaged one included
}

TEST(LandmarkCatalog, SemanticSearchRanksByMeaning) {
  auto c = MakeCatalog("wordnet");
  for (const char* tag : {"fountain", "bench", "atm", "traffic signals", "street lamp", "cafe"}) {
    ASSERT_TRUE(c->Add(Make(tag)).ok());
  }
  auto r = c->Search("seat", 3);
  ASSERT_TRUE(r.ok()) << r.status();
  ASSERT_EQ(r->size(), 3u);
  EXPECT_EQ((*r)[0].landmark.tag, "bench");
  EXPECT_GE((*r)[0].score, (*r)[1].score);
  auto cash = c->Search("cash machine", 1);
  ASSERT_TRUE(cash.ok());
  EXPECT_EQ((*cash)[0].landmark.tag, "atm");
  EXPECT_EQ(c->Search("", 3).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(c->Search("bench", 0).status().code(), absl::StatusCode::kInvalidArgument);
}

TEST(LandmarkCatalog, SearchSeesWritesAtOnce) {
  auto c = MakeCatalog("hashing");
  auto a = c->Add(Make("fountain"));
  ASSERT_TRUE(a.ok());
  EXPECT_EQ((*c->Search("bench", 1))[0].landmark.tag, "fountain");
  ASSERT_TRUE(c->Add(Make("bench")).ok());
  EXPECT_EQ((*c->Search("bench", 1))[0].landmark.tag, "bench");
  EXPECT_NEAR((*c->Search("bench", 1))[0].score, 1.0, 1e-5);
  ASSERT_TRUE(c->Remove(a->landmark.id).ok());
  EXPECT_EQ(c->Search("bench", 5)->size(), 1u);
}

TEST(LandmarkCatalog, SubscribersGetBacklogThenLiveChangesInOrder) {
  auto c = MakeCatalog("hashing");
  ASSERT_TRUE(c->Add(Make("one")).ok());
  ASSERT_TRUE(c->Add(Make("two")).ok());
  std::vector<uint64_t> seen;
  auto sub = c->Subscribe(1, [&](const LandmarkChange& ch) { seen.push_back(ch.revision); });
  ASSERT_TRUE(sub.ok());
  EXPECT_EQ(seen, std::vector<uint64_t>({2}));
  auto three = c->Add(Make("three"));
  ASSERT_TRUE(three.ok());
  Landmark up = three->landmark;
  up.tag = "four";
  ASSERT_TRUE(c->Update(up).ok());
  EXPECT_EQ(seen, std::vector<uint64_t>({2, 3, 4}));
  c->Unsubscribe(*sub);
  ASSERT_TRUE(c->Add(Make("five")).ok());
  EXPECT_EQ(seen.size(), 3u);
}

TEST(LandmarkCatalog, AWatcherAheadOfTheStoreIsToldSo) {
  auto c = MakeCatalog("hashing");
  ASSERT_TRUE(c->Add(Make("one")).ok());
  int calls = 0;
  EXPECT_TRUE(c->Subscribe(1, [&](const LandmarkChange&) { ++calls; }).ok());  // up to date: fine
  auto ahead = c->Subscribe(5, [&](const LandmarkChange&) { ++calls; });
  EXPECT_EQ(ahead.status().code(), absl::StatusCode::kOutOfRange);
  EXPECT_NE(ahead.status().message().find("revision 0"), std::string::npos) << ahead.status();
  EXPECT_EQ(calls, 0);
}

TEST(LandmarkCatalog, ImportCountsCreatedUpdatedUnchanged) {
  auto c = MakeCatalog("hashing");
  std::vector<Landmark> osm;
  for (int i = 0; i < 5; ++i) {
    Landmark lm = Make("bench", i * 1e-4);
    lm.source = LandmarkSource::kOsm;
    lm.osm_ref = "node/" + std::to_string(i + 1);
    osm.push_back(lm);
  }
  auto r1 = c->Import(osm);
  ASSERT_TRUE(r1.ok());
  EXPECT_EQ(r1->created, 5);
  osm[0].tag = "picnic table";
  auto r2 = c->Import(osm);
  ASSERT_TRUE(r2.ok());
  EXPECT_EQ(r2->created, 0);
  EXPECT_EQ(r2->updated, 1);
  EXPECT_EQ(r2->unchanged, 4);
  EXPECT_EQ(c->size(), 5u);
}

}  // namespace
}  // namespace altpilot::map
