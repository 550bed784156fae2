// The OpenAPI document against the REST server it describes: the same routes, every schema it
// refers to defined, and docs/openapi.yaml as generated. (That it is a valid OpenAPI 3.1 document,
// and that real answers validate against it, is checked by an independent validator in
// GoalGatewayTest.RealAnswersValidateAgainstTheOpenApiDocument.)
#include "services/goal_gateway/server/openapi.h"

#include <algorithm>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "services/goal_gateway/server/rest_server.h"

namespace altpilot::goal_gateway::server {
namespace {

using nlohmann::json;

TEST(OpenApiTest, DescribesExactlyTheRoutesTheServerServes) {
  RestOptions options;
  options.address = "127.0.0.1:0";
  options.dashboard_dir = "";
  auto rest = RestServer::Start(options, /*gateway=*/nullptr, nullptr);  // no request reaches a gateway
  ASSERT_TRUE(rest.ok()) << rest.status();
  std::vector<std::string> served = (*rest)->routes();
  (*rest)->Shutdown();
  std::vector<std::string> documented = OpenApiOperations(OpenApiDocument());
  std::sort(served.begin(), served.end());
  std::sort(documented.begin(), documented.end());
  EXPECT_EQ(served, documented);
  EXPECT_GE(served.size(), 14u);
}

TEST(OpenApiTest, EverySchemaItRefersToIsDefined) {
  const json doc = OpenApiDocument();
  EXPECT_EQ(doc["openapi"], "3.1.0");
  std::set<std::string> refs;
  std::function<void(const json&)> walk = [&](const json& j) {
    if (j.is_object()) {
      for (const auto& [k, v] : j.items()) {
        if (k == "$ref" && v.is_string()) refs.insert(v.get<std::string>());
        walk(v);
      }
    } else if (j.is_array()) {
      for (const auto& v : j) walk(v);
    }
  };
  walk(doc);
  ASSERT_FALSE(refs.empty());
  for (const std::string& r : refs) {
    ASSERT_EQ(r.rfind("#/components/schemas/", 0), 0u) << r;
    EXPECT_TRUE(doc["components"]["schemas"].contains(r.substr(21))) << r << " is not defined";
  }
  // The JSON mapping, spot-checked: names, 64-bit integers, enums, a field added lately.
  const json& schemas = doc["components"]["schemas"];
  EXPECT_TRUE(schemas["GoalResolution"]["properties"].contains("dropoff"));
  EXPECT_TRUE(schemas["GoalRequest"]["properties"].contains("fromLat")) << "lowerCamelCase names";
  EXPECT_EQ(schemas["Landmark"]["properties"]["revision"]["format"], "uint64");
  const json& states = schemas["MissionState"]["oneOf"][0]["enum"];
  EXPECT_NE(std::find(states.begin(), states.end(), "MISSION_STATE_ARRIVED"), states.end());
  EXPECT_EQ(doc["paths"]["/v1/landmarks"]["post"]["x-altpilot-role"], "operator");
  EXPECT_TRUE(doc["paths"]["/v1/healthz"]["get"]["security"].empty()) << "health needs no token";
}

TEST(OpenApiTest, TheCommittedYamlIsTheGeneratedDocument) {
  std::ifstream in(std::string(ALTPILOT_SOURCE_DIR) + "/docs/openapi.yaml");
  ASSERT_TRUE(in) << "docs/openapi.yaml is missing: altpilot openapi > docs/openapi.yaml";
  std::stringstream committed;
  committed << in.rdbuf();
  EXPECT_EQ(committed.str(), OpenApiYaml()) << "docs/openapi.yaml is stale: altpilot openapi > docs/openapi.yaml";
}

}  // namespace
}  // namespace altpilot::goal_gateway::server
