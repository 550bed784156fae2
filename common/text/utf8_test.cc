#include "common/text/utf8.h"

#include <string>

#include <gtest/gtest.h>

namespace altpilot::text {
namespace {

TEST(Utf8Test, AcceptsWellFormedText) {
  for (const char* ok : {"", "bench", "caf\xc3\xa9", "\xe2\x82\xac", "\xf0\x9f\x9a\x97", "\xf4\x8f\xbf\xbf",
                               "\xed\x9f\xbf", "\xee\x80\x80"}) {
    EXPECT_TRUE(IsValidUtf8(ok)) << ok;
  }
  size_t pos = 0;
  const std::string euro = "a\xe2\x82\xac";
  EXPECT_EQ(NextCodePoint(euro, &pos), U'a');
  EXPECT_EQ(NextCodePoint(euro, &pos), U'\u20ac');
  EXPECT_EQ(pos, euro.size());
  EXPECT_EQ(NextCodePoint(euro, &pos), std::nullopt);
}

// What a validator that only checks the byte pattern lets through, and protobuf and JSON refuse.
TEST(Utf8Test, RefusesOverlongFormsSurrogatesAndCodePointsAboveTheRange) {
  for (const std::string& bad : {
           std::string("\xc0\x80"),          // overlong NUL
           std::string("\xc1\xbf"),          // overlong '\x7f'
           std::string("\xe0\x80\xaf"),      // overlong '/'
           std::string("\xf0\x80\x80\xaf"),  // overlong '/'
           std::string("\xed\xa0\x80"),      // U+D800, a surrogate
           std::string("\xed\xbf\xbf"),      // U+DFFF
           std::string("\xf4\x90\x80\x80"),  // U+110000
           std::string("\xf8\x88\x80\x80\x80"),
           std::string("\x80"), std::string("\xc3"), std::string("\xe2\x82"), std::string("\xff")}) {
    EXPECT_FALSE(IsValidUtf8(bad)) << testing::PrintToString(bad);
    size_t pos = 0;
    EXPECT_EQ(NextCodePoint(bad, &pos), std::nullopt);
    EXPECT_EQ(pos, 0u);
  }
}

}  // namespace
}  // namespace altpilot::text
