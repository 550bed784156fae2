// The landmark audit end to end over real gRPC: evidence batches into a map service on a SQLite
// file, findings listed and decided, everything surviving a restart, and the car's spool holding
// batches across a link outage.
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include <gtest/gtest.h>

#include "absl/strings/str_cat.h"
#include "altpilot/v1/map.grpc.pb.h"
#include "common/rpc/client.h"
#include "services/map/client/evidence_spool.h"
#include "services/map/server/map_server.h"
#include "services/map/testing/osm_fixtures.h"
#include "tests/integration/grpc_probe.h"

namespace altpilot {
namespace {

using map::testing::OsmFixture;
using std::chrono::milliseconds;
namespace fs = std::filesystem;

std::string WriteFixture() {
  OsmFixture f;
  f.Way({f.Node(-150, 0), f.Node(0, 0), f.Node(150, 0)}, {{"highway", "secondary"}});
  f.Node(20, 8, {{"amenity", "bench"}});
  f.Node(60, 8, {{"amenity", "fountain"}});
  const std::string path = map::testing::TempPath("audit_fixture.osm");
  EXPECT_TRUE(f.Write(path).ok());
  return path;
}

class LandmarkAuditTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = map::testing::TempPath("audit_test_dir");
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    osm_ = WriteFixture();
    Start("127.0.0.1:0");
    v1::LoadMapRequest load;
    load.set_path(osm_);
    load.set_import_landmarks(true);
    v1::MapInfo info;
    auto ctx = rpc::MakeClientContext(milliseconds(10000));
    ASSERT_TRUE(stub_->LoadMap(ctx.get(), load, &info).ok());
    v1::ListLandmarksRequest list;
    v1::ListLandmarksResponse all;
    auto lctx = rpc::MakeClientContext(milliseconds(5000));
    ASSERT_TRUE(stub_->ListLandmarks(lctx.get(), list, &all).ok());
    for (const auto& lm : all.landmarks()) {
      if (lm.tag() == "bench") bench_ = lm;
    }
    ASSERT_FALSE(bench_.id().empty());
  }
  void TearDown() override {
    server_.reset();
    fs::remove_all(dir_);
    fs::remove(osm_);
  }

  void Start(const std::string& address) {
    map::server::MapServerConfig config;
    config.server.address = address;
    config.server.metrics_address = "127.0.0.1:0";
    config.store_path = dir_ + "/landmarks.db";
    config.encoder.kind = "hashing";
    auto server = map::server::MapServer::Start(config);
    ASSERT_TRUE(server.ok()) << server.status();
    server_ = std::move(*server);
    stub_ = v1::MapService::NewStub(rpc::MakeChannel(server_->address()));
  }

  // A drive that passed the bench without seeing it.
  v1::EvidenceBatch MissedBench(int drive) const {
    v1::EvidenceBatch b;
    b.set_vehicle_id("car-1");
    b.set_drive_id(absl::StrCat("drive-", drive));
    b.set_sequence(1);
    auto* p = b.add_passes();
    p->set_landmark_id(bench_.id());
    p->set_tag("bench");
    p->set_expected_frames(12);
    p->set_detection_probability(0.9);
    p->set_closest_range_m(7);
    return b;
  }

  grpc::Status Report(const std::vector<v1::EvidenceBatch>& batches, v1::ReportLandmarkEvidenceResponse* out) {
    v1::ReportLandmarkEvidenceRequest req;
    for (const auto& b : batches) *req.add_batches() = b;
    auto ctx = rpc::MakeClientContext(milliseconds(5000));
    return stub_->ReportLandmarkEvidence(ctx.get(), req, out);
  }

  v1::ListFindingsResponse Findings(bool include_resolved = false) {
    v1::ListFindingsRequest req;
    req.set_include_resolved(include_resolved);
    v1::ListFindingsResponse out;
    auto ctx = rpc::MakeClientContext(milliseconds(5000));
    EXPECT_TRUE(stub_->ListFindings(ctx.get(), req, &out).ok());
    return out;
  }

