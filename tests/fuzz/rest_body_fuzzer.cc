// The REST API's JSON bodies as the gateway reads them (protobuf's JSON mapping into the request
// messages), and the shared parser for JSON from outside.
#include <cstddef>
#include <cstdint>
#include <string>

#include <google/protobuf/util/json_util.h>

#include "altpilot/v1/goal.pb.h"
#include "altpilot/v1/map.pb.h"
#include "common/json/untrusted_json.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string body(reinterpret_cast<const char*>(data), size);
  google::protobuf::util::JsonParseOptions options;
  altpilot::v1::GoalRequest goal;
  (void)google::protobuf::util::JsonStringToMessage(body, &goal, options);
  altpilot::v1::CreateLandmarkRequest create;
  (void)google::protobuf::util::JsonStringToMessage(body, &create, options);
  altpilot::v1::UpdateLandmarkRequest update;
  (void)google::protobuf::util::JsonStringToMessage(body, &update, options);
  auto parsed = altpilot::json::ParseUntrustedJson(body, "body");
  if (parsed.ok()) (void)altpilot::json::DumpLenient(*parsed);
  return 0;
}
