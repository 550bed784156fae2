#ifndef ALTPILOT_SERVICES_GOAL_GATEWAY_LANGUAGE_INTERNAL_INTENT_TABLE_H_
#define ALTPILOT_SERVICES_GOAL_GATEWAY_LANGUAGE_INTERNAL_INTENT_TABLE_H_

#include <span>
#include <vector>
#include <string_view>

// The data of the offline goal parser (offline_goal_parser.h): which words of a request say what
// the rider needs, and which only frame the request.
namespace altpilot::goal_gateway::internal {

// One need of a rider and the place that serves it. `cues` is a '|'-separated list of cues:
//
//   cue          := part ('+' part)*       every part occurs, anywhere, on distinct tokens
//   part         := alternative (',' alternative)*
//   alternative  := word (' ' word)*       adjacent tokens; articles and possessives may sit
//                                          between them ("wash my clothes" = "wash clothes")
//   word         := lemma [':v' | ':n'] ['~' pos] | '@' lemma '#' sense
//
// A lemma matches a token whose surface or WordNet base form it is ("starving" -> starve).
// ':v' matches only where the token reads as a verb ("to park", "park my car"; not "a park");
// ':n' only a noun base form ("tires" is a tire, "tired" is not).
// '~n', '~v', '~a' also accept the WordNet synonyms of the lemma's first sense in that part of
// speech, and for adjectives its similar-to satellites, if that is their own first sense too and
// they have at most 3 senses ("hungry~a" -> famished, ravenous). '@food#1' is a concept: any
// noun whose first sense is that synset (the lemma's sense-th noun sense) or lies below it
// ("@dish#2" -> pizza, sushi, soup).
struct IntentEntry {
  std::string_view intent;       // name of the need, reported as rule "intent:<name>"
  std::string_view description;  // what to search for: a landmark tag of the map's vocabulary
  std::string_view cues;
};

std::span<const IntentEntry> IntentTable();

// The kinds of place that also meet a need, in order, for a map without the need's own kind
// ("illness": clinic, hospital, pharmacy when there is no doctors office). Tag texts, as the
// descriptions; empty for a need only its own kind meets (a dentist, the police).
std::vector<std::string_view> StandInKinds(std::string_view intent);

// A phrase that frames a request ("take me to", "where can i") rather than saying what is wanted.
// Its tokens never match a cue. After a destination framing the next word names a place, so it is
// read as a noun ("take me to park" is a park).
struct FramingEntry {
  std::string_view phrase;  // lowercase tokens separated by single spaces
  bool destination = false;
};

std::span<const FramingEntry> FramingTable();

// Words that say nothing about the place beyond the tokenizer's stop words
// (common/text/internal/tokenizer.h): time ("tonight"), politeness ("thanks"), feelings ("feel").
bool IsExtraStopWord(std::string_view token);

// Abbreviations a rider writes for a kind of place ("B&B", "A&E", "WC"), spelled out before the
// request is tokenized (the tokenizer splits at "&"). `exact`: matched as written ("ER" but not
// "er", a filler), else in any case.
struct AbbreviationEntry {
  std::string_view written;
  bool exact = false;
  std::string_view expansion;
};
std::span<const AbbreviationEntry> AbbreviationTable();

// Words that start a location qualifier ("near", "next to"): what follows them is where, not what,
// so the request is read only up to them once it has named something.
std::span<const std::string_view> LocativePhrases();

// Prepositions that end the words a phrase description takes ("lighthouse | on the hill"). Only
// the description stops there; cues still see the whole request ("interested in art").
bool IsPhraseEnd(std::string_view token);

}  // namespace altpilot::goal_gateway::internal

#endif  // ALTPILOT_SERVICES_GOAL_GATEWAY_LANGUAGE_INTERNAL_INTENT_TABLE_H_
