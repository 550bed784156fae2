#include "services/goal_gateway/server/openapi.h"

#include <functional>
#include <map>
#include <regex>
#include <set>

#include <google/protobuf/descriptor.h>
#include <yaml-cpp/yaml.h>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_replace.h"
#include "altpilot/v1/goal.pb.h"

namespace altpilot::goal_gateway::server {
namespace {

using google::protobuf::Descriptor;
using google::protobuf::EnumDescriptor;
using google::protobuf::FieldDescriptor;
using nlohmann::json;

constexpr char kPackage[] = "altpilot.v1.";

std::string ComponentName(const std::string& full_name) {
  std::string name = full_name.rfind(kPackage, 0) == 0 ? full_name.substr(sizeof(kPackage) - 1) : full_name;
  return absl::StrReplaceAll(name, {{".", "_"}});
}

json Ref(const std::string& full_name) { return {{"$ref", "#/components/schemas/" + ComponentName(full_name)}}; }

// JSON Schemas of protobuf messages and enums by protobuf's JSON mapping, each once, under
// components/schemas.
class SchemaBuilder {
 public:
  json& schemas() { return schemas_; }

  json Message(const Descriptor* d) {
    if (const json* wkt = WellKnown(d)) return *wkt;
    const std::string name = ComponentName(d->full_name());
    if (!schemas_.contains(name)) {
      schemas_[name] = json::object();  // entered first: a recursive message refers to itself
      json properties = json::object();
      std::vector<std::string> oneofs;
      for (int i = 0; i < d->field_count(); ++i) {
        const FieldDescriptor* f = d->field(i);
        properties[f->json_name()] = Field(f);
      }
      for (int i = 0; i < d->oneof_decl_count(); ++i) {
        const google::protobuf::OneofDescriptor* o = d->oneof_decl(i);
        if (o->is_synthetic()) continue;  // a proto3 `optional`
        std::vector<std::string> members;
        for (int j = 0; j < o->field_count(); ++j) members.push_back(o->field(j)->json_name());
        oneofs.push_back(absl::StrCat(o->name(), ": at most one of ", absl::StrJoin(members, ", ")));
      }
      json schema = {{"type", "object"},
                     {"description", absl::StrCat("protobuf message ", d->full_name(), " (JSON mapping)")},
                     {"properties", properties},
                     {"additionalProperties", false}};
      if (!oneofs.empty()) {
        schema["description"] =
            absl::StrCat(schema["description"].get<std::string>(), "; ", absl::StrJoin(oneofs, "; "));
      }
      schemas_[name] = std::move(schema);
    }
    return Ref(d->full_name());
  }

 private:
  json Enum(const EnumDescriptor* e) {
    const std::string name = ComponentName(e->full_name());
    if (!schemas_.contains(name)) {
      json values = json::array();
      for (int i = 0; i < e->value_count(); ++i) values.push_back(e->value(i)->name());
      // Written by name; read by name or number.
      schemas_[name] = {{"oneOf", {{{"type", "string"}, {"enum", values}}, {{"type", "integer"}}}},
                        {"description", absl::StrCat("protobuf enum ", e->full_name())}};
    }
    return Ref(e->full_name());
  }

