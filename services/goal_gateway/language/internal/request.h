#ifndef ALTPILOT_SERVICES_GOAL_GATEWAY_LANGUAGE_INTERNAL_REQUEST_H_
#define ALTPILOT_SERVICES_GOAL_GATEWAY_LANGUAGE_INTERNAL_REQUEST_H_

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/text/internal/wordnet_lexicon.h"
#include "services/goal_gateway/language/internal/cue.h"

// A rider's request turned into the tokens the cue matcher reads.
namespace altpilot::goal_gateway::internal {

struct NormalizedText {
  std::string text;
  size_t chars = 0;  // code points of the original text
};

// nullopt when `text` is not valid UTF-8. Latin-1 letters lose their accents ("Café" -> "Cafe":
// WordNet and the map's tags are ASCII); invisible and direction-changing code points (C1
// controls, zero-width and bidi formatting, line and paragraph separators) become spaces, so no
// description carries them.
std::optional<NormalizedText> NormalizeText(std::string_view text);

// `text` with the abbreviations of AbbreviationTable (intent_table.h) spelled out; each one
// spelled out is added to `expanded` (may be null) as "written->expansion".
std::string ExpandAbbreviations(std::string_view text, std::vector<std::string>* expanded);

// Tokens of normalized text, its abbreviations spelled out first (ExpandAbbreviations;
// common/text/internal/tokenizer.h), with request framing marked (FramingTable), cut before a
// location qualifier that follows the first content word ("a cafe | near the station"), and, for
// content tokens, a spelling correction (spelling.h), WordNet base forms, ancestors and compounds.
// Tokens longer than any English word or not ASCII are not looked up. `abbreviations` (may be
// null) receives the abbreviations spelled out (ExpandAbbreviations). Thread-safe.
std::vector<RequestToken> AnalyzeRequest(std::string_view normalized, text::internal::WordNetLexicon& lexicon,
                                         std::vector<std::string>* abbreviations = nullptr);

// The content words of a phrase description: those before a preposition that follows the first
// of them ("lighthouse | on the hill", "statue | in the park").
std::vector<std::string> PhraseWords(const std::vector<RequestToken>& tokens);

// A landmark tag (map::LandmarkTagTable) the request names outright: its words as adjacent
// content tokens, each the token itself or one of its noun base forms ("the parcel lockers" ->
// "parcel locker"); the one with the most words, the first of those. `first` is its first token.
struct NamedTag {
  std::string tag;
  size_t first = 0;
  size_t words = 0;
};
std::optional<NamedTag> FindNamedTag(const std::vector<RequestToken>& tokens);

// Whether no content token comes before tokens[i].
bool OpensRequest(const std::vector<RequestToken>& tokens, size_t i);

// Whether `text` is a tag of map::LandmarkTagTable ("guest house").
bool IsKindTag(std::string_view text);

// Whether `tag` is only a key's catch-all in map::LandmarkTagTable ("shop" of shop=*), never a
// listed value's.
bool IsCatchAllTag(std::string_view tag);

// The runs of adjacent content words, in order ("pull over at the next traffic lights" ->
// {pull}, {next, traffic, lights}).
std::vector<std::vector<std::string>> ContentGroups(const std::vector<RequestToken>& tokens);

}  // namespace altpilot::goal_gateway::internal

#endif  // ALTPILOT_SERVICES_GOAL_GATEWAY_LANGUAGE_INTERNAL_REQUEST_H_
