#include "services/goal_gateway/language/internal/request.h"

#include <algorithm>
#include <cctype>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "common/text/internal/tokenizer.h"
#include "common/text/utf8.h"
#include "services/goal_gateway/language/internal/intent_table.h"
#include "services/goal_gateway/language/internal/spelling.h"
#include "services/map/osm_tag_mapping.h"

namespace altpilot::goal_gateway::internal {
namespace {

using text::internal::Pos;
using text::internal::Relation;
using text::internal::SynsetId;
using text::internal::WordNetLexicon;

// No English word is longer; longer tokens are not looked up in WordNet.
constexpr size_t kMaxLookupBytes = 40;
// Hypernym chains in WordNet 3.0 are at most ~20 synsets long.
constexpr int kMaxHypernymDepth = 24;

// ASCII spellings of U+00C0..U+00FF; "" for the two signs (x, /), which separate words.
constexpr const char* kLatin1Letters[64] = {
    "a", "a", "a", "a", "a", "a", "ae", "c", "e", "e", "e", "e", "i", "i", "i",  "i",
    "d", "n", "o", "o", "o", "o", "o",  "",  "o", "u", "u", "u", "u", "y", "th", "ss",
    "a", "a", "a", "a", "a", "a", "ae", "c", "e", "e", "e", "e", "i", "i", "i",  "i",
    "d", "n", "o", "o", "o", "o", "o",  "",  "o", "u", "u", "u", "u", "y", "th", "y"};

// Debian's abseil has its own string_view.
absl::string_view View(std::string_view s) { return absl::string_view(s.data(), s.size()); }

bool IsAscii(std::string_view s) {
  return std::all_of(s.begin(), s.end(), [](char c) { return static_cast<unsigned char>(c) < 0x80; });
}

bool SurfacesAt(const std::vector<RequestToken>& tokens, size_t i, const std::vector<std::string>& words) {
  if (i + words.size() > tokens.size()) return false;
  for (size_t k = 0; k < words.size(); ++k) {
    if (tokens[i + k].surface != words[k]) return false;
  }
  return true;
}

struct Phrase {
  std::vector<std::string> words;
  bool destination = false;
};

const std::vector<Phrase>& FramingPhrases() {
  static const std::vector<Phrase>* const phrases = [] {
    auto* out = new std::vector<Phrase>();
    for (const FramingEntry& f : FramingTable()) {
      out->push_back({std::vector<std::string>(absl::StrSplit(View(f.phrase), ' ')), f.destination});
    }
    return out;
  }();
  return *phrases;
}

const std::vector<Phrase>& Locatives() {
  static const std::vector<Phrase>* const phrases = [] {
    auto* out = new std::vector<Phrase>();
    for (std::string_view l : LocativePhrases()) {
      out->push_back({std::vector<std::string>(absl::StrSplit(View(l), ' ')), false});
    }
    return out;
  }();
  return *phrases;
}

// Marks framing, longest phrase first at each position, and the token after a destination.
void MarkFraming(std::vector<RequestToken>& tokens) {
  for (size_t i = 0; i < tokens.size();) {
    const Phrase* best = nullptr;
    for (const Phrase& p : FramingPhrases()) {
      if ((best == nullptr || p.words.size() > best->words.size()) && SurfacesAt(tokens, i, p.words)) best = &p;
    }
    if (best == nullptr) {
      ++i;
      continue;
    }
    for (size_t k = 0; k < best->words.size(); ++k) tokens[i + k].framing = true;
    i += best->words.size();
    if (best->destination && i < tokens.size()) tokens[i].after_destination = true;
  }
}

// Drops a location qualifier that follows the first content word: "a cafe near the station".
void CutLocative(std::vector<RequestToken>& tokens) {
  bool named = false;
  for (size_t i = 0; i < tokens.size(); ++i) {
    if (named && !tokens[i].framing) {
      for (const Phrase& p : Locatives()) {
        if (SurfacesAt(tokens, i, p.words)) {
          tokens.resize(i);
          return;
        }
      }
    }
    named = named || tokens[i].content;
  }
}

// First noun senses of `lemmas` and all their hypernyms, sorted.
std::vector<SynsetId> Ancestors(WordNetLexicon& lexicon, const std::vector<std::string>& lemmas) {
  std::vector<SynsetId> frontier, seen;
  for (const std::string& lemma : lemmas) {
    const auto senses = lexicon.Senses(lemma, Pos::kNoun);
    if (!senses.empty()) frontier.push_back(senses[0].synset);
  }
  for (int depth = 0; depth < kMaxHypernymDepth && !frontier.empty(); ++depth) {
    std::vector<SynsetId> next;
    for (const SynsetId& id : frontier) {
      if (std::find(seen.begin(), seen.end(), id) != seen.end()) continue;
      seen.push_back(id);
      for (const auto& link : lexicon.Synset(id)->links) {
        if (link.relation == Relation::kHypernym) next.push_back(link.target);
      }
    }
    frontier = std::move(next);
  }
  std::sort(seen.begin(), seen.end());
  return seen;
}

bool IsAbbreviationChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '&' || c == '.';
}

}  // namespace

