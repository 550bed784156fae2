#ifndef ALTPILOT_SERVICES_GOAL_GATEWAY_LLM_INTERNAL_BASE_URL_H_
#define ALTPILOT_SERVICES_GOAL_GATEWAY_LLM_INTERNAL_BASE_URL_H_

#include <string>
#include <string_view>

#include "absl/status/statusor.h"

namespace altpilot::goal_gateway::internal {

// An OpenAI-style base_url split the way httplib::Client wants it.
struct Endpoint {
  std::string origin;  // "scheme://host[:port]", scheme lower-cased; IPv6 hosts stay bracketed
  std::string path;    // the path prefix without a trailing '/': "/v1", or "" for none
};

// INVALID_ARGUMENT (naming base_url) unless `url` is http:// or https:// (the latter only when
// cpp-httplib has OpenSSL) with a host, an optional port 1..65535, no user info, query or fragment.
absl::StatusOr<Endpoint> ParseBaseUrl(std::string_view url);

}  // namespace altpilot::goal_gateway::internal

#endif  // ALTPILOT_SERVICES_GOAL_GATEWAY_LLM_INTERNAL_BASE_URL_H_
