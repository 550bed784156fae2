#include "services/goal_gateway/language/offline_goal_parser.h"

#include <algorithm>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "absl/status/status.h"
#include "services/goal_gateway/language/internal/request.h"
#include "services/goal_gateway/language/internal/spelling.h"

namespace altpilot::goal_gateway {
namespace {

class OfflineGoalParserTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto p = OfflineGoalParser::Create();
    ASSERT_TRUE(p.ok()) << p.status();
    parser_ = std::move(*p).release();
  }
  static void TearDownTestSuite() { delete parser_; }

  static ParsedGoal Parse(const std::string& text) {
    auto g = parser_->Parse(text);
    EXPECT_TRUE(g.ok()) << text << ": " << g.status();
    return g.ok() ? *g : ParsedGoal{};
  }
  static std::string Description(const std::string& text) { return Parse(text).description; }
  static absl::StatusCode Code(const std::string& text) { return parser_->Parse(text).status().code(); }

  static OfflineGoalParser* parser_;
};

OfflineGoalParser* OfflineGoalParserTest::parser_ = nullptr;

bool IsValidUtf8WithoutControls(const std::string& s) {
  for (size_t i = 0; i < s.size();) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c < 0x20 || c == 0x7F) return false;
    const size_t len = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
    if (len == 0 || i + len > s.size()) return false;
    for (size_t k = 1; k < len; ++k) {
      if ((static_cast<unsigned char>(s[i + k]) >> 6) != 0x2) return false;
    }
    i += len;
  }
  return true;
}

TEST(OfflineGoalParserOptions, InvalidOptionsAreRefused) {
  OfflineParserOptions o;
  o.max_text_chars = 0;
  EXPECT_EQ(OfflineGoalParser::Create(o).status().code(), absl::StatusCode::kInvalidArgument);
  o = {};
  o.max_phrase_words = 0;
  EXPECT_EQ(OfflineGoalParser::Create(o).status().code(), absl::StatusCode::kInvalidArgument);
}

TEST_F(OfflineGoalParserTest, FramingIsStrippedFromPhrases) {
  EXPECT_EQ(Parse("take me to the fountain").description, "fountain");
  EXPECT_EQ(Parse("take me to the fountain").rule, "phrase");
  EXPECT_EQ(Description("Please drive me to the nearest statue!"), "statue");
  EXPECT_EQ(Description("Where is the closest fountain?"), "fountain");
  EXPECT_EQ(Description("can you find me a lighthouse please"), "lighthouse");
  EXPECT_EQ(Description("I would like to visit the old town hall"), "old town hall");
  EXPECT_EQ(Description("navigate to the lighthouse on the hill"), "lighthouse");
  EXPECT_EQ(Description("a statue near the river"), "statue");
}

TEST_F(OfflineGoalParserTest, IntentsNameThePlaceAndTheNeed) {
  const ParsedGoal cash = Parse("I need to take out some cash");
  EXPECT_EQ(cash.description, "atm");
  EXPECT_EQ(cash.rule, "intent:cash");
  EXPECT_EQ(Description("take me somewhere I can sit"), "bench");
  EXPECT_EQ(Description("my car needs fuel"), "gas station");
  EXPECT_EQ(Description("I need a place to sleep tonight"), "hotel");
  EXPECT_EQ(Description("I have a toothache"), "dentist");
  EXPECT_EQ(Description("I want to work out"), "gym");
}

TEST_F(OfflineGoalParserTest, InflectionsAndSynonymsComeFromWordNet) {
  EXPECT_EQ(Description("I'm starving"), "restaurant");       // starve
  EXPECT_EQ(Description("I'm getting hungrier"), "restaurant");  // adj.exc: hungrier -> hungry
  EXPECT_EQ(Description("I'm famished"), "restaurant");       // similar to hungry
  EXPECT_EQ(Description("I could go for some sushi"), "restaurant");  // sushi is a @dish#2
  EXPECT_EQ(Description("my teeth hurt"), "dentist");         // teeth -> tooth
}

