#include "services/map/geojson.h"

#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace altpilot::map {
namespace {

TEST(GeoJson, RoundTrip) {
  Landmark a;
  a.id = "lm_1";
  a.tag = "bench";
  a.position = {48.2, 16.37};
  a.source = LandmarkSource::kOsm;
  a.osm_ref = "node/5";
  Landmark b;
  b.tag = "stop sign";
  b.position = {-33.9, 151.2};
  const std::string text = LandmarksToGeoJson({a, b});
  auto back = LandmarksFromGeoJson(text, LandmarkSource::kUser);
  ASSERT_TRUE(back.ok()) << back.status();
  ASSERT_EQ(back->size(), 2u);
  EXPECT_EQ((*back)[0].id, "lm_1");
  EXPECT_EQ((*back)[0].osm_ref, "node/5");
  EXPECT_EQ((*back)[0].source, LandmarkSource::kOsm);
  EXPECT_DOUBLE_EQ((*back)[0].position.lon, 16.37);  // [lon, lat] order
  EXPECT_EQ((*back)[1].tag, "stop sign");
  EXPECT_EQ((*back)[1].source, LandmarkSource::kUser);
}

TEST(GeoJson, ErrorsNameTheFeature) {
  EXPECT_FALSE(LandmarksFromGeoJson("not json", LandmarkSource::kUser).ok());
  EXPECT_FALSE(LandmarksFromGeoJson("[]", LandmarkSource::kUser).ok());
  auto s = LandmarksFromGeoJson(
      R"({"type":"FeatureCollection","features":[
          {"type":"Feature","geometry":{"type":"Point","coordinates":[16.3,48.2]},"properties":{"tag":"bench"}},
          {"type":"Feature","geometry":{"type":"LineString","coordinates":[[0,0],[1,1]]},"properties":{"tag":"x"}}]})",
      LandmarkSource::kUser);
  EXPECT_EQ(s.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(s.status().message().find("feature 1"), std::string::npos) << s.status();
  auto bad_coord = LandmarksFromGeoJson(
      R"({"type":"Feature","geometry":{"type":"Point","coordinates":[200,48.2]},"properties":{"tag":"bench"}})",
      LandmarkSource::kUser);
  EXPECT_FALSE(bad_coord.ok());
  auto no_tag = LandmarksFromGeoJson(
      R"({"type":"Feature","geometry":{"type":"Point","coordinates":[16,48.2]},"properties":{}})", LandmarkSource::kUser);
  EXPECT_FALSE(no_tag.ok());
}

// Every member of the wrong JSON type is an error naming the feature, never an exception (a
// 97-byte document whose geometry.type was a number aborted the map service).
TEST(GeoJson, MembersOfTheWrongTypeAreErrorsNotExceptions) {
  const std::string point = R"("geometry":{"type":"Point","coordinates":[16.3,48.2]})";
  const std::vector<std::string> bad = {
      R"({"type":"Feature","geometry":{"type":7,"coordinates":[0,0]},"properties":{"tag":"a"}})",
      R"({"type":"Feature","geometry":{"type":null},"properties":{"tag":"a"}})",
      R"({"type":"Feature","geometry":[1],"properties":{"tag":"a"}})",
      R"({"type":"Feature","geometry":{"type":"Point","coordinates":{"0":1}},"properties":{"tag":"a"}})",
      R"({"type":"Feature",)" + point + R"(,"properties":{"tag":["bench"]}})",
      R"({"type":"Feature",)" + point + R"(,"properties":{"tag":"a","source":5}})",
      R"({"type":"Feature",)" + point + R"(,"properties":{"tag":"a"},"id":{"x":1}})",
      R"({"type":"Feature",)" + point + R"(,"properties":"tag"})",
      R"({"type":["FeatureCollection"]})",
      R"({"type":"FeatureCollection","features":{"0":{}}})",
  };
  for (const std::string& text : bad) {
    absl::StatusOr<std::vector<Landmark>> parsed = LandmarksFromGeoJson(text, LandmarkSource::kUser);
    EXPECT_EQ(parsed.status().code(), absl::StatusCode::kInvalidArgument) << text;
  }
  EXPECT_THAT(std::string(LandmarksFromGeoJson(bad[0], LandmarkSource::kUser).status().message()),
              ::testing::HasSubstr("feature 0: geometry must be a Point"));
}