std::string ExpandAbbreviations(std::string_view text, std::vector<std::string>* expanded) {
  std::string out;
  out.reserve(text.size());
  for (size_t i = 0; i < text.size();) {
    if (!IsAbbreviationChar(text[i])) {
      out.push_back(text[i++]);
      continue;
    }
    size_t end = i;
    while (end < text.size() && IsAbbreviationChar(text[end])) ++end;
    size_t word_end = end;
    while (word_end > i && text[word_end - 1] == '.') --word_end;
    const std::string_view word = text.substr(i, word_end - i);
    const AbbreviationEntry* hit = nullptr;
    for (const AbbreviationEntry& a : AbbreviationTable()) {
      const bool same = a.exact ? word == a.written
                                : word.size() == a.written.size() &&
                                      std::equal(word.begin(), word.end(), a.written.begin(), [](char x, char y) {
                                        return std::tolower(static_cast<unsigned char>(x)) == y;
                                      });
      if (same) hit = &a;
    }
    if (hit != nullptr) {
      if (expanded != nullptr) expanded->push_back(absl::StrCat(View(word), "->", View(hit->expansion)));
      out.append(hit->expansion);
      out.append(text.substr(word_end, end - word_end));
    } else {
      out.append(text.substr(i, end - i));
    }
    i = end;
  }
  return out;
}

std::optional<NormalizedText> NormalizeText(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  size_t chars = 0;
  for (size_t i = 0; i < text.size(); ++chars) {
    const size_t start = i;
    const std::optional<char32_t> code_point = altpilot::text::NextCodePoint(text, &i);
    if (!code_point) return std::nullopt;
    const char32_t cp = *code_point;
    const bool invisible = (cp >= 0x80 && cp <= 0x9F) || (cp >= 0x200B && cp <= 0x200F) ||
                           (cp >= 0x2028 && cp <= 0x202E) || (cp >= 0x2066 && cp <= 0x2069) ||
                           cp == 0xFEFF;
    if (invisible) {
      out.push_back(' ');
    } else if (cp >= 0xC0 && cp <= 0xFF) {
      const std::string_view ascii = kLatin1Letters[cp - 0xC0];
      out.append(ascii.empty() ? std::string_view(" ") : ascii);
    } else if (cp == 0x152 || cp == 0x153) {
      out.append("oe");
    } else {
      out.append(text.substr(start, i - start));
    }
  }
  return NormalizedText{.text = std::move(out), .chars = chars};
}

std::vector<RequestToken> AnalyzeRequest(std::string_view normalized, WordNetLexicon& lexicon,
                                         std::vector<std::string>* abbreviations) {
  std::vector<RequestToken> tokens;
  for (std::string& surface : text::internal::Tokenize(ExpandAbbreviations(normalized, abbreviations))) {
    RequestToken t;
    t.surface = std::move(surface);
    tokens.push_back(std::move(t));
  }
  MarkFraming(tokens);
  for (RequestToken& t : tokens) {
    t.content = !t.framing && !text::internal::IsStopWord(t.surface) && !IsExtraStopWord(t.surface);
  }
  CutLocative(tokens);
  for (RequestToken& t : tokens) {
    if (t.content) {
      if (auto fixed = CorrectSpelling(t.surface, lexicon)) {
        t.corrected_from = std::move(t.surface);
        t.surface = std::move(*fixed);
      }
    }
    t.lemmas = {t.surface};
    if (!t.content || t.surface.size() > kMaxLookupBytes || !IsAscii(t.surface)) continue;
    for (std::string& lemma : lexicon.BaseForms(t.surface)) {
      if (lemma != t.surface) t.lemmas.push_back(std::move(lemma));
    }
    t.noun_lemmas = lexicon.IndexLemmas(t.surface, Pos::kNoun);
    t.ancestors = Ancestors(lexicon, t.noun_lemmas);
  }
  for (size_t i = 0; i + 1 < tokens.size(); ++i) {
    RequestToken &a = tokens[i], &b = tokens[i + 1];
    if (!a.content || !b.content || !IsAscii(a.surface) || !IsAscii(b.surface) ||
        a.surface.size() + b.surface.size() > kMaxLookupBytes) {
      continue;
    }
    if (!lexicon.IndexLemmas(a.surface + "_" + b.surface, Pos::kNoun).empty()) {
      a.in_compound = b.in_compound = true;
    }
  }
  return tokens;
}

