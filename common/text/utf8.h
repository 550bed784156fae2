#ifndef ALTPILOT_COMMON_TEXT_UTF8_H_
#define ALTPILOT_COMMON_TEXT_UTF8_H_

#include <cstddef>
#include <optional>
#include <string_view>

namespace altpilot::text {

// The code point that starts at text[*pos], advancing *pos past it; nullopt (and *pos
// unchanged) on anything RFC 3629 does not allow: a stray continuation byte, a truncated
// sequence, an overlong form (C0 80 for NUL), a UTF-16 surrogate (U+D800–DFFF) or a code point
// above U+10FFFF. Text that passes is what protobuf, nlohmann::json and browsers accept as UTF-8.
std::optional<char32_t> NextCodePoint(std::string_view text, size_t* pos);

// Whether all of `text` is well-formed UTF-8 (see NextCodePoint).
bool IsValidUtf8(std::string_view text);

}  // namespace altpilot::text

#endif  // ALTPILOT_COMMON_TEXT_UTF8_H_