TEST_F(OfflineGoalParserTest, SynonymExpansionCanBeTurnedOff) {
  OfflineParserOptions o;
  o.expand_synonyms = false;
  auto p = OfflineGoalParser::Create(o);
  ASSERT_TRUE(p.ok()) << p.status();
  auto g = (*p)->Parse("I'm famished");
  ASSERT_TRUE(g.ok());
  EXPECT_EQ(g->rule, "phrase");
  EXPECT_EQ(g->description, "famished");
}

TEST_F(OfflineGoalParserTest, ParkTheNounIsAParkParkTheVerbIsParking) {
  EXPECT_EQ(Description("take me to the park"), "park");
  EXPECT_EQ(Description("a park"), "park");
  EXPECT_EQ(Description("take me to park"), "park");  // a destination, not an infinitive
  EXPECT_EQ(Description("park"), "park");
  EXPECT_EQ(Description("find me a place to park"), "parking lot");
  EXPECT_EQ(Description("where can I park"), "parking lot");
  EXPECT_EQ(Description("I need to park my car"), "parking lot");
  EXPECT_EQ(Description("is there parking nearby"), "parking lot");
}

TEST_F(OfflineGoalParserTest, BorrowingABookIsALibraryBuyingOneABookstore) {
  EXPECT_EQ(Description("I want to borrow a book"), "library");
  EXPECT_EQ(Description("I'd like to return some books"), "library");
  EXPECT_EQ(Description("I want to buy a book"), "bookstore");
}

TEST_F(OfflineGoalParserTest, TheMostSpecificCueWins) {
  EXPECT_EQ(Description("my dog is sick"), "veterinary clinic");  // dog + sick over sick
  EXPECT_EQ(Description("I feel sick"), "doctors office");
  EXPECT_EQ(Description("I need to wash my clothes"), "laundromat");  // wash + clothes over clothes
  EXPECT_EQ(Description("I need to wash my car"), "car wash");
  EXPECT_EQ(Description("where can I exchange money"), "currency exchange");  // over money
  EXPECT_EQ(Description("I need a drink of water"), "drinking fountain");      // over drink
  EXPECT_EQ(Description("I need to buy dog food"), "pet store");  // a phrase over buy + food
  EXPECT_EQ(Description("I'd like a glass of wine"), "bar");       // @alcohol under @beverage
}

TEST_F(OfflineGoalParserTest, CueWordsInsideCompoundsDoNotCount) {
  EXPECT_EQ(Parse("take me to the fire hydrant").rule, "phrase");
  EXPECT_EQ(Description("take me to the fire hydrant"), "fire hydrant");
  EXPECT_EQ(Description("there is a fire"), "fire station");
  EXPECT_EQ(Description("take me to a coffee shop"), "coffee shop");
  EXPECT_EQ(Description("I'm tired"), "hotel");
  EXPECT_EQ(Description("my tires are flat"), "auto repair shop");  // tire:n, not tired
}

