// Landmark tags and ids as any client may send them: validation never crashes, and whatever it
// accepts is text that protobuf and JSON can carry (so a store never holds what it cannot list).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include <nlohmann/json.hpp>

#include "common/text/utf8.h"
#include "services/map/landmark.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace altpilot;
  const std::string text(reinterpret_cast<const char*>(data), size);
  map::Landmark lm;
  lm.position = {48.2, 16.37};
  lm.tag = map::NormalizeTag(text);
  lm.id = text.substr(0, 64);
  if (map::ValidateLandmark(lm).ok()) {
    if (!text::IsValidUtf8(lm.tag) || !text::IsValidUtf8(lm.id)) std::abort();
    (void)nlohmann::json({{"tag", lm.tag}, {"id", lm.id}}).dump();  // throws (and aborts) on invalid UTF-8
  }
  size_t pos = 0;
  while (pos < text.size()) {
    const size_t before = pos;
    if (!text::NextCodePoint(text, &pos)) break;
    if (pos <= before || pos > before + 4) std::abort();
  }
  return 0;
}
