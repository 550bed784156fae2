#include "services/goal_gateway/llm/internal/text.h"

#include <cstdint>
#include <cstdio>
#include <optional>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "common/text/utf8.h"

namespace altpilot::goal_gateway::internal {
namespace {

bool IsControlByte(char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7F; }

bool IsContinuationByte(char c) { return (static_cast<unsigned char>(c) & 0xC0) == 0x80; }

bool IsUnprintable(uint32_t c) {
  return c < 0x20 || (c >= 0x7F && c <= 0x9F) || c == 0x2028 || c == 0x2029 ||
         (c >= 0x202A && c <= 0x202E) || (c >= 0x2066 && c <= 0x2069);
}

}  // namespace

std::string_view TrimAsciiWhitespace(std::string_view text) {
  constexpr std::string_view kWhitespace = " \t\n\v\f\r";
  const size_t first = text.find_first_not_of(kWhitespace);
  if (first == std::string_view::npos) return {};
  return text.substr(first, text.find_last_not_of(kWhitespace) - first + 1);
}

bool HasControlBytes(std::string_view text) {
  for (const char c : text) {
    if (IsControlByte(c)) return true;
  }
  return false;
}

std::string Excerpt(std::string_view text, size_t max_bytes) {
  const bool cut = text.size() > max_bytes;
  if (cut) {
    size_t end = max_bytes;
    while (end > 0 && IsContinuationByte(text[end])) --end;
    text = text.substr(0, end);
  }
  std::string excerpt(text);
  for (char& c : excerpt) {
    if (IsControlByte(c)) c = '?';
  }
  if (cut) excerpt += "...";
  return excerpt;
}

absl::StatusOr<std::string> ValidateDescription(std::string_view raw, size_t max_chars) {
  const std::string_view description = TrimAsciiWhitespace(raw);
  if (description.empty()) return absl::InvalidArgumentError("the description is empty");
  size_t chars = 0;
  for (size_t pos = 0; pos < description.size(); ++chars) {
    const std::optional<char32_t> code_point = altpilot::text::NextCodePoint(description, &pos);
    if (!code_point) return absl::InvalidArgumentError("the description is not valid UTF-8");
    if (IsUnprintable(*code_point)) {
      char code[16];
      std::snprintf(code, sizeof(code), "U+%04X", static_cast<unsigned>(*code_point));
      return absl::InvalidArgumentError(
          absl::StrCat("the description contains a control character (", code, ")"));
    }
  }
  if (chars > max_chars) {
    return absl::InvalidArgumentError(absl::StrCat("the description has ", chars,
                                                   " characters, more than ", max_chars, ": \"",
                                                   Excerpt(description, 40), "\""));
  }
  size_t words = 0;
  for (size_t i = 0; i < description.size(); ++i) {
    if (description[i] != ' ' && (i == 0 || description[i - 1] == ' ')) ++words;
  }
  if (words > kMaxDescriptionWords) {
    return absl::InvalidArgumentError(
        absl::StrCat("the description has ", words, " words, more than ", kMaxDescriptionWords));
  }
  return std::string(description);
}

}  // namespace altpilot::goal_gateway::internal
