// An LLM server's reply (attacker-controlled when the server is): never a crash; an accepted
// description is validated text.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "common/text/utf8.h"
#include "services/goal_gateway/llm/llm_goal_parser.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  altpilot::goal_gateway::LlmOptions options;
  options.base_url = "http://127.0.0.1:8000/v1";
  auto description =
      altpilot::goal_gateway::ParseGoalToolCall(std::string_view(reinterpret_cast<const char*>(data), size), options);
  if (description.ok() && (description->empty() || !altpilot::text::IsValidUtf8(*description))) std::abort();
  return 0;
}
