#include "services/goal_gateway/language/internal/cue.h"

#include <algorithm>
#include <array>
#include <functional>

#include "absl/status/status.h"
#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "common/text/internal/tokenizer.h"

namespace altpilot::goal_gateway::internal {
namespace {

using text::internal::Pos;
using text::internal::Relation;
using text::internal::SynsetId;
using text::internal::WordNetLexicon;

template <size_t N>
bool In(const std::array<std::string_view, N>& words, std::string_view w) {
  return std::find(words.begin(), words.end(), w) != words.end();
}

// May stand between the words of an alternative: "wash my clothes", "stay the night".
constexpr auto kSkippable = std::to_array<std::string_view>({
    "a", "an", "the", "my", "our", "your", "his", "her", "their", "its", "this", "some"});
// Before a noun: "a park", "the nearest park".
constexpr auto kDeterminers = std::to_array<std::string_view>({
    "a",    "an",    "the",  "this",  "that",   "these",    "those",   "any",   "some",
    "nearest", "closest", "nearby", "big", "small", "local", "public", "another"});
// After a verb, starting its object: "park my car", "book a table".
constexpr auto kObjectStarts = std::to_array<std::string_view>({
    "my",  "our", "your", "his", "her",     "their", "its", "it",  "the",
    "this", "a",  "an",   "car", "vehicle", "truck", "van", "bike", "here"});
// Before a verb: "to park", "I park", "can we park".
constexpr auto kVerbIntroducers = std::to_array<std::string_view>({
    "to",   "i",     "we",    "you",  "they", "can",   "could",  "should", "must", "will", "would",
    "i'll", "we'll", "i'd",   "we'd", "lets", "let's", "me",     "us",     "and",  "please"});

// Debian's abseil has its own string_view.
absl::string_view View(std::string_view s) { return absl::string_view(s.data(), s.size()); }

// A synonym with more senses than this is more often something else ("dry" for thirsty, "beat"
// for tired) and is not added.
constexpr int kMaxSynonymPolysemy = 3;

// Concept alternatives rank by kConceptDepthScale - depth (WordNet noun depths are below 20).
constexpr int kConceptDepthScale = 32;

absl::Status TableError(std::string_view cue, std::string_view why) {
  return absl::InternalError(absl::StrCat("intent table cue \"", View(cue), "\": ", View(why)));
}

int PolysemyOf(WordNetLexicon& lexicon, const std::vector<CueWord>& words) {
  if (words.size() > 1) {
    std::vector<std::string> lemmas;
    for (const CueWord& w : words) lemmas.push_back(w.lemma);
    if (const int joined = lexicon.Polysemy(absl::StrJoin(lemmas, "_")); joined > 0) return joined;
  }
  int best = 0;
  for (const CueWord& w : words) {
    const int p = std::max(1, lexicon.Polysemy(w.lemma));
    best = best == 0 ? p : std::min(best, p);
  }
  return std::max(1, best);
}

// "sick~a" -> its first adjective sense's synonyms and similar-to satellites whose own first
// adjective sense that is.
std::vector<std::vector<CueWord>> Synonyms(WordNetLexicon& lexicon, const std::string& lemma,
                                           Pos pos) {
  const std::vector<text::internal::WordSense> senses = lexicon.Senses(lemma, pos);
  if (senses.empty()) return {};
  std::vector<SynsetId> targets = {senses[0].synset};
  if (pos == Pos::kAdjective) {
    for (const auto& link : lexicon.Synset(senses[0].synset)->links) {
      if (link.relation == Relation::kSimilar) targets.push_back(link.target);
    }
  }
  std::vector<std::vector<CueWord>> out;
  for (const SynsetId& target : targets) {
    for (const std::string& synonym : lexicon.Synset(target)->lemmas) {
      if (synonym == lemma ||
          synonym.find_first_not_of("abcdefghijklmnopqrstuvwxyz_-") != std::string::npos) {
        continue;
      }
      const std::vector<text::internal::WordSense> own = lexicon.Senses(synonym, pos);
      if (own.empty() || own[0].synset != target) continue;
      std::string spaced = synonym;
      std::replace(spaced.begin(), spaced.end(), '_', ' ');
      std::vector<CueWord> words;
      bool content = false;
      for (std::string& token : text::internal::Tokenize(spaced)) {
        content = content || !text::internal::IsStopWord(token);
        words.push_back({.lemma = std::move(token), .verb_context = false, .noun_only = false,
                         .concept_synset = std::nullopt});
      }
      if (content) out.push_back(std::move(words));
    }
  }
  return out;
}

// One alternative as written, plus its synonyms when a word asks for them.
absl::Status CompileAlternative(std::string_view cue, std::string_view text, WordNetLexicon& lexicon,
                                bool expand, std::vector<CueAlternative>& out) {
  CueAlternative alt;
  std::optional<Pos> expand_pos;
  bool content = false;
  for (const std::string& raw : std::vector<std::string>(absl::StrSplit(View(text), ' ', absl::SkipEmpty()))) {
    CueWord word;
    std::string_view w = raw;
    if (w.starts_with('@')) {
      const size_t hash = w.find('#');
      int sense = 0;
      if (hash == std::string_view::npos || !absl::SimpleAtoi(View(w.substr(hash + 1)), &sense) || sense < 1) {
        return TableError(cue, "a concept is written @lemma#sense");
      }
      const std::string lemma(w.substr(1, hash - 1));
      const auto senses = lexicon.Senses(lemma, Pos::kNoun);
      if (static_cast<size_t>(sense) > senses.size()) {
        return TableError(cue, absl::StrCat("WordNet has no noun sense ", View(w.substr(1))));
      }
      word.lemma = lemma;
      word.concept_synset = senses[sense - 1].synset;
      alt.tier = 2;
      content = true;
      alt.words.push_back(std::move(word));
      continue;
    }
    while (w.size() > 2 && (w[w.size() - 2] == ':' || w[w.size() - 2] == '~')) {
      const char mark = w[w.size() - 2], arg = w.back();
      if (mark == ':' && arg == 'v') word.verb_context = true;
      else if (mark == ':' && arg == 'n') word.noun_only = true;
      else if (mark == '~' && arg == 'n') expand_pos = Pos::kNoun;
      else if (mark == '~' && arg == 'v') expand_pos = Pos::kVerb;
      else if (mark == '~' && arg == 'a') expand_pos = Pos::kAdjective;
      else return TableError(cue, absl::StrCat("unknown marker in \"", View(w), "\""));
      w.remove_suffix(2);
    }
    const std::vector<std::string> tokens = text::internal::Tokenize(w);
    if (tokens.size() != 1) return TableError(cue, absl::StrCat("\"", View(w), "\" is not one word"));
    word.lemma = tokens[0];
    content = content || !text::internal::IsStopWord(word.lemma);
    alt.words.push_back(std::move(word));
  }
  if (alt.words.empty()) return TableError(cue, "an empty alternative");
  if ((expand_pos || alt.tier == 2) && alt.words.size() != 1) {
    return TableError(cue, "'~' and '@' stand only in one-word alternatives");
  }
  alt.content = content;
  // A concept is the more specific the deeper its synset: "@alcohol#1" over "@beverage#1".
  alt.polysemy = alt.tier == 2 ? std::max(1, kConceptDepthScale - lexicon.Depth(*alt.words[0].concept_synset))
                               : PolysemyOf(lexicon, alt.words);
  const CueWord written = alt.words[0];
  out.push_back(std::move(alt));
  if (expand_pos && expand) {
    for (std::vector<CueWord>& words : Synonyms(lexicon, written.lemma, *expand_pos)) {
      if (words.size() == 1) words[0].noun_only = written.noun_only;
      CueAlternative synonym{.words = std::move(words), .tier = 1, .polysemy = 1, .content = true};
      synonym.polysemy = PolysemyOf(lexicon, synonym.words);
      if (synonym.polysemy <= kMaxSynonymPolysemy) out.push_back(std::move(synonym));
    }
  }
  return absl::OkStatus();
}

bool WordMatches(const CueWord& word, const std::vector<RequestToken>& tokens, size_t i) {
  const RequestToken& t = tokens[i];
  if (t.framing) return false;
  if (word.concept_synset) {
    return t.content && std::binary_search(t.ancestors.begin(), t.ancestors.end(), *word.concept_synset);
  }
  const std::vector<std::string>& lemmas = word.noun_only ? t.noun_lemmas : t.lemmas;
  if (std::find(lemmas.begin(), lemmas.end(), word.lemma) == lemmas.end()) return false;
  return !word.verb_context || ReadsAsVerb(tokens, i);
}

struct PartMatch {
  std::vector<size_t> tokens;  // matched, in order
  const CueAlternative* alternative = nullptr;
  bool verb_context = false;
};

std::vector<PartMatch> MatchPart(const std::vector<CueAlternative>& alternatives,
                                 const std::vector<RequestToken>& tokens, bool single_part) {
  std::vector<PartMatch> out;
  for (const CueAlternative& alt : alternatives) {
    for (size_t start = 0; start < tokens.size(); ++start) {
      PartMatch m{.tokens = {}, .alternative = &alt, .verb_context = false};
      size_t j = start;
      for (size_t k = 0; k < alt.words.size(); ++k, ++j) {
        while (k > 0 && j < tokens.size() && In(kSkippable, tokens[j].surface) &&
               !WordMatches(alt.words[k], tokens, j)) {
          ++j;
        }
        if (j >= tokens.size() || !WordMatches(alt.words[k], tokens, j)) break;
        m.tokens.push_back(j);
        m.verb_context = m.verb_context || alt.words[k].verb_context;
      }
      if (m.tokens.size() != alt.words.size()) continue;
      if (single_part && alt.words.size() == 1 && tokens[start].in_compound) continue;
      out.push_back(std::move(m));
    }
  }
  return out;
}

}  // namespace

absl::StatusOr<Cue> CompileCue(std::string_view text, size_t entry, WordNetLexicon& lexicon,
                               bool expand) {
  Cue cue;
  cue.entry = entry;
  for (const std::string& part : std::vector<std::string>(absl::StrSplit(View(text), '+'))) {
    std::vector<CueAlternative> alternatives;
    for (const std::string& alt : std::vector<std::string>(absl::StrSplit(part, ','))) {
      const std::string trimmed(absl::StripAsciiWhitespace(alt));
      if (absl::Status s = CompileAlternative(text, trimmed, lexicon, expand, alternatives); !s.ok()) {
        return s;
      }
    }
    cue.parts.push_back(std::move(alternatives));
  }
  // Some part must name something whichever alternative matches ("take + seat": the seat).
  const bool named = std::any_of(cue.parts.begin(), cue.parts.end(), [](const auto& part) {
    return std::all_of(part.begin(), part.end(), [](const CueAlternative& a) { return a.content; });
  });
  if (!named) return TableError(text, "no part has a content word in every alternative");
  return cue;
}

std::optional<CueMatch> MatchCue(const Cue& cue, const std::vector<RequestToken>& tokens) {
  std::vector<std::vector<PartMatch>> candidates;
  for (const std::vector<CueAlternative>& part : cue.parts) {
    candidates.push_back(MatchPart(part, tokens, cue.parts.size() == 1));
    if (candidates.back().empty()) return std::nullopt;
  }
  // Parts take distinct tokens; with at most a few parts and candidates, try every combination.
  std::optional<CueMatch> best;
  std::vector<bool> used(tokens.size(), false);
  CueMatch current{.entry = cue.entry, .words = 0, .parts = 0, .verb_context = false, .tier = 0,
                   .polysemy = 1 << 20, .first_token = tokens.size()};
  std::function<void(size_t, CueMatch)> choose = [&](size_t part, CueMatch m) {
    if (part == candidates.size()) {
      if (!best || MoreSpecific(m, *best)) best = m;
      return;
    }
    for (const PartMatch& pm : candidates[part]) {
      if (std::any_of(pm.tokens.begin(), pm.tokens.end(), [&](size_t t) { return used[t]; })) continue;
      for (size_t t : pm.tokens) used[t] = true;
      CueMatch next = m;
      next.words += static_cast<int>(pm.tokens.size());
      next.parts += 1;
      next.verb_context = next.verb_context || pm.verb_context;
      next.tier = std::max(next.tier, pm.alternative->tier);
      next.polysemy = std::min(next.polysemy, pm.alternative->polysemy);
      next.first_token = std::min(next.first_token, pm.tokens.front());
      choose(part + 1, next);
      for (size_t t : pm.tokens) used[t] = false;
    }
  };
  choose(0, current);
  return best;
}

bool MoreSpecific(const CueMatch& a, const CueMatch& b) {
  if (a.words != b.words) return a.words > b.words;
  if (a.parts != b.parts) return a.parts < b.parts;
  if (a.verb_context != b.verb_context) return a.verb_context;
  if (a.tier != b.tier) return a.tier < b.tier;
  if (a.polysemy != b.polysemy) return a.polysemy < b.polysemy;
  if (a.first_token != b.first_token) return a.first_token < b.first_token;
  return a.entry < b.entry;
}

bool ReadsAsVerb(const std::vector<RequestToken>& tokens, size_t i) {
  if (i > 0 && In(kDeterminers, tokens[i - 1].surface)) return false;
  if (i + 1 < tokens.size() && In(kObjectStarts, tokens[i + 1].surface)) return true;
  if (tokens[i].after_destination) return false;
  return i > 0 && In(kVerbIntroducers, tokens[i - 1].surface);
}

}  // namespace altpilot::goal_gateway::internal
