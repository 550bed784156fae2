#include "common/json/untrusted_json.h"

#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace altpilot::json {
namespace {

using ::testing::HasSubstr;

TEST(NestingDepthTest, CountsObjectsAndArraysNotBracketsInStrings) {
  EXPECT_EQ(NestingDepth("1"), 0);
  EXPECT_EQ(NestingDepth(R"({"a": [1, {"b": []}]})"), 4);
  EXPECT_EQ(NestingDepth(R"({"a": "[[[[{{{{", "b": "\"[["})"), 1);
  EXPECT_EQ(NestingDepth(R"(["\\", [[]]])"), 3);
}

TEST(ParseUntrustedJsonTest, ParsesAShallowDocument) {
  auto doc = ParseUntrustedJson(R"({"type": "Feature", "n": [1, 2]})", "GeoJSON");
  ASSERT_TRUE(doc.ok()) << doc.status();
  EXPECT_EQ((*doc)["n"][1], 2);
}

// 80,000 levels in 160 kB: a recursive copy or dump of this tree overflows the stack.
TEST(ParseUntrustedJsonTest, RefusesADeeplyNestedDocumentWithoutRecursing) {
  const std::string deep = std::string(80000, '[') + std::string(80000, ']');
  auto doc = ParseUntrustedJson(deep, "the body");
  ASSERT_FALSE(doc.ok());
  EXPECT_EQ(doc.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(doc.status().message(), HasSubstr("the body is nested more than 64 levels"));
  const std::string objects = [] {
    std::string s;
    for (int i = 0; i < 70; ++i) s += R"({"a":)";
    s += "1";
    for (int i = 0; i < 70; ++i) s += "}";
    return s;
  }();
  EXPECT_FALSE(ParseUntrustedJson(objects, "x").ok());
  EXPECT_TRUE(ParseUntrustedJson(objects, "x", 70).ok());
}

TEST(ParseUntrustedJsonTest, NamesWhatIsWrongWithTextThatIsNotJson) {
  for (const std::string& bad : std::vector<std::string>{"", "{", R"({"a": tru})", "[1,]", "\"\xff\""}) {
    auto doc = ParseUntrustedJson(bad, "reply");
    ASSERT_FALSE(doc.ok()) << bad;
    EXPECT_THAT(doc.status().message(), HasSubstr("reply is not JSON")) << bad;
  }
}

TEST(DumpLenientTest, ReplacesInvalidUtf8InsteadOfThrowing) {
  nlohmann::json j = {{"tag", std::string("be\xc0\x80nch")}};
  EXPECT_THROW((void)j.dump(), nlohmann::json::type_error);
  const std::string out = DumpLenient(j);
  EXPECT_THAT(out, HasSubstr("be\xef\xbf\xbd"));
  EXPECT_TRUE(ParseUntrustedJson(out, "x").ok());
}

}  // namespace
}  // namespace altpilot::json
