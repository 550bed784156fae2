// The dashboard end to end, in a real headless Chromium (Debian's, driven by playwright-core from
// clients/dashboard/test/e2e.mjs): `altpilot demo --wait-for-goal --dashboard` prepares a town and
// serves the page; the script checks that the roads and landmarks render, types a goal, watches
// the car move and arrive, adds a landmark by clicking (operator) and fails to add one as a rider.
// Then the demo (with its map service) is stopped, a new map service opens the same store, and
// the landmark must come back through the REST API. The screenshot is kept as a test artifact.
// The drive is on the simulator's oracle world from a known start: this tests the page and the
// services behind it; localization accuracy on the realistic world is the evaluation's.
#include <sys/stat.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "absl/strings/str_cat.h"
#include "altpilot/v1/map.grpc.pb.h"
#include "clients/cli/stack.h"
#include "common/rpc/client.h"
#include "common/config.h"
#include "services/map/testing/osm_fixtures.h"
#include "services/map/town_generator.h"
#include "tests/integration/child_process.h"

// After Eigen (through stack.h): httplib's <resolv.h> defines `_res`, which breaks Eigen.
#include <httplib.h>

namespace altpilot {
namespace {

using std::chrono::seconds;

bool Exists(const std::string& path) {
  struct stat st;
  return stat(path.c_str(), &st) == 0;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Evidence as a fleet would have sent it about the demo town's landmarks, so that the findings
// layer has one finding of each kind to show, accept and reject: a landmark never seen on four
// drives (missing), one never seen with another tag seen where it stands (mislabeled), one never
// seen with its own tag seen 14 m away (misplaced), and a kind seen four times where the map has
// nothing (a candidate).
void SeedAuditEvidence(const std::string& map_address) {
  auto stub = v1::MapService::NewStub(rpc::MakeChannel(map_address));
  v1::ListLandmarksResponse all;
  {
    auto ctx = rpc::MakeClientContext(std::chrono::milliseconds(10000));
    const v1::ListLandmarksRequest everything;  // no box, no limit: the town's landmarks
    ASSERT_TRUE(stub->ListLandmarks(ctx.get(), everything, &all).ok());
  }
  ASSERT_GE(all.landmarks_size(), 3);
  const auto moved = [](const v1::LatLon& p, double east_m, double north_m) {
    v1::LatLon out;
    out.set_lat(p.lat() + north_m / 111320.0);
    out.set_lon(p.lon() + east_m / (111320.0 * std::cos(p.lat() * M_PI / 180)));
    return out;
  };
  v1::ReportLandmarkEvidenceRequest req;
  for (int d = 0; d < 4; ++d) {
    v1::EvidenceBatch* b = req.add_batches();
    b->set_vehicle_id("e2e-car");
    b->set_drive_id(absl::StrCat("drive-", d));
    b->set_sequence(1);
    for (int j = 0; j < 3; ++j) {
      auto* p = b->add_passes();
      p->set_landmark_id(all.landmarks(j).id());
      p->set_tag(all.landmarks(j).tag());
      p->set_expected_frames(12);
      p->set_detection_probability(0.9);
      p->set_closest_range_m(8);
    }
    auto* relabel = b->add_detections();
    *relabel->mutable_position() = moved(all.landmarks(1).position(), 0.5, 0.5);
    relabel->set_tag(all.landmarks(1).tag() == "fire hydrant" ? "mailbox" : "fire hydrant");
    relabel->set_similarity(0.5f);
    relabel->set_frames(4);
    auto* move = b->add_detections();
    *move->mutable_position() = moved(all.landmarks(2).position(), 14, 0);
    move->set_tag(all.landmarks(2).tag());
    move->set_similarity(0.5f);
    move->set_frames(4);
    auto* candidate = b->add_detections();
    *candidate->mutable_position() = moved(all.landmarks(0).position(), 0, 60);
    candidate->set_tag("drinking fountain");
    candidate->set_similarity(0.5f);
    candidate->set_frames(4);
  }
  v1::ReportLandmarkEvidenceResponse resp;
  auto ctx = rpc::MakeClientContext(std::chrono::milliseconds(10000));
  const grpc::Status reported = stub->ReportLandmarkEvidence(ctx.get(), req, &resp);
  ASSERT_TRUE(reported.ok()) << reported.error_message();
  ASSERT_EQ(resp.accepted(), 4u);
}

TEST(DashboardE2e, ADriveAndAnAnnotationInARealBrowser) {
  const std::string dashboard = std::string(ALTPILOT_SOURCE_DIR) + "/clients/dashboard";
  if (!Exists("/usr/bin/chromium") || std::system("node --version > /dev/null 2>&1") != 0) {
    GTEST_SKIP() << "needs Debian's chromium (/usr/bin/chromium) and node: scripts/bootstrap.sh installs both";
  }
  ASSERT_TRUE(Exists(dashboard + "/dist/index.html")) << "the dashboard is not built (cmake builds it when npm is found)";
  ASSERT_TRUE(Exists(dashboard + "/node_modules/playwright-core")) << "npm ci has not run in " << dashboard;

  const std::string dir = map::testing::TempPath("dashboard_e2e");
  testing::ChildProcess demo(
      {testing::BinDir() + "/altpilot", "demo", "--wait-for-goal", "--dashboard", "--seed", "1", "--known-start", "--oracle-world", "--dir", dir});
  ASSERT_TRUE(demo.started());
  const std::string map_line = demo.WaitForLine("service  map: ", seconds(120));  // "HOST:PORT (metrics :N)"
  const std::string map_address = map_line.substr(0, map_line.find(' '));
  ASSERT_FALSE(map_address.empty()) << "the demo printed no map service line";
  const std::string url = demo.WaitForLine("service  dashboard: ", seconds(120));
  ASSERT_FALSE(url.empty()) << "the demo printed no dashboard line";
  const std::string rider = demo.WaitForLine("service  token rider: ", seconds(10));
  const std::string op = demo.WaitForLine("service  token operator: ", seconds(10));
  ASSERT_FALSE(demo.WaitForLine("waiting  ", seconds(120)).empty()) << "the world was not prepared";
  SeedAuditEvidence(map_address);

  const std::string artifacts = std::string(ALTPILOT_BINARY_DIR) + "/tests/artifacts";
  ASSERT_EQ(std::system(("mkdir -p " + artifacts).c_str()), 0);
  const std::string out = artifacts + "/dashboard_e2e.log";
  const std::string cmd = "cd " + dashboard + " && DASHBOARD_URL='" + url + "' RIDER_TOKEN='" + rider +
                          "' OPERATOR_TOKEN='" + op + "' E2E_FINDINGS=require SCREENSHOT='" + artifacts +
                          "/dashboard.png' TIMEOUT_S=400 node test/e2e.mjs > " + out + " 2>&1";
  const int rc = std::system(cmd.c_str());
  const std::string log = ReadFile(out);
  ASSERT_EQ(rc, 0) << log;
  EXPECT_NE(log.find("\nok"), std::string::npos) << log;
  const auto at = log.find("landmark-id: ");
  ASSERT_NE(at, std::string::npos) << log;
  const std::string id = log.substr(at + 13, log.find('\n', at) - at - 13);
  EXPECT_TRUE(Exists(artifacts + "/dashboard.png"));

  // Stop everything, then a new map service on the same store must still have the landmark.
  demo.Kill(SIGINT);
  EXPECT_GE(demo.Wait(std::chrono::milliseconds(30000)), 0);
  cli::StackOptions so;
  so.services = {"map", "goal_gateway"};
  so.store_path = dir + "/landmarks.db";
  so.map_osm = dir + "/given.osm";
  so.import_landmarks = false;
  auto stack = cli::Stack::Start(so);
  ASSERT_TRUE(stack.ok()) << stack.status();
  const std::string rest = (*stack)->rest_url();
  const auto colon = rest.rfind(':');
  httplib::Client http("127.0.0.1", std::stoi(rest.substr(colon + 1)));
  auto r = http.Get("/v1/landmarks", {{"Authorization", "Bearer " + (*stack)->operator_token()}});
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  const nlohmann::json listed = nlohmann::json::parse(r->body);
  int found = 0;
  for (const auto& l : listed["landmarks"]) {
    if (l["id"] == id) {
      ++found;
      EXPECT_EQ(l["tag"], "e2e fountain");
    }
  }
  EXPECT_EQ(found, 1) << id << " not in the restarted map service's landmarks";
}

// The bad-input cases a person must see: an expired token, and the gateway going away (the page
// says so and retries, and keeps its controls).
TEST(DashboardE2e, AnExpiredTokenAndAGatewayThatGoesAwayAreShown) {
  const std::string dashboard = std::string(ALTPILOT_SOURCE_DIR) + "/clients/dashboard";
  if (!Exists("/usr/bin/chromium") || std::system("node --version > /dev/null 2>&1") != 0) {
    GTEST_SKIP() << "needs Debian's chromium (/usr/bin/chromium) and node: scripts/bootstrap.sh installs both";
  }
  ASSERT_TRUE(Exists(dashboard + "/dist/index.html"));
  const std::string town = map::testing::TempPath("e2e_town.osm");
  map::TownOptions t;
  t.seed = 2;
  t.size_m = 300;
  ASSERT_TRUE(map::WriteTownOsm(t, town).ok());
  const std::string tokens = map::testing::TempPath("e2e_tokens.yaml");
  std::ofstream(tokens) << "tokens:\n  - {token: e2e-rider-token-123456, role: rider}\n"
                           "  - {token: e2e-expired-token-123456, role: operator, name: old-desk, "
                           "expires: \"2020-01-01T00:00:00Z\"}\n";
  auto config = Config::FromYaml("goal_gateway: {auth: {tokens_file: " + tokens + "}}\n");
  ASSERT_TRUE(config.ok());
  cli::StackOptions so;
  so.config = *config;
  so.services = {"map", "pilot", "goal_gateway"};
  so.store_path = ":memory:";
  so.map_osm = town;
  auto stack = cli::Stack::Start(so);
  ASSERT_TRUE(stack.ok()) << stack.status();
  const std::string url = (*stack)->dashboard_url();
  ASSERT_FALSE(url.empty());
  const std::string artifacts = std::string(ALTPILOT_BINARY_DIR) + "/tests/artifacts";
  ASSERT_EQ(std::system(("mkdir -p " + artifacts).c_str()), 0);
  const std::string env = "cd " + dashboard + " && DASHBOARD_URL='" + url +
                          "' RIDER_TOKEN=e2e-rider-token-123456 OPERATOR_TOKEN=e2e-rider-token-123456 TIMEOUT_S=60 ";

  const std::string bad_log = artifacts + "/dashboard_bad_token.log";
  const int bad = std::system((env + "E2E_MODE=bad-token BAD_TOKEN=e2e-expired-token-123456 SCREENSHOT='" + artifacts +
                               "/dashboard_bad_token.png' node test/e2e.mjs > " + bad_log + " 2>&1")
                                  .c_str());
  EXPECT_EQ(bad, 0) << ReadFile(bad_log);

  // The page opens, then the gateway (and the rest) go away.
  FILE* node = popen((env + "E2E_MODE=unreachable SCREENSHOT='" + artifacts + "/dashboard_unreachable.png' " +
                      "node test/e2e.mjs 2>&1").c_str(),
                     "r");
  ASSERT_NE(node, nullptr);
  std::string out;
  char line[4096];
  while (fgets(line, sizeof line, node) != nullptr) {
    out += line;
    if (std::string(line).rfind("page-loaded", 0) == 0) {
      stack->reset();
    }
  }
  const int rc = pclose(node);
  EXPECT_FALSE(*stack) << "the page never said it had loaded:\n" << out;
  EXPECT_EQ(rc, 0) << out;
}

}  // namespace
}  // namespace altpilot
