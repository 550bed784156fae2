// The goal gateway over real sockets: REST/JSON with cpp-httplib's client and gRPC with the
// generated stub, against a map service loaded with an OSM fixture this test writes, and a pilot
// that accepts the missions. Every endpoint, every auth case, the bad inputs, and that an
// acknowledged goal survives a restart of the gateway.
#include <chrono>
#include <cstdio>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "absl/strings/str_cat.h"
#include "altpilot/v1/goal.grpc.pb.h"
#include "altpilot/v1/map.grpc.pb.h"
#include "altpilot/v1/pilot.grpc.pb.h"
#include "altpilot/v1/sim.grpc.pb.h"
#include "clients/cli/stack.h"
#include "common/rpc/client.h"
#include "services/map/testing/osm_fixtures.h"
#include "tests/integration/grpc_probe.h"

// After Eigen (through stack.h): httplib pulls in <resolv.h>, whose `_res` macro breaks Eigen's
// headers included after it.
#include <httplib.h>

#include "services/goal_gateway/llm/testing/fake_chat_server.h"

namespace altpilot {
namespace {

using nlohmann::json;

constexpr char kRider[] = "Bearer rider-token-for-the-test";
constexpr char kOperator[] = "Bearer operator-token-for-the-test";

class GoalGatewayTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    map::testing::OsmFixture f;
    auto a = f.Road(0, 0, 600, 0, {{"highway", "residential"}});
    auto b = f.Road(600, 20, 600, 400, {{"highway", "residential"}});
    f.Way({a.back(), b.front()}, {{"highway", "residential"}});
    f.Node(80, 6, {{"amenity", "bench"}});
    f.Node(590, 300, {{"amenity", "bench"}});
    f.Node(300, -6, {{"amenity", "atm"}});
    f.Node(450, 6, {{"amenity", "cafe"}});
    f.Node(200, 6, {{"amenity", "restaurant"}});
    f.Node(120, -6, {{"natural", "tree"}});
    f.Node(250, 6, {{"highway", "street_lamp"}});
    osm_ = new std::string(map::testing::TempPath("gateway.osm"));
    ASSERT_TRUE(f.Write(*osm_).ok());
    base_ = new geo::LatLon{f.base_lat(), f.base_lon()};
    tokens_ = new std::string(map::testing::TempPath("tokens.yaml"));
    std::ofstream(*tokens_) << "tokens:\n"
                               "  - {token: rider-token-for-the-test, role: rider, name: app}\n"
                               "  - {token: operator-token-for-the-test, role: operator, name: ops}\n"
                               "  - {token: expired-token-for-the-test, role: operator, name: old, "
                               "expires: \"2021-01-01T00:00:00Z\"}\n";
    goals_ = new std::string(map::testing::TempPath("goals.db"));
    std::remove(goals_->c_str());
  }
  static void TearDownTestSuite() {
    for (std::string* p : {osm_, tokens_, goals_}) {
      std::remove(p->c_str());
      delete p;
    }
    delete base_;
  }

  void SetUp() override { Start(); }

  // `auth_extra`: more keys of the auth section (", rate_per_s: 1"); `sections`: more of the
  // gateway's config ("  llm: {url: …}\n").
  void Start(const std::string& auth_extra = "", const std::string& sections = "") {
    auto config =
        Config::FromYaml("goal_gateway:\n  auth: {tokens_file: " + *tokens_ + auth_extra + "}\n" + sections);
    ASSERT_TRUE(config.ok()) << config.status();
    cli::StackOptions so;
    so.config = *config;
    so.map_osm = *osm_;
    so.store_path = ":memory:";
    so.goals_store_path = *goals_;
    so.services = {"map", "sim", "perception", "localization", "planner", "pilot", "goal_gateway"};
    auto s = cli::Stack::Start(so);
    ASSERT_TRUE(s.ok()) << s.status();
    stack_ = std::move(*s);
    ASSERT_FALSE(stack_->rest_url().empty());
    const std::string url = stack_->rest_url();  // http://127.0.0.1:PORT/v1/
    const auto colon = url.rfind(':');
    port_ = std::stoi(url.substr(colon + 1));
    http_ = std::make_unique<httplib::Client>("127.0.0.1", port_);
    http_->set_read_timeout(30, 0);
  }

  // lat/lon of a point `east`, `north` meters from the fixture's base (equirectangular, as the fixture).
  static std::pair<double, double> At(double east, double north) {
    return {base_->lat + north / 111320.0, base_->lon + east / (111320.0 * std::cos(base_->lat * M_PI / 180))};
  }

  httplib::Result Post(const std::string& path, const std::string& body, const char* token,
                       const char* type = "application/json") {
    httplib::Headers h;
    if (token) h.emplace("Authorization", token);
    return http_->Post(path.c_str(), h, body, type);
  }
  httplib::Result Get(const std::string& path, const char* token) {
    httplib::Headers h;
    if (token) h.emplace("Authorization", token);
    return http_->Get(path.c_str(), h);
  }
  static json Body(const httplib::Result& r) { return json::parse(r->body); }

