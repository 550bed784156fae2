#ifndef ALTPILOT_COMMON_JSON_UNTRUSTED_JSON_H_
#define ALTPILOT_COMMON_JSON_UNTRUSTED_JSON_H_

#include <string_view>

#include <nlohmann/json.hpp>

#include "absl/status/statusor.h"

namespace altpilot::json {

// Deepest nesting a document from outside may have. Real GeoJSON, LLM replies and cache files
// nest a handful of levels; nlohmann's parser is iterative, but copying or printing a tree
// recurses once per level, so an 80,000-deep document of 600 kB would overflow the stack.
inline constexpr int kMaxUntrustedDepth = 64;

// The nesting depth of `text` (objects and arrays; brackets inside strings do not count),
// scanning no further than max_depth + 1 levels. Linear, no allocation; on text that is not JSON
// the figure is meaningless (the parse rejects it anyway).
int NestingDepth(std::string_view text, int max_depth = kMaxUntrustedDepth);

// Parses a JSON document that came from outside: INVALID_ARGUMENT naming `what` when it is not
// JSON (with the byte offset nlohmann reports) or nests deeper than `max_depth`. Never throws.
absl::StatusOr<nlohmann::json> ParseUntrustedJson(std::string_view text, std::string_view what,
                                                  int max_depth = kMaxUntrustedDepth);

// The member `key` of `object`, or nullptr when `object` is not an object or lacks it: for walking
// a document from outside by reference, checking each member's type before using it.
const nlohmann::json* Member(const nlohmann::json& object, const char* key);

// Prints a value that may hold strings that are not valid UTF-8 (nlohmann's dump throws on
// them): each invalid byte becomes U+FFFD. Never throws.
std::string DumpLenient(const nlohmann::json& value, int indent = -1);

}  // namespace altpilot::json

#endif  // ALTPILOT_COMMON_JSON_UNTRUSTED_JSON_H_
