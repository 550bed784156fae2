#include "common/text/utf8.h"

namespace altpilot::text {

std::optional<char32_t> NextCodePoint(std::string_view text, size_t* pos) {
  if (*pos >= text.size()) return std::nullopt;
  const auto lead = static_cast<unsigned char>(text[*pos]);
  const size_t length = lead < 0x80 ? 1 : (lead >> 5) == 0x6 ? 2 : (lead >> 4) == 0xE ? 3 : (lead >> 3) == 0x1E ? 4 : 0;
  if (length == 0 || *pos + length > text.size()) return std::nullopt;
  char32_t code_point = length == 1 ? lead : length == 2 ? (lead & 0x1F) : length == 3 ? (lead & 0x0F) : (lead & 0x07);
  for (size_t k = 1; k < length; ++k) {
    const auto c = static_cast<unsigned char>(text[*pos + k]);
    if ((c >> 6) != 0x2) return std::nullopt;
    code_point = (code_point << 6) | (c & 0x3F);
  }
  constexpr char32_t kMinForLength[] = {0, 0, 0x80, 0x800, 0x10000};
  if (code_point < kMinForLength[length] || code_point > 0x10FFFF || (code_point >= 0xD800 && code_point <= 0xDFFF)) {
    return std::nullopt;
  }
  *pos += length;
  return code_point;
}

bool IsValidUtf8(std::string_view text) {
  for (size_t pos = 0; pos < text.size();) {
    if (!NextCodePoint(text, &pos)) return false;
  }
  return true;
}

}  // namespace altpilot::text