  static std::string* osm_;
  static std::string* tokens_;
  static std::string* goals_;
  static geo::LatLon* base_;
  std::unique_ptr<cli::Stack> stack_;
  std::unique_ptr<httplib::Client> http_;
  int port_ = 0;
};

std::string* GoalGatewayTest::osm_ = nullptr;
std::string* GoalGatewayTest::tokens_ = nullptr;
std::string* GoalGatewayTest::goals_ = nullptr;
geo::LatLon* GoalGatewayTest::base_ = nullptr;

TEST_F(GoalGatewayTest, ResolvesSentencesToLandmarksWithTheNearestByRoute) {
  auto health = Get("/v1/healthz", nullptr);
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);

  auto r = Post("/v1/goals:resolve", R"({"text": "I need to take out some cash"})", kRider);
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  json j = Body(r);
  EXPECT_EQ(j["landmark"]["landmark"]["tag"], "atm") << r->body;
  EXPECT_EQ(j["backend"], "offline");
  EXPECT_FALSE(j["ambiguous"].get<bool>());
  EXPECT_GE(j["candidates"].size(), 2u);

  // Two benches: the one nearer by road to the rider wins.
  const auto [lat, lon] = At(560, 0);
  r = Post("/v1/goals:resolve",
           json({{"text", "take me somewhere I can sit"}, {"fromLat", lat}, {"fromLon", lon}}).dump(), kRider);
  ASSERT_EQ(r->status, 200) << r->body;
  j = Body(r);
  EXPECT_EQ(j["landmark"]["landmark"]["tag"], "bench") << r->body;
  const double route = j["landmark"]["routeM"].get<double>();
  EXPECT_GT(route, 200);  // the bench up the side street (~340 m), not the one 480 m back
  EXPECT_LT(route, 420);

  // A GPS point and a map click.
  const auto [glat, glon] = At(400, 8);
  r = Post("/v1/goals:resolve", json({{"lat", glat}, {"lon", glon}}).dump(), kRider);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_NEAR(Body(r)["goalSnapM"].get<double>(), 8, 1.5);
  const json on_road = Body(r)["goalOnRoad"];
  const double x = on_road["x"].get<double>(), y = on_road["y"].get<double>() + 3.0;
  r = Post("/v1/goals:resolve", json({{"x", x}, {"y", y}}).dump(), kRider);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_NEAR(Body(r)["goalSnapM"].get<double>(), 3, 0.5);
}

TEST_F(GoalGatewayTest, AuthRolesOverRestAndGrpc) {
  auto r = Post("/v1/goals:resolve", R"({"text": "bench"})", nullptr);
  EXPECT_EQ(r->status, 401);
  EXPECT_EQ(r->get_header_value("WWW-Authenticate"), "Bearer");
  EXPECT_EQ(Body(r)["error"]["status"], "UNAUTHENTICATED");
  EXPECT_EQ(Post("/v1/goals:resolve", R"({"text": "bench"})", "Bearer not-a-token-at-all")->status, 401);
  auto expired = Post("/v1/goals:resolve", R"({"text": "bench"})", "Bearer expired-token-for-the-test");
  EXPECT_EQ(expired->status, 401);
  EXPECT_NE(expired->body.find("expired"), std::string::npos);

  const auto [lat, lon] = At(100, 8);
  const std::string lm = json({{"position", {{"lat", lat}, {"lon", lon}}}, {"tag", "fountain"}}).dump();
  auto denied = Post("/v1/landmarks", lm, kRider);
  EXPECT_EQ(denied->status, 403);
  EXPECT_EQ(Body(denied)["error"]["status"], "PERMISSION_DENIED");

  // gRPC: the same rules, as gRPC statuses.
  auto stub = v1::GoalService::NewStub(rpc::MakeChannel(stack_->goal_gateway()));  // generated gRPC client
  v1::GoalRequest q;
  q.set_text("I need cash");
  v1::GoalResolution res;
  auto ctx = rpc::MakeClientContext(std::chrono::milliseconds(10000));
  EXPECT_EQ(stub->Resolve(ctx.get(), q, &res).error_code(), grpc::StatusCode::UNAUTHENTICATED);
  ctx = rpc::MakeClientContext(std::chrono::milliseconds(10000));
  ctx->AddMetadata("authorization", kRider);
  ASSERT_TRUE(stub->Resolve(ctx.get(), q, &res).ok());
  EXPECT_EQ(res.landmark().landmark().tag(), "atm");
  v1::CreateLandmarkRequest create;
  create.mutable_position()->set_lat(lat);
  create.mutable_position()->set_lon(lon);
  create.set_tag("fountain");
  v1::Landmark created;
  ctx = rpc::MakeClientContext(std::chrono::milliseconds(10000));
  ctx->AddMetadata("authorization", kRider);
  EXPECT_EQ(stub->CreateLandmark(ctx.get(), create, &created).error_code(), grpc::StatusCode::PERMISSION_DENIED);
  ctx = rpc::MakeClientContext(std::chrono::milliseconds(10000));
  ctx->AddMetadata("authorization", kOperator);
  ASSERT_TRUE(stub->CreateLandmark(ctx.get(), create, &created).ok());
  EXPECT_EQ(created.tag(), "fountain");
}