  json Scalar(const FieldDescriptor* f) {
    switch (f->cpp_type()) {
      case FieldDescriptor::CPPTYPE_DOUBLE:
      case FieldDescriptor::CPPTYPE_FLOAT:
        if (!schemas_.contains("Number")) {
          schemas_["Number"] = {
              {"description", "a double or float field: a JSON number, or NaN and the infinities as strings"},
              {"oneOf", {{{"type", "number"}}, {{"type", "string"}, {"enum", {"NaN", "Infinity", "-Infinity"}}}}}};
        }
        return {{"$ref", "#/components/schemas/Number"}};
      case FieldDescriptor::CPPTYPE_INT32:
        return {{"type", "integer"}, {"format", "int32"}};
      case FieldDescriptor::CPPTYPE_UINT32:
        return {{"type", "integer"}, {"format", "uint32"}, {"minimum", 0}};
      case FieldDescriptor::CPPTYPE_INT64:
        // Written as a decimal string; read as a string or a number.
        return {{"type", {"string", "integer"}}, {"format", "int64"}, {"pattern", "^-?[0-9]+$"}};
      case FieldDescriptor::CPPTYPE_UINT64:
        return {{"type", {"string", "integer"}}, {"format", "uint64"}, {"pattern", "^[0-9]+$"}};
      case FieldDescriptor::CPPTYPE_BOOL:
        return {{"type", "boolean"}};
      case FieldDescriptor::CPPTYPE_STRING:
        if (f->type() == FieldDescriptor::TYPE_BYTES) return {{"type", "string"}, {"contentEncoding", "base64"}};
        return {{"type", "string"}};
      case FieldDescriptor::CPPTYPE_ENUM:
        return Enum(f->enum_type());
      case FieldDescriptor::CPPTYPE_MESSAGE:
        return Message(f->message_type());
    }
    return json::object();
  }

  json Field(const FieldDescriptor* f) {
    if (f->is_map()) {
      return {{"type", "object"}, {"additionalProperties", Scalar(f->message_type()->map_value())}};
    }
    if (f->is_repeated()) return {{"type", "array"}, {"items", Scalar(f)}};
    return Scalar(f);
  }

  const json* WellKnown(const Descriptor* d) {
    static const std::map<std::string, json>* kinds = new std::map<std::string, json>{
        {"google.protobuf.Timestamp", {{"type", "string"}, {"format", "date-time"}}},
        {"google.protobuf.Duration", {{"type", "string"}, {"pattern", "^-?[0-9]+(\\.[0-9]+)?s$"}}},
    };
    const auto it = kinds->find(d->full_name());
    return it == kinds->end() ? nullptr : &it->second;
  }