TEST_F(OfflineGoalParserTest, BadRequestsAreInvalidArguments) {
  EXPECT_EQ(Code(""), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(Code("   \t\n"), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(Code("take me there"), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(Code("please"), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(Code("?!?"), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(Code("\xff\xfe bench"), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(Code(std::string(501, 'a')), absl::StatusCode::kInvalidArgument);
  const auto empty = parser_->Parse("  ");
  EXPECT_NE(empty.status().message().find("empty"), std::string_view::npos);
  const auto vague = parser_->Parse("take me there");
  EXPECT_NE(vague.status().message().find("names no place"), std::string_view::npos);
  const auto long_text = parser_->Parse(std::string(600, 'x'));
  EXPECT_NE(long_text.status().message().find("600 characters"), std::string_view::npos);
}

TEST_F(OfflineGoalParserTest, UnicodeAndHugeInputAreSafe) {
  EXPECT_EQ(Description("take me to the Café"), "cafe");
  EXPECT_EQ(Description("\xe2\x80\xae" "atm"), "atm");  // a bidi override becomes a space
  // 500 two-byte characters are 500 characters, not 1000.
  std::string accents;
  for (int i = 0; i < 500; ++i) accents += "\xc3\xa9";
  EXPECT_TRUE(parser_->Parse(accents).ok());
  std::vector<std::string> inputs = {
      "\xe6\x88\x91\xe6\x83\xb3\xe5\x8e\xbb\xe5\x85\xac\xe5\x9b\xad",  // Chinese
      "\xe2\x98\x95",                                                  // hot beverage emoji
      "take me to \xf0\x9f\x8d\x95",                                   // pizza emoji
      std::string(500, 'a'),
      "a " + std::string(300, 'b') + " c",
      std::string(250, ' ') + "bench",
      "I \xc2\x85need\xc2\x9b cash",  // C1 controls
  };
  std::string many_cues;  // every co-occurrence cue matches at many places
  while (many_cues.size() < 480) many_cues += "dog sick food cat ill ";
  inputs.push_back(many_cues);
  for (const std::string& in : inputs) {
    auto g = parser_->Parse(in);
    ASSERT_TRUE(g.ok()) << g.status();
    EXPECT_GE(g->description.size(), 1u);
    EXPECT_LE(g->description.size(), 64u);
    EXPECT_TRUE(IsValidUtf8WithoutControls(g->description)) << g->description;
  }
}

TEST_F(OfflineGoalParserTest, PhrasesKeepTheLastWordsWithinTheLimit) {
  const ParsedGoal g = Parse("the big old red stone wooden fountain");
  EXPECT_EQ(g.description, "red stone wooden fountain");  // max_phrase_words = 4
}

TEST_F(OfflineGoalParserTest, ConcurrentParsesAgree) {
  const std::vector<std::string> requests = {"I'm hungry", "where can I park", "I was robbed",
                                             "take me to the fountain", "my cat is ill"};
  std::vector<std::string> expected;
  for (const auto& r : requests) expected.push_back(Description(r));
  std::vector<std::thread> threads;
  std::vector<int> mismatches(4, 0);
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (int round = 0; round < 50; ++round) {
        for (size_t i = 0; i < requests.size(); ++i) {
          auto g = parser_->Parse(requests[i]);
          if (!g.ok() || g->description != expected[i]) ++mismatches[t];
        }
      }
    });
  }
  for (auto& th : threads) th.join();
  for (int m : mismatches) EXPECT_EQ(m, 0);
}

// Misspelled place words are corrected toward the words of the landmark tags and the cues, and
// the rule says so; a word WordNet knows, or one two vocabulary words are equally near, is not.
TEST_F(OfflineGoalParserTest, MisspelledPlaceWordsAreCorrected) {
  EXPECT_EQ(Description("pharmcy near me"), "pharmacy");
  EXPECT_EQ(Description("musuem"), "museum");
  EXPECT_EQ(Description("restaraunt"), "restaurant");
  const ParsedGoal g = Parse("nearest hospitol");
  EXPECT_EQ(g.description, "hospital");
  EXPECT_NE(g.rule.find("spelling hospitol->hospital"), std::string::npos) << g.rule;
  EXPECT_EQ(Parse("bakery").rule.find("spelling"), std::string::npos);
  auto* lexicon = *text::internal::WordNetLexicon::Get();
  EXPECT_EQ(internal::CorrectSpelling("toilette", *lexicon), std::nullopt);  // a WordNet word
  EXPECT_EQ(internal::CorrectSpelling("zzzzzzzz", *lexicon), std::nullopt);
  EXPECT_EQ(internal::CorrectSpelling("atm", *lexicon), std::nullopt);  // too short to guess
  EXPECT_EQ(internal::EditDistance("musuem", "museum", 2), 1);  // a swap of neighbours
  EXPECT_EQ(internal::EditDistance("bakry", "bakery", 2), 1);
  EXPECT_EQ(internal::EditDistance("kitten", "sitting", 1), 2);  // stops past the limit
  EXPECT_EQ(internal::EditDistance("", "abc", 5), 3);
}

// A kind of place named outright in two or more words wins over a need read from the request;
// a one-word name does not (it may be the need's own word, or a verb).
TEST_F(OfflineGoalParserTest, AKindNamedInSeveralWordsWinsOverANeed) {
  const ParsedGoal g = Parse("the parcel lockers");
  EXPECT_EQ(g.description, "parcel locker");
  EXPECT_EQ(g.rule.rfind("named:parcel locker (over intent:", 0), 0u) << g.rule;
  EXPECT_EQ(Parse("find me a place to park").rule.rfind("intent:", 0), 0u);
}

// A phrase description comes with the request's other word groups and their heads, for the
// resolver to try when the description matches nothing.
TEST_F(OfflineGoalParserTest, PhraseDescriptionsCarryTheOtherWordGroups) {
  const ParsedGoal g = Parse("pull over at the next traffic lights");
  EXPECT_EQ(g.rule, "phrase");
  EXPECT_NE(std::find(g.alternatives.begin(), g.alternatives.end(), "traffic lights"), g.alternatives.end())
      << testing::PrintToString(g.alternatives);
  EXPECT_EQ(std::find(g.alternatives.begin(), g.alternatives.end(), g.description), g.alternatives.end());
}

}  // namespace
}  // namespace altpilot::goal_gateway

namespace altpilot::goal_gateway {
namespace {

// Abbreviations are spelled out as the kind of place they are, and the rule says so; "ER" only as
// written ("er" is a filler), "A&E" and "B&B" in any case although the tokenizer splits at "&".
TEST_F(OfflineGoalParserTest, AbbreviationsAreSpelledOutAsTheirKind) {
  const ParsedGoal bnb = Parse("a b&b for tonight");
  EXPECT_EQ(bnb.description, "guest house");
  EXPECT_NE(bnb.rule.find("abbreviation b&b->guest house"), std::string::npos) << bnb.rule;
  EXPECT_EQ(Parse("take me to A&E").description, "hospital");
  EXPECT_EQ(Parse("ER").description, "hospital");
  EXPECT_NE(Parse("er, a bakery").description, "hospital");
  EXPECT_EQ(Parse("the nearest WC").description, "public toilet");
  EXPECT_EQ(internal::ExpandAbbreviations("P.O. please, then B&B.", nullptr), "post office. please, then guest house.");
}

// A word WordNet knows is read as a misspelling only after the words as written matched nothing,
// as an alternative, and only when the correction keeps its first letters.
TEST_F(OfflineGoalParserTest, AKnownWordIsRespelledOnlyAsALastAlternative) {
  const ParsedGoal g = Parse("toilette pls");
  EXPECT_EQ(g.description, "toilette");
  EXPECT_NE(std::find(g.alternatives.begin(), g.alternatives.end(), "toilet"), g.alternatives.end());
  EXPECT_EQ(internal::CorrectKnownWord("toilette"), "toilet");
  EXPECT_EQ(internal::CorrectKnownWord("packet"), std::nullopt);  // not "jacket"
  EXPECT_EQ(internal::CorrectKnownWord("toilet"), std::nullopt);   // a vocabulary word itself
}

// A one-word name that opens the request as a noun wins over a need read later in it; a key's
// catch-all ("shop") does not, nor a name that follows the need's cue.
TEST_F(OfflineGoalParserTest, AnOpeningNameWinsOverALaterNeed) {
  const ParsedGoal spring = Parse("a spring where I can fill up water");
  EXPECT_EQ(spring.description, "spring");
  EXPECT_NE(spring.rule.find("named:spring (over intent:fuel)"), std::string::npos) << spring.rule;
  EXPECT_EQ(Parse("a shop that sells medicine").description, "pharmacy");
  EXPECT_EQ(Parse("I need medicine from the pharmacy").description, "pharmacy");
  EXPECT_EQ(Parse("I'm starving, any restaurant").description, "restaurant");
}

// A piece of art is an artwork (OSM's tourism=artwork, with its statues and murals standing in),
// not the museum that "art" alone reads as.
TEST_F(OfflineGoalParserTest, APieceOfArtIsAnArtworkNotAMuseum) {
  const ParsedGoal art = Parse("a piece of art");
  EXPECT_EQ(art.description, "artwork");
  EXPECT_NE(std::find(art.alternatives.begin(), art.alternatives.end(), "statue"), art.alternatives.end());
  EXPECT_EQ(Parse("I love art, a museum please").description, "museum");
}

// "the barbecue area", "a picnic spot": the first word of exactly one tag, then a word for a
// place in general, names that tag.
TEST_F(OfflineGoalParserTest, AFirstWordAndAPlaceNounNameTheTag) {
  EXPECT_EQ(Parse("the barbecue area").description, "barbecue grill");
  EXPECT_EQ(Parse("a nice picnic spot").description, "picnic table");
}

}  // namespace
}  // namespace altpilot::goal_gateway