TEST_F(GoalGatewayTest, OperatorsAnnotateTheMap) {
  const auto [lat, lon] = At(330, 7);
  auto r = Post("/v1/landmarks", json({{"position", {{"lat", lat}, {"lon", lon}}}, {"tag", "statue"}}).dump(), kOperator);
  ASSERT_EQ(r->status, 200) << r->body;
  const std::string id = Body(r)["id"];
  ASSERT_FALSE(id.empty());

  // Listed in a box around it, found by meaning, and a goal at once.
  const auto [lo_lat, lo_lon] = At(300, -20);
  const auto [hi_lat, hi_lon] = At(360, 20);
  auto list = Get("/v1/landmarks?bbox=" + std::to_string(lo_lat) + "," + std::to_string(lo_lon) + "," +
                      std::to_string(hi_lat) + "," + std::to_string(hi_lon),
                  kRider);
  ASSERT_EQ(list->status, 200) << list->body;
  bool found = false;
  const json listed = Body(list);
  for (const auto& l : listed["landmarks"]) found |= l["id"].get<std::string>() == id;
  EXPECT_TRUE(found) << id << " not in " << list->body;
  auto search = Get("/v1/landmarks:search?q=sculpture&k=3", kRider);
  ASSERT_EQ(search->status, 200) << search->body;
  EXPECT_EQ(Body(search)["results"][0]["landmark"]["tag"], "statue") << search->body;
  auto goal = Post("/v1/goals:resolve", R"({"text": "take me to the statue"})", kRider);
  ASSERT_EQ(goal->status, 200) << goal->body;
  EXPECT_EQ(Body(goal)["landmark"]["landmark"]["id"], id);

  // Edit and delete.
  httplib::Headers op{{"Authorization", kOperator}};
  auto patched = http_->Patch(("/v1/landmarks/" + id).c_str(), op, R"({"tag": "sculpture", "updateMask": ["tag"]})",
                              "application/json");
  ASSERT_EQ(patched->status, 200) << patched->body;
  EXPECT_EQ(Body(patched)["tag"], "sculpture");
  httplib::Headers rider{{"Authorization", kRider}};
  EXPECT_EQ(http_->Delete(("/v1/landmarks/" + id).c_str(), rider)->status, 403);
  auto deleted = http_->Delete(("/v1/landmarks/" + id).c_str(), op);
  EXPECT_EQ(deleted->status, 200) << deleted->body;
  EXPECT_EQ(http_->Delete(("/v1/landmarks/" + id).c_str(), op)->status, 404);
  auto empty_tag = Post("/v1/landmarks", json({{"position", {{"lat", lat}, {"lon", lon}}}, {"tag", ""}}).dump(), kOperator);
  EXPECT_EQ(empty_tag->status, 400) << empty_tag->body;

  // An app that retries a create after a lost answer sends the same requestId: one landmark.
  const std::string once = json({{"position", {{"lat", lat}, {"lon", lon}}}, {"tag", "bollard"},
                                 {"requestId", "app-7f3e-create-1"}}).dump();
  auto first = Post("/v1/landmarks", once, kOperator);
  auto retried = Post("/v1/landmarks", once, kOperator);
  ASSERT_EQ(first->status, 200) << first->body;
  ASSERT_EQ(retried->status, 200) << retried->body;
  EXPECT_EQ(Body(retried)["id"], Body(first)["id"]);
}

// The landmark audit over REST: operators list and decide findings, riders get 403 for both.
TEST_F(GoalGatewayTest, OperatorsListAndDecideFindingsRidersSeeNone) {
  const auto [lat, lon] = At(250, 6);
  auto made = Post("/v1/landmarks", json({{"position", {{"lat", lat}, {"lon", lon}}}, {"tag", "fountain"}}).dump(),
                   kOperator);
  ASSERT_EQ(made->status, 200) << made->body;
  const std::string id = Body(made)["id"];
  auto map_stub = v1::MapService::NewStub(rpc::MakeChannel(stack_->map()));
  v1::ReportLandmarkEvidenceRequest req;
  for (int d = 0; d < 4; ++d) {
    v1::EvidenceBatch* b = req.add_batches();
    b->set_vehicle_id("car-1");
    b->set_drive_id(absl::StrCat("rest-", d));
    b->set_sequence(1);
    auto* p = b->add_passes();
    p->set_landmark_id(id);
    p->set_tag("fountain");
    p->set_expected_frames(10);
    p->set_detection_probability(0.9);
  }
  v1::ReportLandmarkEvidenceResponse reported;
  auto ctx = rpc::MakeClientContext(std::chrono::milliseconds(5000));
  ASSERT_TRUE(map_stub->ReportLandmarkEvidence(ctx.get(), req, &reported).ok());

  EXPECT_EQ(Get("/v1/findings", kRider)->status, 403);
  auto listed = Get("/v1/findings?kinds=likely_missing", kOperator);
  ASSERT_EQ(listed->status, 200) << listed->body;
  const json findings = Body(listed)["findings"];
  ASSERT_TRUE(findings.is_array()) << listed->body;
  std::string finding;
  for (const auto& f : findings) {
    if (f["landmarkId"] == id) finding = f["id"];
  }
  ASSERT_EQ(finding, "likely_missing:" + id) << listed->body;
  EXPECT_EQ(Get("/v1/findings?kinds=nonsense", kOperator)->status, 400);
  EXPECT_EQ(Get("/v1/findings?bbox=1,2,3", kOperator)->status, 400);
  // An empty list is still an array.
  auto none = Get("/v1/findings?kinds=likely_mislabeled", kOperator);
  ASSERT_EQ(none->status, 200);
  EXPECT_TRUE(Body(none)["findings"].is_array()) << none->body;

  EXPECT_EQ(Post("/v1/findings/" + finding + ":accept", "", kRider)->status, 403);
  auto accepted = Post("/v1/findings/" + finding + ":accept", "", kOperator);
  ASSERT_EQ(accepted->status, 200) << accepted->body;
  EXPECT_EQ(Body(accepted)["status"], "ACCEPTED");
  EXPECT_FALSE(Body(accepted)["resolvedBy"].get<std::string>().empty());
  EXPECT_EQ(Post("/v1/findings/" + finding + ":reject", "", kOperator)->status, 409);
  EXPECT_EQ(Post("/v1/findings/likely_missing:nope:accept", "", kOperator)->status, 404);
  httplib::Headers op{{"Authorization", kOperator}};
  EXPECT_EQ(http_->Delete(("/v1/landmarks/" + id).c_str(), op)->status, 404);  // accepted: the landmark is gone
}

