#ifndef ALTPILOT_SERVICES_GOAL_GATEWAY_SERVER_OPENAPI_H_
#define ALTPILOT_SERVICES_GOAL_GATEWAY_SERVER_OPENAPI_H_

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace altpilot::goal_gateway::server {

// The REST API (rest_server.cc) as an OpenAPI 3.1 document: its paths, parameters, bodies,
// status codes, error body, the bearer-token scheme and each route's role are written in
// openapi.cc; every body's schema is generated from the protobuf message the route reads or
// writes, by protobuf's JSON mapping (what the server speaks: lowerCamelCase names, 64-bit
// integers as strings, enums by name, NaN and infinities as strings). Served at
// GET /v1/openapi.json; docs/openapi.yaml is `altpilot openapi` (a test keeps the two the same).
nlohmann::json OpenApiDocument();

// The document as YAML.
std::string OpenApiYaml();

// "METHOD /path" of every operation the document describes, with the path's parameters in
// braces ("GET /v1/goals/{id}").
std::vector<std::string> OpenApiOperations(const nlohmann::json& document);

}  // namespace altpilot::goal_gateway::server

#endif  // ALTPILOT_SERVICES_GOAL_GATEWAY_SERVER_OPENAPI_H_
