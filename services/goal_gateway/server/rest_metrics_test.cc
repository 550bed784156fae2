// The REST server's own counters, on a real socket: every answer is counted by a route from a
// fixed set and its status, refusals before routing (413) and unknown paths included.
#include "services/goal_gateway/server/rest_server.h"

#include <prometheus/registry.h>
#include <prometheus/text_serializer.h>

#include <gtest/gtest.h>

// After Eigen (through rest_server.h): httplib pulls in <resolv.h>, whose `_res` macro breaks
// Eigen's headers included after it.
#include <httplib.h>

namespace altpilot::goal_gateway::server {
namespace {

TEST(RestMetricsTest, AnswersAreCountedByRouteAndStatusWithoutNewSeriesPerPath) {
  prometheus::Registry registry;
  RestOptions options;
  options.address = "127.0.0.1:0";
  options.max_body_bytes = 1024;
  // No gateway: only routes that never reach it are called (health, unknown paths, refusals).
  auto rest = RestServer::Start(options, /*gateway=*/nullptr, &registry);
  ASSERT_TRUE(rest.ok()) << rest.status();
  httplib::Client client("127.0.0.1", (*rest)->port());
  for (int i = 0; i < 3; ++i) ASSERT_EQ(client.Get("/v1/healthz")->status, 200);
  for (int i = 0; i < 25; ++i) ASSERT_EQ(client.Get(("/v1/probe-" + std::to_string(i)).c_str())->status, 404);
  ASSERT_EQ(client.Post("/v1/goals", std::string(4096, ' '), "application/json")->status, 413);
  (*rest)->Shutdown();

  const std::string text = prometheus::TextSerializer().Serialize(registry.Collect());
  EXPECT_NE(text.find(R"(altpilot_rest_requests_total{code="200",route="GET /v1/healthz"} 3)"), std::string::npos) << text;
  EXPECT_NE(text.find(R"(altpilot_rest_requests_total{code="404",route="unknown /v1"} 25)"), std::string::npos) << text;
  EXPECT_NE(text.find(R"(altpilot_rest_requests_total{code="413",route="POST /v1/goals"} 1)"), std::string::npos) << text;
  EXPECT_EQ(text.find("probe-"), std::string::npos) << "a path became a label value";
}

}  // namespace
}  // namespace altpilot::goal_gateway::server