TEST_F(GoalGatewayTest, BadInputGetsAClearStatus) {
  struct Case {
    std::string body;
    int status;
    std::string says;
  };
  const auto [far_lat, far_lon] = At(300, 300);
  const std::vector<Case> cases = {
      {"{not json", 400, "not a valid GoalRequest"},
      {R"({"txt": "bench"})", 400, "txt"},
      {R"({"text": ""})", 400, "exactly one goal"},
      {R"({"text": "   "})", 400, ""},
      {json({{"text", std::string(2000, 'a')}}).dump(), 400, "at most"},
      {R"({"lat": 48.2})", 400, "both lat and lon"},
      {R"({"lat": 10.0, "lon": 10.0})", 400, "off the loaded map"},
      {json({{"lat", far_lat}, {"lon", far_lon}}).dump(), 400, "from the nearest road"},
      {R"({"text": "bench", "lat": 48.2, "lon": 16.37})", 400, "exactly one goal"},
      {R"({"text": "take me to the moon"})", 404, "no landmark matches"},
      {R"({"landmarkId": "lm_nope"})", 404, ""},
  };
  for (const Case& c : cases) {
    auto r = Post("/v1/goals:resolve", c.body, kRider);
    ASSERT_TRUE(r) << c.body;
    EXPECT_EQ(r->status, c.status) << c.body << " -> " << r->body;
    EXPECT_NE(r->body.find(c.says), std::string::npos) << c.body << " -> " << r->body;
    EXPECT_NO_THROW((void)Body(r)["error"]["message"].get<std::string>()) << r->body;
  }
  EXPECT_EQ(Post("/v1/goals:resolve", std::string(200 * 1024, ' '), kRider)->status, 413);
  EXPECT_EQ(Post("/v1/goals:resolve", "text=bench", kRider, "text/plain")->status, 415);
  EXPECT_EQ(Get("/v1/goals/g_0000000000000000", kRider)->status, 404);
  EXPECT_EQ(Get("/v1/landmarks?bbox=1,2,3", kRider)->status, 400);
  EXPECT_EQ(Get("/v1/landmarks:search?q=bench&k=100000", kRider)->status, 400);
  EXPECT_EQ(Get("/v1/nothing-here", kRider)->status, 404);
  auto unknown_vehicle = Post("/v1/goals", R"({"text": "I need cash", "vehicleId": "car-99"})", kRider);
  EXPECT_EQ(unknown_vehicle->status, 404);
  EXPECT_NE(unknown_vehicle->body.find("car-1"), std::string::npos);
  auto rider_options = Post("/v1/goals", R"({"text": "I need cash", "options": {"method": "deadreck"}})", kRider);
  EXPECT_EQ(rider_options->status, 403) << rider_options->body;
}

TEST_F(GoalGatewayTest, SubmittedGoalsBecomeMissionsAndSurviveARestart) {
  auto r = Post("/v1/goals", R"({"text": "somewhere to eat", "vehicleId": "car-1"})", kRider);
  ASSERT_EQ(r->status, 200) << r->body;
  json j = Body(r);
  EXPECT_EQ(j["state"], "GOAL_STATE_SUBMITTED");
  const std::string id = j["id"], mission = j["missionId"];
  EXPECT_FALSE(mission.empty());
  EXPECT_EQ(j["resolution"]["landmark"]["landmark"]["tag"], "restaurant") << r->body;
  EXPECT_EQ(j["mission"]["goal"]["description"], j["resolution"]["description"]);
  auto got = Get("/v1/goals/" + id, kRider);
  ASSERT_EQ(got->status, 200) << got->body;
  EXPECT_EQ(Body(got)["missionId"], mission);
  EXPECT_FALSE(Body(got)["mission"]["state"].get<std::string>().empty());

  // The gateway (and the rest) go away; the acknowledged goal is still there afterwards.
  stack_.reset();
  Start();
  got = Get("/v1/goals/" + id, kRider);
  ASSERT_EQ(got->status, 200) << got->body;
  EXPECT_EQ(Body(got)["resolution"]["landmark"]["landmark"]["tag"], "restaurant");
  EXPECT_EQ(Body(got)["missionId"], mission);
  // A new pilot does not know the old mission: said, not hidden.
  EXPECT_FALSE(Body(got)["missionError"].get<std::string>().empty()) << got->body;
}

