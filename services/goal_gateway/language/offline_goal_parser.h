#ifndef ALTPILOT_SERVICES_GOAL_GATEWAY_LANGUAGE_OFFLINE_GOAL_PARSER_H_
#define ALTPILOT_SERVICES_GOAL_GATEWAY_LANGUAGE_OFFLINE_GOAL_PARSER_H_

// The goal gateway's built-in parser: a rider's sentence ("I need to take out some cash") -> the
// short place description an LLM would pass to goal(description) ("atm"), without a network.
//
// Method. The request is normalized (accents folded, "Café" -> cafe), tokenized and lowercased
// (common/text/internal/tokenizer.h). Request framing ("take me to", "where can I", "please";
// internal/intent_table.cc) is marked, and a location qualifier after the first content word is
// cut off ("a cafe | near the station"). Each content token gets its WordNet base forms in every
// part of speech ("starving" -> starve), its noun base forms, and the hypernyms of its first noun
// sense (text::internal::WordNetLexicon). The intent table maps cues to a place, by need: lemmas
// and short phrases ("cash", "work out"), co-occurrences ("borrow + book"), verb readings
// ("park:v": "to park", not "a park"), WordNet synonyms ("famished" for hungry) and concepts
// ("@dish#2": pizza, sushi). Of the cues that match, the most specific wins
// (internal::MoreSpecific: more words, then a phrase over scattered words, then a verb reading,
// then a written word over a synonym over a concept, then the less polysemous word or deeper
// concept, then the earlier one). A single-word cue inside a compound noun does not count ("fire
// hydrant" is not about fire). When no cue matches, the description is the request's own content
// words.
//
// The intent descriptions are tag texts of the map (services/map/internal/osm_tag_table.cc), so
// LandmarkCatalog::Search finds their landmarks by the tag itself.

#include <cstddef>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"

namespace altpilot::text::internal {
class WordNetLexicon;
}  // namespace altpilot::text::internal

namespace altpilot::goal_gateway {

namespace internal {
struct Cue;
}  // namespace internal

struct ParsedGoal {
  std::string description;  // 1-64 bytes of printable UTF-8, what to look for ("atm", "fountain")
  // Why: "intent:<need>" when an intent cue matched ("intent:cash"), "phrase" when the
  // description is the request's own content words.
  std::string rule;
  // What to look for when the description finds nothing, in order. For a "phrase": the
  // request's other word groups ("pull over at the next traffic lights": "pull" first, then "next
  // traffic lights", "traffic lights", "lights"). For an intent: the kinds that stand in for its
  // own (a doctors office: clinic, hospital, pharmacy).
  std::vector<std::string> alternatives;
  // The description is a kind of place the request names outright (a tag of the landmark
  // vocabulary, not a key's catch-all such as "shop"): only that kind, or one meaning nearly the
  // same, answers it, never whatever scores just above the match threshold; `alternatives` then
  // start with the kinds that meet the same need (a guest house: hotel, motel, hostel).
  bool names_kind = false;
};

struct OfflineParserOptions {
  // Longer requests (Unicode code points) are refused. >= 1.
  size_t max_text_chars = 500;
  // A "phrase" description keeps at most this many content words, the last ones (English puts
  // the head noun last: "big stone fountain"). >= 1.
  size_t max_phrase_words = 4;
  // Cues marked '~pos' also match their WordNet synonyms (internal/intent_table.h).
  bool expand_synonyms = true;
};

class OfflineGoalParser {
 public:
  // INVALID_ARGUMENT for invalid options, FAILED_PRECONDITION when the WordNet database cannot be
  // opened, INTERNAL when the intent table is malformed.
  static absl::StatusOr<std::unique_ptr<OfflineGoalParser>> Create(
      const OfflineParserOptions& options = {});
  ~OfflineGoalParser();

  // INVALID_ARGUMENT, with a message a rider can act on, for text that is empty or blank, longer
  // than max_text_chars, not UTF-8, or without a content word ("take me there"). Thread-safe.
  absl::StatusOr<ParsedGoal> Parse(std::string_view text) const;

 private:
  OfflineGoalParser(const OfflineParserOptions& options, text::internal::WordNetLexicon* lexicon,
                    std::vector<internal::Cue> cues);

  const OfflineParserOptions options_;
  text::internal::WordNetLexicon* const lexicon_;  // process-wide, thread-safe, never destroyed
  const std::vector<internal::Cue> cues_;          // compiled IntentTable(), immutable
};

}  // namespace altpilot::goal_gateway

#endif  // ALTPILOT_SERVICES_GOAL_GATEWAY_LANGUAGE_OFFLINE_GOAL_PARSER_H_