  grpc::Status Resolve(const std::string& id, v1::ResolveFindingRequest::Decision d, v1::Finding* out) {
    v1::ResolveFindingRequest req;
    req.set_id(id);
    req.set_decision(d);
    req.set_resolved_by("alice");
    auto ctx = rpc::MakeClientContext(milliseconds(5000));
    return stub_->ResolveFinding(ctx.get(), req, out);
  }

  std::string dir_, osm_;
  std::unique_ptr<map::server::MapServer> server_;
  std::unique_ptr<v1::MapService::Stub> stub_;
  v1::Landmark bench_;
};

TEST_F(LandmarkAuditTest, EvidenceBecomesAFindingAnOperatorAccepts) {
  std::vector<v1::EvidenceBatch> drives;
  for (int d = 0; d < 5; ++d) drives.push_back(MissedBench(d));
  v1::ReportLandmarkEvidenceResponse r;
  ASSERT_TRUE(Report(drives, &r).ok());
  EXPECT_EQ(r.accepted(), 5u);
  EXPECT_EQ(r.duplicates(), 0u);
  auto findings = Findings();
  ASSERT_EQ(findings.findings_size(), 1);
  const v1::Finding f = findings.findings(0);
  EXPECT_EQ(f.kind(), v1::LIKELY_MISSING);
  EXPECT_EQ(f.landmark_id(), bench_.id());
  EXPECT_EQ(f.passes(), 5u);
  EXPECT_EQ(f.seen(), 0u);
  EXPECT_GE(f.confidence(), 0.9);
  EXPECT_EQ(f.status(), v1::OPEN);
  EXPECT_TRUE(f.has_position_map());  // a map is loaded

  // A batch sent twice (a lost answer, retried) changes nothing.
  ASSERT_TRUE(Report(drives, &r).ok());
  EXPECT_EQ(r.accepted(), 0u);
  EXPECT_EQ(r.duplicates(), 5u);
  auto again = Findings();
  ASSERT_EQ(again.findings_size(), 1);
  EXPECT_EQ(again.findings(0).passes(), 5u);

  v1::Finding decided;
  ASSERT_TRUE(Resolve(f.id(), v1::ResolveFindingRequest::ACCEPT, &decided).ok());
  EXPECT_EQ(decided.status(), v1::ACCEPTED);
  EXPECT_EQ(decided.resolved_by(), "alice");
  EXPECT_GT(decided.applied_revision(), 0u);
  v1::GetLandmarkRequest get;
  get.set_id(bench_.id());
  v1::Landmark gone;
  auto ctx = rpc::MakeClientContext(milliseconds(5000));
  EXPECT_EQ(stub_->GetLandmark(ctx.get(), get, &gone).error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(Findings().findings_size(), 0);
  EXPECT_EQ(Resolve(f.id(), v1::ResolveFindingRequest::REJECT, &decided).error_code(),
            grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_EQ(Resolve("likely_missing:nope", v1::ResolveFindingRequest::ACCEPT, &decided).error_code(),
            grpc::StatusCode::NOT_FOUND);

  const std::string metrics = testing::HttpGet(server_->metrics_port(), "/metrics");
  EXPECT_NE(metrics.find("altpilot_audit_evidence_batches_total{outcome=\"stored\"} 5"), std::string::npos) << metrics;
  EXPECT_NE(metrics.find("altpilot_audit_evidence_batches_total{outcome=\"duplicate\"} 5"), std::string::npos);
  EXPECT_NE(metrics.find("altpilot_audit_applied_total 1"), std::string::npos);
  EXPECT_NE(metrics.find("altpilot_audit_open_findings{kind=\"likely_missing\"} 0"), std::string::npos);

  // The decision and the evidence survive a restart on the same store.
  server_.reset();
  Start("127.0.0.1:0");
  const auto resolved = Findings(/*include_resolved=*/true);
  ASSERT_EQ(resolved.findings_size(), 1);
  EXPECT_EQ(resolved.findings(0).id(), f.id());
  EXPECT_EQ(resolved.findings(0).status(), v1::ACCEPTED);
  EXPECT_EQ(resolved.findings(0).resolved_by(), "alice");
  ASSERT_TRUE(Report(drives, &r).ok());
  EXPECT_EQ(r.duplicates(), 5u);  // the log of batch keys was kept
}

TEST_F(LandmarkAuditTest, ARejectedFindingStaysRejected) {
  std::vector<v1::EvidenceBatch> drives;
  for (int d = 0; d < 4; ++d) drives.push_back(MissedBench(d));
  v1::ReportLandmarkEvidenceResponse r;
  ASSERT_TRUE(Report(drives, &r).ok());
  const auto open = Findings();
  ASSERT_EQ(open.findings_size(), 1);
  v1::Finding decided;
  ASSERT_TRUE(Resolve(open.findings(0).id(), v1::ResolveFindingRequest::REJECT, &decided).ok());
  EXPECT_EQ(decided.status(), v1::REJECTED);
  EXPECT_EQ(Findings().findings_size(), 0);
  ASSERT_TRUE(Report({MissedBench(9)}, &r).ok());  // more of the same evidence
  EXPECT_EQ(Findings().findings_size(), 0);
  // The landmark is untouched.
  v1::GetLandmarkRequest get;
  get.set_id(bench_.id());
  v1::Landmark kept;
  auto ctx = rpc::MakeClientContext(milliseconds(5000));
  EXPECT_TRUE(stub_->GetLandmark(ctx.get(), get, &kept).ok());
}

TEST_F(LandmarkAuditTest, BadEvidenceIsRefusedWholeWithTheReason) {
  v1::EvidenceBatch bad = MissedBench(0);
  bad.mutable_passes(0)->set_detection_probability(std::nan(""));
  v1::ReportLandmarkEvidenceResponse r;
  const grpc::Status st = Report({MissedBench(1), bad}, &r);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(st.error_message().find("batches[1]"), std::string::npos) << st.error_message();
  // Nothing of the request was stored: the good batch is new when sent again.
  ASSERT_TRUE(Report({MissedBench(1)}, &r).ok());
  EXPECT_EQ(r.accepted(), 1u);
  v1::EvidenceBatch no_vehicle = MissedBench(2);
  no_vehicle.clear_vehicle_id();
  EXPECT_EQ(Report({no_vehicle}, &r).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  std::vector<v1::EvidenceBatch> too_many(65, MissedBench(3));
  EXPECT_EQ(Report(too_many, &r).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  v1::ListFindingsRequest kinds;
  kinds.add_kinds(static_cast<v1::FindingKind>(99));
  v1::ListFindingsResponse out;
  auto ctx = rpc::MakeClientContext(milliseconds(5000));
  EXPECT_EQ(stub_->ListFindings(ctx.get(), kinds, &out).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
}

TEST_F(LandmarkAuditTest, TheCarsSpoolHoldsEvidenceAcrossALinkOutage) {
  const std::string address = server_->address();
  server_.reset();  // the edge is down
  map::client::EvidenceSpoolOptions o;
  o.map_address = address;
  o.dir = dir_ + "/spool";
  o.retry_initial = milliseconds(50);
  o.retry_max = milliseconds(200);
  o.deadline = milliseconds(500);
  {
    auto spool = map::client::EvidenceSpool::Open(o);
    ASSERT_TRUE(spool.ok()) << spool.status();
    for (int d = 0; d < 3; ++d) ASSERT_TRUE((*spool)->Enqueue(MissedBench(d)).ok());
    std::this_thread::sleep_for(milliseconds(400));  // a few failed attempts
    EXPECT_EQ((*spool)->pending(), 3u);
  }  // the car restarts: the batches wait on disk
  auto spool = map::client::EvidenceSpool::Open(o);
  ASSERT_TRUE(spool.ok());
  EXPECT_EQ((*spool)->pending(), 3u);
  ASSERT_TRUE((*spool)->Enqueue(MissedBench(3)).ok());
  Start(address);  // the edge is back, on the same port
  EXPECT_TRUE((*spool)->WaitUntilDelivered(milliseconds(20000)));
  EXPECT_EQ((*spool)->delivered(), 4u);
  EXPECT_EQ((*spool)->dropped(), 0u);
  const auto findings = Findings();
  ASSERT_EQ(findings.findings_size(), 1);
  EXPECT_EQ(findings.findings(0).passes(), 4u);
  EXPECT_TRUE(fs::is_empty(o.dir));
}

}  // namespace
}  // namespace altpilot
