#ifndef ALTPILOT_SERVICES_GOAL_GATEWAY_LLM_INTERNAL_TEXT_H_
#define ALTPILOT_SERVICES_GOAL_GATEWAY_LLM_INTERNAL_TEXT_H_

#include <cstddef>
#include <string>
#include <string_view>

#include "absl/status/statusor.h"

// Checks on text that came from a model or a server, before it goes into a goal or a status
// message.
namespace altpilot::goal_gateway::internal {

// At most 8 words: a place description, not a sentence (and not room for instructions).
inline constexpr size_t kMaxDescriptionWords = 8;

// `text` without leading and trailing ASCII whitespace. (absl::StripAsciiWhitespace does not take
// std::string_view here: Debian 12's abseil has its own absl::string_view.)
std::string_view TrimAsciiWhitespace(std::string_view text);

// True when `text` has a C0 control byte or DEL (CR/LF included).
bool HasControlBytes(std::string_view text);

// `text` quoted for an error message: at most max_bytes (cut on a UTF-8 boundary, "..." appended),
// control bytes shown as '?'.
std::string Excerpt(std::string_view text, size_t max_bytes);

// The trimmed description, or INVALID_ARGUMENT: empty, more than max_chars code points, not UTF-8,
// a control character (C0, DEL, C1, U+2028/2029) or a bidi override/isolate (U+202A-202E,
// U+2066-2069, which can make a description display as something else), or too many words.
absl::StatusOr<std::string> ValidateDescription(std::string_view raw, size_t max_chars);

}  // namespace altpilot::goal_gateway::internal

#endif  // ALTPILOT_SERVICES_GOAL_GATEWAY_LLM_INTERNAL_TEXT_H_
