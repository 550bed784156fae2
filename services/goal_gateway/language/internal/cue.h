#ifndef ALTPILOT_SERVICES_GOAL_GATEWAY_LANGUAGE_INTERNAL_CUE_H_
#define ALTPILOT_SERVICES_GOAL_GATEWAY_LANGUAGE_INTERNAL_CUE_H_

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "common/text/internal/wordnet_lexicon.h"

// Cues of the intent table (intent_table.h) compiled against WordNet, and their matching against
// the tokens of one request.
namespace altpilot::goal_gateway::internal {

// One token of a request, lowercase, with what the matcher needs to know about it.
struct RequestToken {
  std::string surface;
  std::vector<std::string> lemmas;       // base forms in any part of speech, surface included
  std::vector<std::string> noun_lemmas;  // noun base forms only
  // The first noun senses of noun_lemmas and all their hypernyms, sorted (concept cues).
  std::vector<text::internal::SynsetId> ancestors;
  bool framing = false;            // part of request framing: matches no cue
  bool after_destination = false;  // right after "take me to"-like framing: names a place
  bool content = false;            // neither framing nor a stop word
  bool in_compound = false;  // forms a WordNet compound noun with a neighbour ("fire hydrant")
  std::string corrected_from;  // the rider's spelling, when `surface` is its correction
};

struct CueWord {
  std::string lemma;
  bool verb_context = false;  // ':v'
  bool noun_only = false;     // ':n'
  std::optional<text::internal::SynsetId> concept_synset;  // '@lemma#sense'
};

// Words that match adjacent tokens.
struct CueAlternative {
  std::vector<CueWord> words;
  int tier = 0;      // 0 as written, 1 a WordNet synonym of a written word, 2 a concept
  // WordNet senses of its least ambiguous word (for a concept: 32 - depth of its synset), >= 1.
  // Lower is more specific.
  int polysemy = 1;
  bool content = false;  // has a word that is not a stop word (or a concept)
};

struct Cue {
  std::vector<std::vector<CueAlternative>> parts;  // all parts, any one alternative of each
  size_t entry = 0;                                // index into IntentTable()
};

// Parses one cue (intent_table.h grammar); `expand` adds the '~pos' synonyms. INTERNAL for a
// malformed cue or a concept WordNet does not have: the table is wrong.
absl::StatusOr<Cue> CompileCue(std::string_view text, size_t entry,
                               text::internal::WordNetLexicon& lexicon, bool expand);

struct CueMatch {
  size_t entry = 0;
  int words = 0;               // tokens matched, over all parts
  int parts = 0;               // fewer is tighter: a phrase over words scattered in the request
  bool verb_context = false;   // a ':v' word matched
  int tier = 0;                // highest tier among the matched alternatives
  int polysemy = 1;            // lowest polysemy among the matched alternatives
  size_t first_token = 0;
};

// The best way `cue` matches `tokens` (see MoreSpecific), if any. A cue of one single-word part
// does not match a token that is part of a compound noun: "fire hydrant" names a hydrant.
std::optional<CueMatch> MatchCue(const Cue& cue, const std::vector<RequestToken>& tokens);

// True when `a` should win over `b`: more words, then fewer parts, then a verb reading, then a
// lower tier, then lower polysemy (for concepts: a deeper synset), then earlier in the request,
// then earlier in the table.
bool MoreSpecific(const CueMatch& a, const CueMatch& b);

// Whether tokens[i] reads as a verb: "to park", "I park", "park my car"; not "a park", "the
// park", "take me to park", nor a lone "park".
bool ReadsAsVerb(const std::vector<RequestToken>& tokens, size_t i);

}  // namespace altpilot::goal_gateway::internal

#endif  // ALTPILOT_SERVICES_GOAL_GATEWAY_LANGUAGE_INTERNAL_CUE_H_
