#ifndef ALTPILOT_SERVICES_GOAL_GATEWAY_LANGUAGE_INTERNAL_SPELLING_H_
#define ALTPILOT_SERVICES_GOAL_GATEWAY_LANGUAGE_INTERNAL_SPELLING_H_

#include <optional>
#include <string>
#include <string_view>

#include "common/text/internal/wordnet_lexicon.h"

namespace altpilot::goal_gateway::internal {

// A misspelled place word corrected ("pharmcy" -> "pharmacy", "musuem" -> "museum"). The
// vocabulary is the words a request can usefully name: those of the landmark tags
// (map::LandmarkTagTable) and of the intent cues (IntentTable). A word is corrected only when
// WordNet knows it in no part of speech, it has at least 4 letters, and exactly one vocabulary
// word lies nearest to it within the allowed edit distance (optimal string alignment: an insert,
// a deletion, a substitution or a swap of neighbours each count 1; 1 edit up to 6 letters, 2
// from 7). nullopt when the word is known, or when no correction is unambiguous. Thread-safe.
std::optional<std::string> CorrectSpelling(std::string_view word, text::internal::WordNetLexicon& lexicon);

// The same correction for a word WordNet does know ("toilette", a word of its own, for
// "toilet"), to be tried only after the word as written matched nothing. Among equally near
// vocabulary words, one that begins every other ("toilet" of "toilet", "toilets") is taken; the
// correction must keep the word's first three letters ("packet" is not a misspelled "jacket").
std::optional<std::string> CorrectKnownWord(std::string_view word);

// The edit distance above, stopping early once it exceeds `limit` (returns limit + 1 then).
int EditDistance(std::string_view a, std::string_view b, int limit);

}  // namespace altpilot::goal_gateway::internal

#endif  // ALTPILOT_SERVICES_GOAL_GATEWAY_LANGUAGE_INTERNAL_SPELLING_H_
