#include "services/goal_gateway/language/internal/spelling.h"

#include <algorithm>
#include <cctype>
#include <set>
#include <vector>

#include "services/goal_gateway/language/internal/intent_table.h"
#include "services/map/osm_tag_mapping.h"

namespace altpilot::goal_gateway::internal {
namespace {

using text::internal::Pos;

constexpr size_t kMinLetters = 4;
// Letters a correction of a word WordNet knows must keep at the start (CorrectKnownWord).
constexpr size_t kKnownPrefix = 3;

// Lowercase letter runs of `text` of at least kMinLetters.
void AddWords(std::string_view text, std::set<std::string>* out) {
  std::string word;
  const auto flush = [&] {
    if (word.size() >= kMinLetters) out->insert(word);
    word.clear();
  };
  for (char c : text) {
    if (std::isalpha(static_cast<unsigned char>(c))) {
      word.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
    } else {
      flush();
    }
  }
  flush();
}

const std::vector<std::string>& Vocabulary() {
  static const std::vector<std::string>* const words = [] {
    std::set<std::string> all;
    for (const map::TagMappingEntry& e : map::LandmarkTagTable()) AddWords(e.tag, &all);
    for (const IntentEntry& e : IntentTable()) {
      AddWords(e.description, &all);
      AddWords(e.cues, &all);
    }
    return new std::vector<std::string>(all.begin(), all.end());
  }();
  return *words;
}

}  // namespace

int EditDistance(std::string_view a, std::string_view b, int limit) {
  const int n = static_cast<int>(a.size()), m = static_cast<int>(b.size());
  if (std::abs(n - m) > limit) return limit + 1;
  // Three rows: i-2, i-1, i.
  std::vector<int> prev2(m + 1), prev(m + 1), cur(m + 1);
  for (int j = 0; j <= m; ++j) prev[j] = j;
  for (int i = 1; i <= n; ++i) {
    cur[0] = i;
    int row_min = cur[0];
    for (int j = 1; j <= m; ++j) {
      const int cost = a[i - 1] == b[j - 1] ? 0 : 1;
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) cur[j] = std::min(cur[j], prev2[j - 2] + 1);
      row_min = std::min(row_min, cur[j]);
    }
    if (row_min > limit) return limit + 1;
    std::swap(prev2, prev);
    std::swap(prev, cur);
  }
  return std::min(prev[m], limit + 1);
}

namespace {

// The vocabulary word nearest `word` within the allowed distance; among ties, the one that begins
// every other when `prefix_ties`, else none.
std::optional<std::string> Nearest(std::string_view word, bool prefix_ties) {
  if (word.size() < kMinLetters || word.size() > 30) return std::nullopt;
  if (!std::all_of(word.begin(), word.end(), [](char c) { return c >= 'a' && c <= 'z'; })) return std::nullopt;
  const std::vector<std::string>& vocabulary = Vocabulary();
  if (std::binary_search(vocabulary.begin(), vocabulary.end(), word)) return std::nullopt;
  const int limit = word.size() >= 7 ? 2 : 1;
  int best = limit + 1;
  std::vector<const std::string*> found;
  for (const std::string& v : vocabulary) {
    const int d = EditDistance(word, v, std::min(limit, best));
    if (d < best) {
      best = d;
      found = {&v};
    } else if (d == best && d <= limit) {
      found.push_back(&v);
    }
  }
  if (found.empty() || best > limit) return std::nullopt;
  if (found.size() == 1) return *found[0];
  if (!prefix_ties) return std::nullopt;
  const std::string* shortest = *std::min_element(
      found.begin(), found.end(), [](const std::string* a, const std::string* b) { return a->size() < b->size(); });
  for (const std::string* f : found) {
    if (f->compare(0, shortest->size(), *shortest) != 0) return std::nullopt;
  }
  return *shortest;
}

}  // namespace

std::optional<std::string> CorrectSpelling(std::string_view word, text::internal::WordNetLexicon& lexicon) {
  if (word.size() < kMinLetters || word.size() > 30) return std::nullopt;
  const std::string w(word);
  for (Pos pos : {Pos::kNoun, Pos::kVerb, Pos::kAdjective, Pos::kAdverb}) {
    if (!lexicon.IndexLemmas(w, pos).empty()) return std::nullopt;
  }
  return Nearest(word, /*prefix_ties=*/false);
}

std::optional<std::string> CorrectKnownWord(std::string_view word) {
  std::optional<std::string> fixed = Nearest(word, /*prefix_ties=*/true);
  // A real word misspelled keeps its first letters ("toilette"); one that differs there is another
  // word ("packet" is not a misspelled "jacket").
  if (fixed && fixed->compare(0, kKnownPrefix, word.substr(0, kKnownPrefix)) != 0) return std::nullopt;
  return fixed;
}

}  // namespace altpilot::goal_gateway::internal