// 80,000 levels of arrays in the features list: refused before any tree is copied.
TEST(GeoJson, ADeeplyNestedDocumentIsRefusedWithoutOverflowingTheStack) {
  const std::string deep = R"({"type":"FeatureCollection","features":[)" + std::string(80000, '[') +
                           std::string(80000, ']') + "]}";
  absl::StatusOr<std::vector<Landmark>> parsed = LandmarksFromGeoJson(deep, LandmarkSource::kUser);
  EXPECT_EQ(parsed.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(parsed.status().message()), ::testing::HasSubstr("nested more than"));
}

// A NUL in an id would be stored and read back cut short; UTF-8 a validator that only checks
// byte patterns lets through (overlong NUL, a surrogate, past U+10FFFF) breaks protobuf and JSON
// readers of the store.
TEST(GeoJson, IdsWithNulAndTagsOfMalformedUtf8AreRefused) {
  const auto feature = [](const std::string& id_json, const std::string& tag_json) {
    return R"({"type":"Feature","geometry":{"type":"Point","coordinates":[16.3,48.2]},"properties":{"tag":)" +
           tag_json + "}" + (id_json.empty() ? "" : R"(,"id":)" + id_json) + "}";
  };
  ASSERT_TRUE(LandmarksFromGeoJson(feature(R"("lm-1")", R"("bench")"), LandmarkSource::kUser).ok());
  EXPECT_FALSE(LandmarksFromGeoJson(feature(R"("lm\u0000one")", R"("bench")"), LandmarkSource::kUser).ok());
  EXPECT_FALSE(LandmarksFromGeoJson(feature(R"("lm\u0007")", R"("bench")"), LandmarkSource::kUser).ok());
  // JSON text must be UTF-8: raw malformed bytes are refused by the parser, escaped surrogates
  // that do not pair are refused too.
  for (const std::string& tag : {std::string("\"be\xc0\x80nch\""), std::string("\"\xed\xa0\x80\""),
                                std::string("\"\xf4\x90\x80\x80\""), std::string(R"("\ud800")")}) {
    EXPECT_FALSE(LandmarksFromGeoJson(feature("", tag), LandmarkSource::kUser).ok()) << tag;
  }
}

TEST(Landmark, TagsAndIdsMustBeWellFormedPrintableUtf8) {
  Landmark lm;
  lm.position = {48.2, 16.37};
  for (const std::string& tag : {std::string("caf\xc3\xa9"), std::string("\xe2\x80\x9c" "bench" "\xe2\x80\x9d")}) {
    lm.tag = tag;
    EXPECT_TRUE(ValidateLandmark(lm).ok()) << tag;
  }
  for (const std::string& tag : {std::string("be\xc0\x80nch"), std::string("\xed\xa0\x80"),
                                std::string("\xf4\x90\x80\x80"), std::string("\xe0\x80\xaf"),
                                std::string("a\xc2\x85" "b")}) {
    lm.tag = tag;
    EXPECT_EQ(ValidateLandmark(lm).code(), absl::StatusCode::kInvalidArgument) << testing::PrintToString(tag);
  }
  lm.tag = "bench";
  lm.id = std::string("lm\0one", 6);
  EXPECT_EQ(ValidateLandmark(lm).code(), absl::StatusCode::kInvalidArgument);
  lm.id = "lm-\xc3\xa9";
  EXPECT_TRUE(ValidateLandmark(lm).ok());
}

// An export of a store written before tags were checked strictly still answers.
TEST(GeoJson, ExportOfAnInvalidUtf8TagDoesNotThrow) {
  Landmark lm;
  lm.tag = std::string("be\xc0\x80nch");
  lm.position = {48.2, 16.37};
  std::string text;
  ASSERT_NO_THROW(text = LandmarksToGeoJson({lm}));
  EXPECT_THAT(text, ::testing::HasSubstr("be\xef\xbf\xbd"));
}

}  // namespace
}  // namespace altpilot::map