  json schemas_ = json::object();
};

const Descriptor* Find(const char* name) {
  return google::protobuf::DescriptorPool::generated_pool()->FindMessageTypeByName(absl::StrCat(kPackage, name));
}

// One operation of the REST API.
struct Operation {
  const char* method;  // lower case, as OpenAPI writes it
  const char* path;
  const char* id;
  const char* summary;
  const char* role;      // "rider", "operator" or "none"
  const char* request;   // message read from the body (nullptr: none)
  const char* response;  // message answered (nullptr: see `special`)
  std::vector<json> parameters;
  std::vector<int> errors;
};

json PathParameter(const char* name, const char* pattern, const char* description) {
  return {{"name", name},
          {"in", "path"},
          {"required", true},
          {"description", description},
          {"schema", {{"type", "string"}, {"pattern", pattern}}}};
}

json QueryParameter(const char* name, json schema, const char* description, bool required = false) {
  return {{"name", name}, {"in", "query"}, {"required", required}, {"description", description}, {"schema", schema}};
}

const std::vector<Operation>& Operations() {
  static const auto* ops = new std::vector<Operation>{
      {"get", "/v1/healthz", "health", "Whether the gateway serves", "none", nullptr, nullptr, {}, {}},
      {"get", "/v1/openapi.json", "openapi", "This document", "none", nullptr, nullptr, {}, {}},
      {"post", "/v1/goals", "submitGoal",
       "Resolve a request to a place and start the mission on the vehicle (a record is stored before the answer); "
       "an ambiguous resolution starts nothing (GOAL_STATE_NEEDS_CHOICE) unless acceptAmbiguous",
       "rider", "GoalRequest", "GoalRecord", {}, {400, 401, 403, 404, 409, 413, 415, 429, 503, 504}},
      {"post", "/v1/goals:resolve", "resolveGoal", "Resolve a request to a place without starting a mission", "rider",
       "GoalRequest", "GoalResolution", {}, {400, 401, 404, 413, 415, 429, 503, 504}},
      {"get", "/v1/goals/{id}", "getGoal", "A stored goal with its mission's live status", "rider", nullptr,
       "GoalRecord", {PathParameter("id", "^[A-Za-z0-9_\\-]{1,64}$", "the goal's id")}, {401, 404, 429, 503}},
      {"get", "/v1/landmarks", "listLandmarks", "Landmarks, optionally inside a box", "rider", nullptr,
       "ListLandmarksResponse",
       {QueryParameter("bbox", {{"type", "string"}, {"pattern", "^[-0-9.eE+]+(,[-0-9.eE+]+){3}$"}},
                       "min_lat,min_lon,max_lat,max_lon (degrees)"),
        QueryParameter("limit", {{"type", "integer"}, {"minimum", 0}}, "at most this many (0: the server's cap)")},
       {400, 401, 429, 503}},
      {"get", "/v1/landmarks:search", "searchLandmarks", "Landmarks whose tags mean what the text says, best first",
       "rider", nullptr, "SearchLandmarksResponse",
       {QueryParameter("q", {{"type", "string"}, {"minLength", 1}}, "what to look for (\"somewhere to sit\")", true),
        QueryParameter("k", {{"type", "integer"}, {"minimum", 1}}, "how many (default 10)")},
       {400, 401, 429, 503}},
      {"post", "/v1/landmarks", "createLandmark",
       "Add a landmark (with requestId, a retry after a lost answer returns the first landmark; after the "
       "landmark was deleted, 409)",
       "operator", "CreateLandmarkRequest", "Landmark", {}, {400, 401, 403, 409, 413, 415, 429, 503}},
      {"patch", "/v1/landmarks/{id}", "updateLandmark", "Change a landmark's tag or position (updateMask)",
       "operator", "UpdateLandmarkRequest", "Landmark",
       {PathParameter("id", "^[A-Za-z0-9_\\-/]{1,80}$", "the landmark's id")},
       {400, 401, 403, 404, 413, 415, 429, 503}},
      {"delete", "/v1/landmarks/{id}", "deleteLandmark", "Remove a landmark", "operator", nullptr,
       "DeleteLandmarkResponse", {PathParameter("id", "^[A-Za-z0-9_\\-/]{1,80}$", "the landmark's id")},
       {401, 403, 404, 429, 503}},
      {"get", "/v1/findings", "listFindings",
       "What the fleet's drives say about the landmarks (the landmark audit): likely missing, misplaced, mislabeled "
       "landmarks and candidate new ones, with their evidence and confidence; open ones unless include_resolved",
       "operator", nullptr, "ListFindingsResponse",
       {QueryParameter("bbox", {{"type", "string"}, {"pattern", "^[-0-9.eE+]+(,[-0-9.eE+]+){3}$"}},
                       "min_lat,min_lon,max_lat,max_lon (degrees)"),
        QueryParameter("kinds", {{"type", "string"}},
                       "comma list of likely_missing, likely_misplaced, likely_mislabeled, candidate_new"),
        QueryParameter("include_resolved", {{"type", "boolean"}}, "also accepted and rejected findings")},
       {400, 401, 403, 429, 503}},
      {"post", "/v1/findings/{id}:accept", "acceptFinding",
       "Apply a finding to the landmark store (source audit, recorded under the operator's name); every car gets "
       "the change through the landmark stream",
       "operator", nullptr, "Finding",
       {PathParameter("id", "^[A-Za-z0-9_\\-:#/.]{1,200}$", "the finding's id")}, {401, 403, 404, 409, 429, 503}},
      {"post", "/v1/findings/{id}:reject", "rejectFinding", "Record that a finding is wrong (nothing changes)",
       "operator", nullptr, "Finding",
       {PathParameter("id", "^[A-Za-z0-9_\\-:#/.]{1,200}$", "the finding's id")}, {401, 403, 404, 409, 429, 503}},
      {"get", "/v1/map", "getMapInfo", "The loaded map: extent, projection, road and landmark counts", "rider",
       nullptr, "MapInfo", {}, {401, 409, 429, 503}},
      {"get", "/v1/map/roads", "getRoads", "The road network in the map frame (polylines)", "rider", nullptr,
       "RoadNetwork", {}, {401, 409, 429, 503}},
      {"get", "/v1/vehicles", "listVehicles", "The vehicles the gateway knows, with their latest status", "rider",
       nullptr, "ListVehiclesResponse", {}, {401, 429, 503}},
      {"get", "/v1/vehicles/{id}/history", "getVehicleHistory",
       "What the gateway kept of the vehicle's current (or a recent) mission: the track so far, the spread / error "
       "/ latency samples and the state changes, bounded per mission, with the list of recent missions",
       "rider", nullptr, "VehicleHistory",
       {PathParameter("id", "^[A-Za-z0-9_\\-]{1,64}$", "the vehicle's id"),
        QueryParameter("mission", {{"type", "string"}, {"pattern", "^[A-Za-z0-9_\\-]{0,64}$"}},
                       "a mission of `missions` (default: the current one)")},
       {400, 401, 404, 429, 503}},
      {"get", "/v1/vehicles/{id}/events", "watchVehicle",
       "Server-sent events of one vehicle: `event: status` with `data:` a MissionStatus (JSON), the latest only; "
       "`: ping` every 10 s. EventSource sends no headers: the token may be given as access_token",
       "rider", nullptr, nullptr,
       {PathParameter("id", "^[A-Za-z0-9_\\-]{1,64}$", "the vehicle's id"),
        QueryParameter("access_token", {{"type", "string"}}, "the bearer token, for EventSource")},
       {401, 404, 429, 503}},
  };
  return *ops;
}

const char* Reason(int code) {
  switch (code) {
    case 400: return "Invalid argument (INVALID_ARGUMENT): the message says which field and why";
    case 401: return "No or an unknown token (UNAUTHENTICATED); WWW-Authenticate: Bearer";
    case 403: return "The token's role may not do this (PERMISSION_DENIED)";
    case 404: return "Not found (NOT_FOUND): no such goal / landmark / vehicle, or nothing matches the text";
    case 409: return "Not possible now (FAILED_PRECONDITION): a mission is running, no map is loaded, a retry of a "
                     "deleted landmark's create, a finding decided already";
    case 413: return "The body is larger than rest.max_body_bytes (decided from Content-Length)";
    case 415: return "The body's media type is not application/json";
    case 429: return "Over the token's rate, or too many event streams (RESOURCE_EXHAUSTED)";
    case 503: return "A service behind the gateway does not answer (UNAVAILABLE)";
    case 504: return "A service behind the gateway answered too late (DEADLINE_EXCEEDED)";
  }
  return "Error";
}

// Strings YAML would read as something else (a number, a bool, null) or not at all.
bool NeedsQuotes(const std::string& s) {
  static const std::regex kTyped(
      "^(|~|null|Null|NULL|true|True|TRUE|false|False|FALSE|yes|no|on|off|[-+]?[0-9][0-9_.eE+-]*|\\.inf|\\.nan)$");
  return std::regex_match(s, kTyped) || s.front() == ' ' || s.back() == ' ';
}

void Emit(YAML::Emitter& out, const json& j) {
  switch (j.type()) {
    case json::value_t::object:
      out << YAML::BeginMap;
      for (const auto& [k, v] : j.items()) {
        out << YAML::Key;
        if (NeedsQuotes(k)) {
          out << YAML::DoubleQuoted << k;
        } else {
          out << k;
        }
        out << YAML::Value;
        Emit(out, v);
      }
      out << YAML::EndMap;
      break;
    case json::value_t::array:
      out << YAML::BeginSeq;
      for (const auto& v : j) Emit(out, v);
      out << YAML::EndSeq;
      break;
    case json::value_t::string: {
      const std::string& s = j.get_ref<const std::string&>();
      if (s.empty() || NeedsQuotes(s)) {
        out << YAML::DoubleQuoted << s;
      } else {
        out << s;
      }
      break;
    }
    case json::value_t::boolean:
      out << (j.get<bool>() ? "true" : "false");
      break;
    case json::value_t::number_integer:
      out << j.get<int64_t>();
      break;
    case json::value_t::number_unsigned:
      out << j.get<uint64_t>();
      break;
    case json::value_t::number_float:
      out << j.get<double>();
      break;
    default:
      out << YAML::Null;
  }
}

}  // namespace

nlohmann::json OpenApiDocument() {
  SchemaBuilder schemas;
  json paths = json::object();
  for (const Operation& op : Operations()) {
    json o = {{"operationId", op.id}, {"summary", op.summary}, {"x-altpilot-role", op.role}, {"tags", {"altpilot"}}};
    if (std::string(op.role) == "none") o["security"] = json::array();
    if (!op.parameters.empty()) o["parameters"] = op.parameters;
    if (op.request != nullptr) {
      o["requestBody"]["required"] = true;
      o["requestBody"]["content"]["application/json"]["schema"] = schemas.Message(Find(op.request));
    }
    json ok;
    const std::string path = op.path;
    const auto body = [](const char* type, json schema) {
      json content = json::object();
      content[type] = {{"schema", std::move(schema)}};
      return content;
    };
    if (path == "/v1/healthz") {
      json health = {{"type", "object"}, {"required", {"status"}}};
      health["properties"]["status"] = {{"type", "string"}, {"enum", {"SERVING"}}};
      ok = {{"description", "Serving"}, {"content", body("application/json", health)}};
    } else if (path == "/v1/openapi.json") {
      ok = {{"description", "This document"}, {"content", body("application/json", {{"type", "object"}})}};
    } else if (op.response == nullptr) {
      schemas.Message(Find("MissionStatus"));
      ok = {{"description",
             "An event stream; each `data:` line is a MissionStatus (#/components/schemas/MissionStatus)"},
            {"content", body("text/event-stream", {{"type", "string"}})}};
    } else {
      ok = {{"description", "OK"}, {"content", body("application/json", schemas.Message(Find(op.response)))}};
    }
    o["responses"]["200"] = ok;
    for (int code : op.errors) {
      json& r = o["responses"][std::to_string(code)];
      r["description"] = Reason(code);
      r["content"]["application/json"]["schema"]["$ref"] = "#/components/schemas/Error";
    }
    paths[op.path][op.method] = std::move(o);
  }
  schemas.schemas()["Error"] = {
      {"type", "object"},
      {"description", "Every error answer; code is the HTTP status, status the gRPC code's name"},
      {"properties",
       {{"error",
         {{"type", "object"},
          {"properties",
           {{"code", {{"type", "integer"}}}, {"status", {{"type", "string"}}}, {"message", {{"type", "string"}}}}},
          {"required", {"code", "status", "message"}}}}}},
      {"required", {"error"}}};
  return {
      {"openapi", "3.1.0"},
      {"info",
       {{"title", "altpilot goal gateway REST API"},
        {"version", "v1"},
        {"description",
         "Riders send goals in words or points, operators annotate the map, dashboards watch vehicles. Bodies are "
         "protobuf's JSON mapping of the altpilot.v1 GoalService messages (proto/altpilot/v1/goal.proto): "
         "lowerCamelCase names (snake_case accepted on input), unknown fields are errors, 64-bit integers are "
         "strings, enums are names. Every call but health and this document carries Authorization: Bearer TOKEN; "
         "a route's x-altpilot-role says which role it needs (operator tokens may do what riders may)."}}},
      {"servers", {{{"url", "/"}, {"description", "the gateway that serves this document"}}}},
      {"security", {{{"bearer", json::array()}}}},
      {"paths", paths},
      {"components",
       {{"schemas", schemas.schemas()},
        {"securitySchemes",
         {{"bearer",
           {{"type", "http"},
            {"scheme", "bearer"},
            {"description", "A token of auth.tokens_file (role rider or operator)"}}}}}}},
  };
}

std::string OpenApiYaml() {
  YAML::Emitter out;
  out.SetIndent(2);
  Emit(out, OpenApiDocument());
  return std::string(out.c_str()) + "\n";
}

std::vector<std::string> OpenApiOperations(const nlohmann::json& document) {
  std::vector<std::string> out;
  if (!document.contains("paths") || !document["paths"].is_object()) return out;
  for (const auto& [path, item] : document["paths"].items()) {
    if (!item.is_object()) continue;
    for (const auto& [method, op] : item.items()) {
      std::string m = method;
      for (char& c : m) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      out.push_back(m + " " + path);
    }
  }
  return out;
}

}  // namespace altpilot::goal_gateway::server