// An ended mission's history is written to the goal store: after a restart of the gateway (and
// the pilot, which forgets its missions) the page still lists it, with its goal, and can show it.
TEST_F(GoalGatewayTest, AnEndedMissionsHistoryOutlivesTheGateway) {
  auto sim = v1::SimService::NewStub(rpc::MakeChannel(stack_->sim()));
  // On the longest road (the 600 m one along the fixture's x axis), at its start, along it.
  auto roads = Get("/v1/map/roads", kRider);
  ASSERT_EQ(roads->status, 200) << roads->body;
  const json network = Body(roads);
  json longest;
  for (const json& e : network["edges"]) {
    if (longest.is_null() || e["lengthM"].get<double>() > longest["lengthM"].get<double>()) longest = e;
  }
  ASSERT_GE(longest["polyline"].size(), 2u) << roads->body;
  const json &p0 = longest["polyline"][0], &p1 = longest["polyline"][1];
  const double x0 = p0.value("x", 0.0), y0 = p0.value("y", 0.0);
  v1::ResetRequest reset;
  reset.set_map_path(*osm_);
  reset.mutable_start_pose()->set_x(x0);
  reset.mutable_start_pose()->set_y(y0);
  reset.mutable_start_pose()->set_theta(std::atan2(p1.value("y", 0.0) - y0, p1.value("x", 0.0) - x0));
  reset.set_seed(1);
  v1::ResetResponse world;
  auto reset_ctx = rpc::MakeClientContext(std::chrono::milliseconds(60000));
  const grpc::Status reset_status = sim->Reset(reset_ctx.get(), reset, &world);
  ASSERT_TRUE(reset_status.ok()) << reset_status.error_message();
  auto r = Post("/v1/goals", R"({"text": "somewhere to eat", "vehicleId": "car-1"})", kRider);
  ASSERT_EQ(r->status, 200) << r->body;
  const std::string goal = Body(r)["id"], mission = Body(r)["missionId"];
  const std::string description = Body(r)["resolution"]["description"];
  const auto history = [&](const std::string& query) {
    auto h = Get("/v1/vehicles/car-1/history" + query, kRider);
    EXPECT_EQ(h->status, 200) << h->body;
    return h->status == 200 ? Body(h) : json::object();
  };
  json h;
  for (int i = 0; i < 600; ++i) {  // 60 s
    h = history("");
    if (h.value("missionId", "") == mission && h.value("samples", json::array()).size() >= 10) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_GE(h.value("samples", json::array()).size(), 10u) << h.dump();
  auto pilot = v1::PilotService::NewStub(rpc::MakeChannel(stack_->pilot()));
  v1::CancelMissionRequest cancel;
  cancel.set_mission_id(mission);
  v1::MissionStatus cancelled;
  auto ctx = rpc::MakeClientContext(std::chrono::milliseconds(5000));
  ASSERT_TRUE(pilot->CancelMission(ctx.get(), cancel, &cancelled).ok());
  for (int i = 0; i < 100 && h.value("state", "") != "MISSION_STATE_CANCELLED"; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    h = history("");
  }
  ASSERT_EQ(h["state"], "MISSION_STATE_CANCELLED") << h.dump();
  const size_t samples = h["samples"].size();

  stack_.reset();
  Start();
  for (const std::string& query : {std::string(), "?mission=" + mission}) {
    SCOPED_TRACE(query);
    json back = history(query);
    EXPECT_EQ(back["missionId"], mission);
    EXPECT_EQ(back["state"], "MISSION_STATE_CANCELLED");
    EXPECT_GE(back["samples"].size(), samples);
    EXPECT_GE(back.value("truthTrack", json::array()).size(), 1u) << back.dump();
    ASSERT_GE(back["missions"].size(), 1u) << back.dump();
    const json& listed = back["missions"][0];
    EXPECT_EQ(listed["missionId"], mission);
    EXPECT_EQ(listed["goalId"], goal);
    EXPECT_EQ(listed["description"], description);
    EXPECT_EQ(listed["state"], "MISSION_STATE_CANCELLED");
    EXPECT_TRUE(listed.value("kept", false));
    EXPECT_FALSE(listed.value("started", "").empty());
  }
  auto unknown = Get("/v1/vehicles/car-1/history?mission=m-never", kRider);
  EXPECT_EQ(unknown->status, 404) << unknown->body;
}

// Idle sockets, clients that send their request a byte at a time, and open event streams each
// hold a connection; none of them may keep the gateway from answering others (a fixed pool of 32
// workers was starved by 32 idle sockets for the 10 s read timeout). Streams are capped per token.
TEST_F(GoalGatewayTest, IdleSocketsAndOpenStreamsCannotStarveIt) {
  std::vector<std::unique_ptr<testing::RawSocket>> held;
  for (int i = 0; i < 48; ++i) {
    held.push_back(std::make_unique<testing::RawSocket>(port_));
    ASSERT_TRUE(held.back()->connected());
    if (i % 2 == 1) held.back()->Send("GET /v1/heal");  // slowloris: the rest never comes
  }
  const std::string stream_request =
      "GET /v1/vehicles/car-1/events?access_token=rider-token-for-the-test HTTP/1.1\r\nHost: x\r\n\r\n";
  for (int i = 0; i < 4; ++i) {
    held.push_back(std::make_unique<testing::RawSocket>(port_));
    ASSERT_TRUE(held.back()->Send(stream_request));
    EXPECT_NE(held.back()->Receive("event: status").find("200 OK"), std::string::npos) << "stream " << i;
  }
  testing::RawSocket fifth(port_);
  ASSERT_TRUE(fifth.Send(stream_request));
  const std::string refused = fifth.Receive("}");
  EXPECT_NE(refused.find("429"), std::string::npos) << refused;
  EXPECT_NE(refused.find("this token has 4 event streams open"), std::string::npos) << refused;
  // The operator's token has streams of its own.
  testing::RawSocket operators(port_);
  ASSERT_TRUE(operators.Send("GET /v1/vehicles/car-1/events?access_token=operator-token-for-the-test HTTP/1.1\r\n"
                             "Host: x\r\n\r\n"));
  EXPECT_NE(operators.Receive("event: status").find("200 OK"), std::string::npos);

  httplib::Client quick("127.0.0.1", port_);
  quick.set_connection_timeout(3, 0);
  quick.set_read_timeout(3, 0);
  auto health = quick.Get("/v1/healthz");
  ASSERT_TRUE(health) << "no answer to /v1/healthz within 3 s while " << held.size() << " sockets are held";
  EXPECT_EQ(health->status, 200);
  auto search = quick.Get("/v1/landmarks:search?q=bench", httplib::Headers{{"Authorization", kRider}});
  ASSERT_TRUE(search);
  EXPECT_EQ(search->status, 200);

  // A body announced at 100 MB is refused from its Content-Length, without waiting for it.
  testing::RawSocket huge(port_);
  ASSERT_TRUE(huge.Send("POST /v1/goals:resolve HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer rider-token-for-the-test\r\n"
                        "Content-Type: application/json\r\nContent-Length: 100000000\r\n\r\n{\"text\""));
  const std::string too_large = huge.Receive("}\n");
  EXPECT_NE(too_large.find("HTTP/1.1 413"), std::string::npos) << too_large;
  EXPECT_NE(too_large.find("\"code\":413"), std::string::npos) << too_large;
  EXPECT_NE(too_large.find("100000000 bytes"), std::string::npos) << too_large;
}

// Shutdown closes every open connection: a client that trickles its request a byte at a time
// never lets a read time out, and once held the gateway's shutdown for as long as it trickled.
TEST_F(GoalGatewayTest, ShutdownCutsOffSlowAndIdleConnections) {
  std::vector<std::unique_ptr<testing::RawSocket>> idle;
  for (int i = 0; i < 4; ++i) idle.push_back(std::make_unique<testing::RawSocket>(port_));
  testing::RawSocket slow(port_);
  ASSERT_TRUE(slow.Send("GET /v1/healthz HTTP/1.1\r\nHost: x\r\nX-Slow: "));
  std::atomic<bool> cut_off{false};
  std::atomic<int> sent{0};
  std::thread trickler([&] {
    for (int i = 0; i < 300; ++i) {  // 30 s at most
      if (!slow.Send("a")) {
        cut_off = true;
        return;
      }
      ++sent;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  });
  while (sent.load() < 3) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_TRUE(stack_->Stop("goal_gateway").ok());
  const int sent_at_stop = sent.load();
  trickler.join();
  EXPECT_TRUE(cut_off.load()) << "the slow client sent all " << sent.load() << " bytes: Shutdown waited for it";
  EXPECT_LT(sent.load(), sent_at_stop + 3) << "the server kept reading after Shutdown returned";
  for (auto& s : idle) EXPECT_EQ(s->Receive("HTTP"), "") << "an idle connection got an answer instead of a close";
}

// The document served at /v1/openapi.json, checked by independent tools (swagger-parser, Ajv: see
// clients/dashboard/test/openapi_check.mjs) against answers of this gateway, errors included.
TEST_F(GoalGatewayTest, RealAnswersValidateAgainstTheOpenApiDocument) {
  const std::string dashboard = std::string(ALTPILOT_SOURCE_DIR) + "/clients/dashboard";
  if (std::system("node --version > /dev/null 2>&1") != 0) {
    GTEST_SKIP() << "needs node (scripts/bootstrap.sh installs it)";
  }
  ASSERT_EQ(std::system(("test -d " + dashboard + "/node_modules/@apidevtools/swagger-parser").c_str()), 0)
      << "npm ci has not run in " << dashboard << " (the dashboard's build runs it)";
  auto doc = Get("/v1/openapi.json", nullptr);
  ASSERT_TRUE(doc);
  ASSERT_EQ(doc->status, 200);
  json samples = json::array();
  const auto record = [&](const char* method, const char* path, const httplib::Result& r) {
    ASSERT_TRUE(r) << method << " " << path;
    samples.push_back({{"method", method}, {"path", path}, {"status", r->status},
                       {"body", json::parse(r->body, nullptr, false)}});
  };
  record("GET", "/v1/healthz", Get("/v1/healthz", nullptr));
  record("GET", "/v1/openapi.json", doc);
  record("POST", "/v1/goals:resolve", Post("/v1/goals:resolve", R"({"text": "somewhere I can sit"})", kRider));
  record("POST", "/v1/goals:resolve", Post("/v1/goals:resolve", R"({"text": "take me to the moon"})", kRider));
  record("POST", "/v1/goals:resolve", Post("/v1/goals:resolve", R"({"text": "bench"})", nullptr));
  record("POST", "/v1/goals:resolve", Post("/v1/goals:resolve", R"({"txet": "bench"})", kRider));
  auto submitted = Post("/v1/goals", R"({"text": "take me to the cafe", "vehicleId": "car-1"})", kRider);
  record("POST", "/v1/goals", submitted);
  const json record_body = json::parse(submitted->body, nullptr, false);
  ASSERT_TRUE(record_body.contains("id")) << submitted->body;
  record("GET", "/v1/goals/{id}", Get("/v1/goals/" + record_body["id"].get<std::string>(), kRider));
  record("GET", "/v1/goals/{id}", Get("/v1/goals/no-such-goal", kRider));
  record("GET", "/v1/landmarks", Get("/v1/landmarks?limit=5", kRider));
  record("GET", "/v1/landmarks:search", Get("/v1/landmarks:search?q=bench&k=3", kRider));
  const auto [lat, lon] = At(150, 6);
  auto created = Post("/v1/landmarks", json({{"position", {{"lat", lat}, {"lon", lon}}}, {"tag", "fountain"}}).dump(),
                      kOperator);
  record("POST", "/v1/landmarks", created);
  record("POST", "/v1/landmarks", Post("/v1/landmarks", R"({"tag": "fountain"})", kRider));
  const std::string id = json::parse(created->body, nullptr, false).value("id", "");
  ASSERT_FALSE(id.empty()) << created->body;
  httplib::Headers op = {{"Authorization", kOperator}};
  record("PATCH", "/v1/landmarks/{id}",
         http_->Patch(("/v1/landmarks/" + id).c_str(), op, R"({"tag": "water fountain", "updateMask": ["tag"]})",
                      "application/json"));
  record("DELETE", "/v1/landmarks/{id}", http_->Delete(("/v1/landmarks/" + id).c_str(), op));
  record("GET", "/v1/map", Get("/v1/map", kRider));
  record("GET", "/v1/map/roads", Get("/v1/map/roads", kRider));
  record("GET", "/v1/vehicles", Get("/v1/vehicles", kRider));
  record("GET", "/v1/vehicles/{id}/history", Get("/v1/vehicles/car-1/history", kRider));
  record("GET", "/v1/vehicles/{id}/history", Get("/v1/vehicles/car-1/history?mission=none", kRider));
  record("GET", "/v1/vehicles/{id}/history", Get("/v1/vehicles/car-1/history?mission=%C0%80%3Cb%3E", kRider));
  const std::string file = map::testing::TempPath("openapi_samples.json");
  std::ofstream(file) << json({{"document", json::parse(doc->body)}, {"samples", samples}}).dump();
  const std::string out = map::testing::TempPath("openapi_check.log");
  const int rc =
      std::system(("cd " + dashboard + " && node test/openapi_check.mjs " + file + " > " + out + " 2>&1").c_str());
  std::ifstream log(out);
  const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  std::printf("%s", text.c_str());
  EXPECT_EQ(rc, 0) << text;
  EXPECT_NE(text.find(std::to_string(samples.size()) + " of " + std::to_string(samples.size()) + " answers valid"),
            std::string::npos);
  std::remove(file.c_str());
  std::remove(out.c_str());
}

TEST_F(GoalGatewayTest, AnswersCarrySecurityHeadersAndTheMediaTypeIsCheckedExactly) {
  auto health = Get("/v1/healthz", nullptr);
  ASSERT_TRUE(health);
  EXPECT_EQ(health->get_header_value("X-Content-Type-Options"), "nosniff");
  EXPECT_NE(health->get_header_value("Content-Security-Policy").find("frame-ancestors 'none'"), std::string::npos);
  EXPECT_NE(health->get_header_value("Content-Security-Policy").find("script-src 'self'"), std::string::npos);
  EXPECT_EQ(Get("/v1/nothing", kRider)->get_header_value("X-Content-Type-Options"), "nosniff");

  auto sneaky = Post("/v1/goals:resolve", R"({"text": "bench"})", kRider, "text/plain; x=application/json");
  EXPECT_EQ(sneaky->status, 415);
  EXPECT_EQ(Body(sneaky)["error"]["code"], 415) << sneaky->body;
  EXPECT_EQ(Post("/v1/goals:resolve", R"({"text": "bench"})", kRider, "application/json; charset=utf-8")->status, 200);
  EXPECT_EQ(Post("/v1/goals:resolve", R"({"text": "bench"})", kRider, "Application/JSON")->status, 200);
  auto large = Post("/v1/goals:resolve", std::string(200 * 1024, ' '), kRider);
  EXPECT_EQ(large->status, 413);
  EXPECT_EQ(Body(large)["error"]["code"], 413) << large->body;
}

TEST_F(GoalGatewayTest, EachTokenHasItsRate) {
  stack_.reset();
  Start(", rate_per_s: 0.01, burst: 3");
  for (int i = 0; i < 3; ++i) EXPECT_EQ(Get("/v1/landmarks:search?q=bench", kRider)->status, 200);
  auto limited = Get("/v1/landmarks:search?q=bench", kRider);
  EXPECT_EQ(limited->status, 429);
  EXPECT_NE(limited->body.find("retry later"), std::string::npos);
  EXPECT_EQ(Get("/v1/landmarks:search?q=bench", kOperator)->status, 200);
}

TEST_F(GoalGatewayTest, TheDashboardsFeedsMapRoadsVehiclesAndLiveStatus) {
  auto info = Get("/v1/map", kRider);
  ASSERT_EQ(info->status, 200) << info->body;
  EXPECT_EQ(Body(info)["edges"], 3);
  auto roads = Get("/v1/map/roads", kRider);
  ASSERT_EQ(roads->status, 200);
  EXPECT_EQ(Body(roads)["edges"].size(), 3u);
  EXPECT_GT(Body(roads)["edges"][0]["polyline"].size(), 2u);
  auto vehicles = Get("/v1/vehicles", kRider);
  ASSERT_EQ(vehicles->status, 200);
  EXPECT_EQ(Body(vehicles)["vehicles"][0]["id"], "car-1");
  EXPECT_EQ(Get("/v1/map/roads", nullptr)->status, 401);

  // Server-sent events, with the token in the query (EventSource sends no headers): the pilot's
  // status arrives as `event: status` with the MissionStatus as JSON.
  std::string events;
  auto sse = http_->Get("/v1/vehicles/car-1/events?access_token=rider-token-for-the-test",
                        [&events](const char* data, size_t n) {
                          events.append(data, n);
                          return events.find("\n\n") == std::string::npos;  // one event is enough
                        });
  EXPECT_NE(events.find("event: status\ndata: {"), std::string::npos) << events;
  EXPECT_NE(events.find("\"state\":\"MISSION_STATE_"), std::string::npos) << events;
  EXPECT_EQ(Get("/v1/vehicles/car-1/events?access_token=nope-nope-nope-nope", nullptr)->status, 401);
  EXPECT_EQ(Get("/v1/vehicles/car-9/events", kRider)->status, 404);

  // The same over gRPC.
  auto stub = v1::GoalService::NewStub(rpc::MakeChannel(stack_->goal_gateway()));  // generated gRPC client
  grpc::ClientContext denied;
  v1::WatchVehicleRequest watch;
  watch.set_vehicle_id("car-1");
  auto reader = stub->WatchVehicle(&denied, watch);
  v1::MissionStatus status;
  EXPECT_FALSE(reader->Read(&status));
  EXPECT_EQ(reader->Finish().error_code(), grpc::StatusCode::UNAUTHENTICATED);
  grpc::ClientContext ctx;
  ctx.AddMetadata("authorization", kRider);
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
  auto live = stub->WatchVehicle(&ctx, watch);
  EXPECT_TRUE(live->Read(&status));
  ctx.TryCancel();
  (void)live->Finish();
}

TEST_F(GoalGatewayTest, TheLlmOnlySaysWhatToLookFor) {
  goal_gateway::testing::FakeChatServer llm;
  ASSERT_TRUE(llm.Start());
  stack_.reset();
  Start("", "  llm: {url: \"" + llm.base_url() + "\", model: fake, deadline_ms: 1000}\n");
  llm.set_reply({200, goal_gateway::testing::ToolCallCompletion("goal", R"({"description": "bench"})")});
  auto r = Post("/v1/goals:resolve", R"({"text": "my feet hurt"})", kRider);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(Body(r)["backend"], "llm:fake");
  EXPECT_EQ(Body(r)["landmark"]["landmark"]["tag"], "bench");

  // A model that tries to delete a landmark is ignored: the offline parser answers, the map is intact.
  auto before = Get("/v1/landmarks", kRider);
  llm.set_reply({200, goal_gateway::testing::ToolCallCompletion("delete_landmark", R"({"id": "node/1"})")});
  r = Post("/v1/goals:resolve", R"({"text": "I need to take out some cash"})", kRider);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(Body(r)["landmark"]["landmark"]["tag"], "atm");
  EXPECT_NE(Body(r)["backend"].get<std::string>().find("rejected"), std::string::npos) << r->body;
  EXPECT_EQ(Get("/v1/landmarks", kRider)->body, before->body);
  llm.Stop();
}

}  // namespace
}  // namespace altpilot
