#include "services/map/osm_tag_mapping.h"

#include <fstream>
#include <initializer_list>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace altpilot::map {
namespace {

using ::testing::Eq;
using ::testing::Optional;

std::optional<std::string> TagFor(std::initializer_list<OsmTag> tags) {
  return LandmarkTagForOsm(std::span<const OsmTag>(tags.begin(), tags.size()));
}

TEST(LandmarkTagForOsmTest, MapsTheCommonExamples) {
  EXPECT_THAT(TagFor({{"highway", "traffic_signals"}}), Optional(Eq("traffic signals")));
  EXPECT_THAT(TagFor({{"amenity", "bench"}}), Optional(Eq("bench")));
  EXPECT_THAT(TagFor({{"highway", "stop"}}), Optional(Eq("stop sign")));
  EXPECT_THAT(TagFor({{"amenity", "atm"}}), Optional(Eq("atm")));
  EXPECT_THAT(TagFor({{"highway", "street_lamp"}}), Optional(Eq("street lamp")));
  EXPECT_THAT(TagFor({{"highway", "crossing"}}), Optional(Eq("crosswalk")));
  EXPECT_THAT(TagFor({{"emergency", "fire_hydrant"}}), Optional(Eq("fire hydrant")));
  EXPECT_THAT(TagFor({{"man_made", "surveillance"}}), Optional(Eq("camera")));
  EXPECT_THAT(TagFor({{"man_made", "street_cabinet"}}), Optional(Eq("utility cabinet")));
  EXPECT_THAT(TagFor({{"tourism", "picnic_site"}}), Optional(Eq("picnic table")));
  EXPECT_THAT(TagFor({{"natural", "tree"}}), Optional(Eq("tree")));
}

TEST(LandmarkTagForOsmTest, IgnoresTagsThatAreNotAboutTheObject) {
  EXPECT_THAT(TagFor({{"name", "Hauptstraße"}, {"amenity", "bench"}, {"created_by", "JOSM"}}),
              Optional(Eq("bench")));
}

TEST(LandmarkTagForOsmTest, NodesWithoutALandmarkReturnNullopt) {
  EXPECT_EQ(TagFor({}), std::nullopt);
  EXPECT_EQ(TagFor({{"name", "Marktplatz"}}), std::nullopt);
  EXPECT_EQ(TagFor({{"created_by", "JOSM"}}), std::nullopt);
  EXPECT_EQ(TagFor({{"highway", "motorway_junction"}, {"ref", "12"}}), std::nullopt);
  EXPECT_EQ(TagFor({{"historic", "archaeological_site"}}), std::nullopt);
  EXPECT_EQ(TagFor({{"crossing", "unmarked"}}), std::nullopt);
  EXPECT_EQ(TagFor({{"amenity", "yes"}}), std::nullopt);
  EXPECT_EQ(TagFor({{"place", "village"}, {"name", "Au"}}), std::nullopt);
}

// Places riders name as destinations though OSM keeps them as road features or under keys of
// their own: a turning circle, a rest area, a spring, a pharmacy tagged healthcare=* only.
TEST(LandmarkTagForOsmTest, RoadFeaturesAndHealthcarePlacesRidersName) {
  EXPECT_THAT(TagFor({{"highway", "turning_circle"}}), Optional(Eq("turning circle")));
  EXPECT_THAT(TagFor({{"highway", "rest_area"}}), Optional(Eq("rest area")));
  EXPECT_THAT(TagFor({{"natural", "spring"}}), Optional(Eq("spring")));
  EXPECT_THAT(TagFor({{"waterway", "waterfall"}}), Optional(Eq("waterfall")));
  EXPECT_THAT(TagFor({{"healthcare", "pharmacy"}}), Optional(Eq("pharmacy")));
  EXPECT_THAT(TagFor({{"healthcare", "doctor"}, {"amenity", "clinic"}}), Optional(Eq("clinic")));
}

TEST(LandmarkTagForOsmTest, AbsentValuesNeverMatchNotEvenTheFallback) {
  EXPECT_EQ(TagFor({{"amenity", "no"}}), std::nullopt);
  EXPECT_EQ(TagFor({{"shop", "no"}}), std::nullopt);
  EXPECT_EQ(TagFor({{"shop", "vacant"}}), std::nullopt);
  EXPECT_EQ(TagFor({{"traffic_sign", "none"}}), std::nullopt);
  EXPECT_EQ(TagFor({{"traffic_sign", "No"}}), std::nullopt);
  EXPECT_THAT(TagFor({{"shop", "vacant"}, {"amenity", "bench"}}), Optional(Eq("bench")));
}

TEST(LandmarkTagForOsmTest, ShopFallsBackToShop) {
  EXPECT_THAT(TagFor({{"shop", "bakery"}}), Optional(Eq("bakery")));
  EXPECT_THAT(TagFor({{"shop", "yes"}}), Optional(Eq("shop")));
  EXPECT_THAT(TagFor({{"shop", "hearing_aids"}}), Optional(Eq("shop")));
}

TEST(LandmarkTagForOsmTest, TrafficSignalsBeatTheCrossingTheyControl) {
  EXPECT_THAT(TagFor({{"crossing", "traffic_signals"}, {"highway", "traffic_signals"}}),
              Optional(Eq("traffic signals")));
  EXPECT_THAT(TagFor({{"highway", "crossing"}, {"crossing", "zebra"}}), Optional(Eq("crosswalk")));
}

TEST(LandmarkTagForOsmTest, AmenityBeatsShopInEitherOrder) {
  EXPECT_THAT(TagFor({{"amenity", "fuel"}, {"shop", "convenience"}}), Optional(Eq("gas station")));
  EXPECT_THAT(TagFor({{"shop", "convenience"}, {"amenity", "fuel"}}), Optional(Eq("gas station")));
  EXPECT_THAT(TagFor({{"shop", "yes"}, {"amenity", "cafe"}}), Optional(Eq("cafe")));
}

TEST(LandmarkTagForOsmTest, StreetFurnitureBeatsItsUse) {
  EXPECT_THAT(TagFor({{"amenity", "shelter"}, {"highway", "bus_stop"}}), Optional(Eq("bus stop")));
  EXPECT_THAT(TagFor({{"tourism", "museum"}, {"man_made", "lighthouse"}}),
              Optional(Eq("lighthouse")));
  EXPECT_THAT(TagFor({{"tourism", "artwork"}, {"amenity", "fountain"}}), Optional(Eq("fountain")));
}

TEST(LandmarkTagForOsmTest, QualifierKeysRefineTheirParent) {
  EXPECT_THAT(TagFor({{"tourism", "information"}}), Optional(Eq("information board")));
  EXPECT_THAT(TagFor({{"tourism", "information"}, {"information", "guidepost"}}),
              Optional(Eq("signpost")));
  EXPECT_THAT(TagFor({{"tourism", "information"}, {"information", "map"}}),
              Optional(Eq("map board")));
  // An unlisted qualifier value leaves the parent's tag.
  EXPECT_THAT(TagFor({{"tourism", "information"}, {"information", "audioguide"}}),
              Optional(Eq("information board")));
  EXPECT_THAT(TagFor({{"historic", "memorial"}, {"memorial", "statue"}}), Optional(Eq("statue")));
  EXPECT_THAT(TagFor({{"tourism", "artwork"}, {"artwork_type", "mural"}}), Optional(Eq("mural")));
  EXPECT_THAT(TagFor({{"amenity", "vending_machine"}, {"vending", "parking_tickets"}}),
              Optional(Eq("parking meter")));
  EXPECT_THAT(TagFor({{"amenity", "vending_machine"}, {"vending", "drinks"}}),
              Optional(Eq("vending machine")));
  EXPECT_THAT(TagFor({{"railway", "station"}, {"station", "subway"}}),
              Optional(Eq("subway station")));
}

TEST(LandmarkTagForOsmTest, UsesTheFirstListedValueFoundInTheTable) {
  EXPECT_THAT(TagFor({{"amenity", "bench;waste_basket"}}), Optional(Eq("bench")));
  EXPECT_THAT(TagFor({{"amenity", "waste_basket; bench"}}), Optional(Eq("trash can")));
  EXPECT_THAT(TagFor({{"amenity", "unknown_thing;bench"}}), Optional(Eq("bench")));
  EXPECT_THAT(TagFor({{"shop", "vacant;bakery"}}), Optional(Eq("bakery")));
}

TEST(TrafficSignTest, WordForms) {
  EXPECT_THAT(TagFor({{"traffic_sign", "stop"}}), Optional(Eq("stop sign")));
  EXPECT_THAT(TagFor({{"traffic_sign", "give_way"}}), Optional(Eq("yield sign")));
  EXPECT_THAT(TagFor({{"traffic_sign", "city_limit"}}), Optional(Eq("city limit sign")));
  EXPECT_THAT(TagFor({{"traffic_sign", "maxspeed"}}), Optional(Eq("speed limit sign")));
}

TEST(TrafficSignTest, NationalCodes) {
  EXPECT_THAT(TagFor({{"traffic_sign", "DE:206"}}), Optional(Eq("stop sign")));
  EXPECT_THAT(TagFor({{"traffic_sign", "DE:205"}}), Optional(Eq("yield sign")));
  EXPECT_THAT(TagFor({{"traffic_sign", "DE:274"}}), Optional(Eq("speed limit sign")));
  EXPECT_THAT(TagFor({{"traffic_sign", "DE:310"}}), Optional(Eq("city limit sign")));
  EXPECT_THAT(TagFor({{"traffic_sign", "AT:52.24"}}), Optional(Eq("stop sign")));
  EXPECT_THAT(TagFor({{"traffic_sign", "AT:52.23"}}), Optional(Eq("yield sign")));
  EXPECT_THAT(TagFor({{"traffic_sign", "AT:53.17a"}}), Optional(Eq("city limit sign")));
  EXPECT_THAT(TagFor({{"traffic_sign", "US:R1-1"}}), Optional(Eq("stop sign")));
  EXPECT_THAT(TagFor({{"traffic_sign", "FR:AB4"}}), Optional(Eq("stop sign")));
}

TEST(TrafficSignTest, CodesMatchCaseInsensitively) {
  EXPECT_THAT(TagFor({{"traffic_sign", "de:206"}}), Optional(Eq("stop sign")));
  EXPECT_THAT(TagFor({{"traffic_sign", "fr:eb10[Hundsbach]"}}), Optional(Eq("city limit sign")));
}

TEST(TrafficSignTest, ParametersAndVariantsAreDroppedWhenNotListed) {
  EXPECT_THAT(TagFor({{"traffic_sign", "DE:274[50]"}}), Optional(Eq("speed limit sign")));
  EXPECT_THAT(TagFor({{"traffic_sign", "DE:274-50"}}), Optional(Eq("speed limit sign")));
  EXPECT_THAT(TagFor({{"traffic_sign", "AT:52.10a[30]"}}), Optional(Eq("speed limit sign")));
  EXPECT_THAT(TagFor({{"traffic_sign", "DE:220-20"}}), Optional(Eq("one way sign")));
  EXPECT_THAT(TagFor({{"traffic_sign", "PL:B-33[50]"}}), Optional(Eq("speed limit sign")));
  // A listed code with a dash is found as written, not cut at the dash.
  EXPECT_THAT(TagFor({{"traffic_sign", "US:R1-2"}}), Optional(Eq("yield sign")));
  // "US:R1-10" is not "US:R1-1": dropping "-10" gives "US:R1", which is not listed.
  EXPECT_THAT(TagFor({{"traffic_sign", "US:R1-10"}}), Optional(Eq("traffic sign")));
}

TEST(TrafficSignTest, ListsUseTheFirstRecognisedSign) {
  EXPECT_THAT(TagFor({{"traffic_sign", "DE:1020-30;DE:274"}}), Optional(Eq("speed limit sign")));
  EXPECT_THAT(TagFor({{"traffic_sign", "DE:206;DE:1000-30"}}), Optional(Eq("stop sign")));
  EXPECT_THAT(TagFor({{"traffic_sign", "DE:205,DE:206"}}), Optional(Eq("yield sign")));
  EXPECT_THAT(TagFor({{"traffic_sign", "city_limit;maxspeed"}}), Optional(Eq("city limit sign")));
  EXPECT_THAT(TagFor({{"traffic_sign", "DE:1040-30; DE:310"}}), Optional(Eq("city limit sign")));
}

TEST(TrafficSignTest, ItemsWithoutCountryInheritThePreviousOne) {
  EXPECT_THAT(TagFor({{"traffic_sign", "DE:1020-30,274"}}), Optional(Eq("speed limit sign")));
  EXPECT_THAT(TagFor({{"traffic_sign", "DE:1020-30,206"}}), Optional(Eq("stop sign")));
  // Without a country, a bare number is not a code.
  EXPECT_THAT(TagFor({{"traffic_sign", "206"}}), Optional(Eq("traffic sign")));
}

TEST(TrafficSignTest, SeparatorsInsideBracketsDoNotSplit) {
  EXPECT_THAT(TagFor({{"traffic_sign", "BE:F4a[a:b][7;5][7,5];DE:206"}}),
              Optional(Eq("stop sign")));
  // Split inside the brackets, "stop" would look like a sign of its own.
  EXPECT_THAT(TagFor({{"traffic_sign", "DE:1020[a;stop;b];DE:274"}}),
              Optional(Eq("speed limit sign")));
}

TEST(TrafficSignTest, UnknownSignsAreStillTrafficSigns) {
  EXPECT_THAT(TagFor({{"traffic_sign", "DE:9999"}}), Optional(Eq("traffic sign")));
  EXPECT_THAT(TagFor({{"traffic_sign", "yes"}}), Optional(Eq("traffic sign")));
  EXPECT_THAT(TagFor({{"traffic_sign", "XX:1;XX:2"}}), Optional(Eq("traffic sign")));
}

TEST(TrafficSignTest, DirectionalKeysCountAsTrafficSign) {
  EXPECT_THAT(TagFor({{"traffic_sign:forward", "DE:274[30]"}}), Optional(Eq("speed limit sign")));
  EXPECT_THAT(TagFor({{"traffic_sign:backward", "DE:310"}}), Optional(Eq("city limit sign")));
  // Within one rank a recognised sign beats an unrecognised one, whichever comes first.
  EXPECT_THAT(TagFor({{"traffic_sign", "DE:1020"}, {"traffic_sign:forward", "DE:206"}}),
              Optional(Eq("stop sign")));
}

TEST(TrafficSignTest, RoadFurnitureOnTheSameNodeWins) {
  EXPECT_THAT(TagFor({{"traffic_sign", "DE:350"}, {"highway", "crossing"}}),
              Optional(Eq("crosswalk")));
  EXPECT_THAT(TagFor({{"traffic_sign", "DE:274"}, {"highway", "speed_camera"}}),
              Optional(Eq("speed camera")));
}

TEST(HiddenFromRoadTest, IndoorAndUndergroundObjectsAreNotLandmarks) {
  EXPECT_EQ(TagFor({{"amenity", "atm"}, {"indoor", "yes"}}), std::nullopt);
  EXPECT_EQ(TagFor({{"amenity", "toilets"}, {"level", "-1"}}), std::nullopt);
  EXPECT_EQ(TagFor({{"shop", "bakery"}, {"level", "-2;-1"}}), std::nullopt);
  EXPECT_EQ(TagFor({{"man_made", "street_cabinet"}, {"location", "underground"}}), std::nullopt);
  EXPECT_EQ(TagFor({{"historic", "memorial"}, {"memorial", "stolperstein"}}), std::nullopt);
}

TEST(HiddenFromRoadTest, GroundLevelAndOutdoorObjectsStay) {
  EXPECT_THAT(TagFor({{"amenity", "atm"}, {"indoor", "no"}}), Optional(Eq("atm")));
  EXPECT_THAT(TagFor({{"amenity", "atm"}, {"level", "0"}}), Optional(Eq("atm")));
  EXPECT_THAT(TagFor({{"railway", "subway_entrance"}, {"level", "-1;0"}}),
              Optional(Eq("subway entrance")));
  EXPECT_THAT(TagFor({{"man_made", "surveillance"}, {"location", "wall"}}), Optional(Eq("camera")));
}

// ---- The whole table ----

constexpr size_t kMaxTagChars = 64;
constexpr int kMaxTagWords = 3;

// Plain ASCII tests: <cctype> would follow the C locale and take an int.
bool IsLowerAsciiLetter(char c) { return c >= 'a' && c <= 'z'; }
bool IsAsciiDigit(char c) { return c >= '0' && c <= '9'; }
bool IsPrintableAscii(char c) { return c > ' ' && c <= '~'; }

std::vector<std::string_view> SplitWords(std::string_view text) {
  std::vector<std::string_view> words;
  size_t start = 0;
  while (true) {
    const size_t space = text.find(' ', start);
    words.push_back(text.substr(start, space == std::string_view::npos ? space : space - start));
    if (space == std::string_view::npos) return words;
    start = space + 1;
  }
}

bool IsValidTag(std::string_view tag, std::string* why) {
  if (tag.empty() || tag.size() > kMaxTagChars) {
    *why = "length must be 1-64";
    return false;
  }
  for (const char c : tag) {
    if (!IsLowerAsciiLetter(c) && !IsAsciiDigit(c) && c != ' ' && c != '-') {
      *why = std::string("character '") + c + "' is not a lowercase letter, digit, '-' or ' '";
      return false;
    }
  }
  const std::vector<std::string_view> words = SplitWords(tag);
  if (words.size() > kMaxTagWords) {
    *why = "more than 3 words";
    return false;
  }
  for (std::string_view word : words) {
    if (word.empty()) {
      *why = "empty word (leading, trailing or double space)";
      return false;
    }
  }
  return true;
}

std::string ToLowerAscii(std::string_view s) {
  std::string lower(s);
  for (char& c : lower) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return lower;
}

TEST(LandmarkTagTableTest, EveryTagIsOneToThreeLowercaseWords) {
  ASSERT_FALSE(LandmarkTagTable().empty());
  for (const TagMappingEntry& entry : LandmarkTagTable()) {
    std::string why;
    EXPECT_TRUE(IsValidTag(entry.tag, &why))
        << entry.key << "=" << entry.value << " -> \"" << entry.tag << "\": " << why;
  }
}

TEST(LandmarkTagTableTest, KeysAndValuesAreSingleOsmTokens) {
  for (const TagMappingEntry& entry : LandmarkTagTable()) {
    EXPECT_FALSE(entry.key.empty());
    EXPECT_FALSE(entry.value.empty()) << entry.key;
    for (const std::string_view token : {entry.key, entry.value}) {
      for (const char c : token) {
        EXPECT_TRUE(IsPrintableAscii(c) && c != ';' && c != ',' && c != '[' && c != ']')
            << entry.key << "=" << entry.value;
      }
    }
  }
}

TEST(LandmarkTagTableTest, NoDuplicateKeyValuePairs) {
  std::set<std::pair<std::string, std::string>> seen;
  for (const TagMappingEntry& entry : LandmarkTagTable()) {
    const bool inserted = seen.emplace(std::string(entry.key), ToLowerAscii(entry.value)).second;
    EXPECT_TRUE(inserted) << "duplicate " << entry.key << "=" << entry.value;
  }
}

TEST(LandmarkTagTableTest, EachKeyIsOneContiguousGroup) {
  std::set<std::string_view> closed;
  std::string_view current;
  for (const TagMappingEntry& entry : LandmarkTagTable()) {
    if (entry.key == current) continue;
    EXPECT_FALSE(closed.contains(entry.key)) << entry.key << " appears in two groups";
    if (!current.empty()) closed.insert(current);
    current = entry.key;
  }
}

TEST(LandmarkTagTableTest, EveryRowIsReachableOnItsOwn) {
  for (const TagMappingEntry& entry : LandmarkTagTable()) {
    const std::string_view value = entry.value == "*" ? "unlisted_value" : entry.value;
    EXPECT_THAT(TagFor({{entry.key, value}}), Optional(Eq(std::string(entry.tag))))
        << entry.key << "=" << entry.value;
  }
}

TEST(LandmarkTagTableTest, HigherGroupsBeatLowerGroups) {
  // The first row of each group stands for its key.
  std::vector<TagMappingEntry> heads;
  for (const TagMappingEntry& entry : LandmarkTagTable()) {
    if (heads.empty() || heads.back().key != entry.key) heads.push_back(entry);
  }
  ASSERT_GT(heads.size(), 10u);
  for (size_t high = 0; high < heads.size(); ++high) {
    for (size_t low = high + 1; low < heads.size(); ++low) {
      const std::string expected(heads[high].tag);
      EXPECT_THAT(
          TagFor({{heads[low].key, heads[low].value}, {heads[high].key, heads[high].value}}),
          Optional(Eq(expected)))
          << heads[high].key << " should beat " << heads[low].key;
    }
  }
}

}  // namespace
// docs/landmark_tags.md lists the table's rows in the table's order (its "| `value` | tag |" lines).
TEST(LandmarkTagTableTest, TheDocumentListsEveryRowInOrder) {
  std::ifstream in(std::string(ALTPILOT_SOURCE_DIR) + "/docs/landmark_tags.md");
  ASSERT_TRUE(in) << "docs/landmark_tags.md is missing";
  std::vector<std::string> documented;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("| `", 0) == 0) documented.push_back(line);
  }
  std::vector<std::string> rows;
  for (const TagMappingEntry& e : LandmarkTagTable()) {
    rows.push_back("| `" + std::string(e.value) + "` | " + std::string(e.tag) + " |");
  }
  EXPECT_EQ(documented, rows);
}

}  // namespace altpilot::map