std::vector<std::string> PhraseWords(const std::vector<RequestToken>& tokens) {
  std::vector<std::string> words;
  for (const RequestToken& t : tokens) {
    if (!words.empty() && !t.framing && IsPhraseEnd(t.surface)) break;
    if (t.content) words.push_back(t.surface);
  }
  return words;
}

std::optional<NamedTag> FindNamedTag(const std::vector<RequestToken>& tokens) {
  static const std::vector<std::vector<std::string>>* const tags = [] {
    auto* out = new std::vector<std::vector<std::string>>();
    for (const map::TagMappingEntry& e : map::LandmarkTagTable()) {
      std::vector<std::string> words = absl::StrSplit(View(e.tag), ' ');
      if (std::find(out->begin(), out->end(), words) == out->end()) out->push_back(std::move(words));
    }
    return out;
  }();
  const auto is = [&](const RequestToken& t, const std::string& word) {
    return t.content && (t.surface == word ||
                         std::find(t.noun_lemmas.begin(), t.noun_lemmas.end(), word) != t.noun_lemmas.end());
  };
  std::optional<NamedTag> best;
  for (const auto& words : *tags) {
    for (size_t i = 0; i + words.size() <= tokens.size(); ++i) {
      bool all = true;
      for (size_t k = 0; k < words.size() && all; ++k) all = is(tokens[i + k], words[k]);
      if (all && (!best || words.size() > best->words)) {
        best = NamedTag{absl::StrJoin(words, " "), i, words.size()};
      }
    }
  }
  if (best && best->words > 1) return best;
  // "the barbecue area", "a picnic spot": the first word of exactly one tag of two or more words,
  // then a word for a place in general, name that tag.
  static constexpr std::string_view kPlaceNouns[] = {"area", "corner", "place", "point", "site", "spot", "zone"};
  for (size_t i = 0; i + 1 < tokens.size(); ++i) {
    if (!tokens[i].content ||
        std::find(std::begin(kPlaceNouns), std::end(kPlaceNouns), tokens[i + 1].surface) == std::end(kPlaceNouns)) {
      continue;
    }
    const std::vector<std::string>* only = nullptr;
    int count = 0;
    for (const auto& words : *tags) {
      if (words.size() > 1 && is(tokens[i], words[0])) only = &words, ++count;
    }
    if (count == 1) return NamedTag{absl::StrJoin(*only, " "), i, 2};
  }
  return best;
}

bool OpensRequest(const std::vector<RequestToken>& tokens, size_t i) {
  for (size_t k = 0; k < i && k < tokens.size(); ++k) {
    if (tokens[k].content) return false;
  }
  return i < tokens.size();
}

bool IsKindTag(std::string_view text) {
  const auto table = map::LandmarkTagTable();
  return std::any_of(table.begin(), table.end(), [&](const map::TagMappingEntry& e) { return e.tag == text; });
}

bool IsCatchAllTag(std::string_view tag) {
  bool catch_all = false;
  for (const map::TagMappingEntry& e : map::LandmarkTagTable()) {
    if (e.tag != tag) continue;
    if (e.value != "*") return false;
    catch_all = true;
  }
  return catch_all;
}

std::vector<std::vector<std::string>> ContentGroups(const std::vector<RequestToken>& tokens) {
  std::vector<std::vector<std::string>> groups;
  bool open = false;
  for (const RequestToken& t : tokens) {
    if (!t.content) {
      open = false;
      continue;
    }
    if (!open) groups.emplace_back();
    groups.back().push_back(t.surface);
    open = true;
  }
  return groups;
}

}  // namespace altpilot::goal_gateway::internal
