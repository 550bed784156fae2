#include "services/goal_gateway/language/offline_goal_parser.h"

#include <algorithm>
#include <optional>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "common/text/internal/wordnet_lexicon.h"
#include "services/goal_gateway/language/internal/cue.h"
#include "services/goal_gateway/language/internal/intent_table.h"
#include "services/goal_gateway/language/internal/request.h"
#include "services/goal_gateway/language/internal/spelling.h"

namespace altpilot::goal_gateway {
namespace {

using text::internal::WordNetLexicon;

constexpr size_t kMaxDescriptionBytes = 64;

// Debian's abseil has its own string_view.
absl::string_view View(std::string_view s) { return absl::string_view(s.data(), s.size()); }

// Keeps the last `max_words` words and at most kMaxDescriptionBytes, cut on a UTF-8 boundary.
std::string PhraseDescription(std::vector<std::string> words, size_t max_words) {
  if (words.size() > max_words) words.erase(words.begin(), words.end() - static_cast<ptrdiff_t>(max_words));
  std::string joined = absl::StrJoin(words, " ");
  while (joined.size() > kMaxDescriptionBytes && words.size() > 1) {
    words.erase(words.begin());
    joined = absl::StrJoin(words, " ");
  }
  if (joined.size() > kMaxDescriptionBytes) {
    size_t cut = kMaxDescriptionBytes;
    while (cut > 0 && (static_cast<unsigned char>(joined[cut]) & 0xC0) == 0x80) --cut;
    joined.resize(cut);
  }
  return joined;
}

// A description that is a kind of the vocabulary named outright (ParsedGoal::names_kind), with
// the kinds that meet the same need put first among its alternatives.
ParsedGoal NamingKind(ParsedGoal goal) {
  if (!internal::IsKindTag(goal.description) || internal::IsCatchAllTag(goal.description)) return goal;
  goal.names_kind = true;
  std::vector<std::string> same_need;
  for (const internal::IntentEntry& e : internal::IntentTable()) {
    const std::vector<std::string_view> stand_ins = internal::StandInKinds(e.intent);
    if (e.description != goal.description &&
        std::find(stand_ins.begin(), stand_ins.end(), goal.description) == stand_ins.end()) {
      continue;
    }
    std::vector<std::string_view> kinds = {e.description};
    kinds.insert(kinds.end(), stand_ins.begin(), stand_ins.end());
    for (std::string_view k : kinds) {
      if (k != goal.description && std::find(same_need.begin(), same_need.end(), k) == same_need.end()) {
        same_need.emplace_back(k);
      }
    }
  }
  goal.alternatives.insert(goal.alternatives.begin(), same_need.begin(), same_need.end());
  return goal;
}

}  // namespace

OfflineGoalParser::OfflineGoalParser(const OfflineParserOptions& options, WordNetLexicon* lexicon,
                                     std::vector<internal::Cue> cues)
    : options_(options), lexicon_(lexicon), cues_(std::move(cues)) {}

OfflineGoalParser::~OfflineGoalParser() = default;

absl::StatusOr<std::unique_ptr<OfflineGoalParser>> OfflineGoalParser::Create(
    const OfflineParserOptions& options) {
  if (options.max_text_chars < 1) return absl::InvalidArgumentError("max_text_chars must be >= 1");
  if (options.max_phrase_words < 1) return absl::InvalidArgumentError("max_phrase_words must be >= 1");
  absl::StatusOr<WordNetLexicon*> lexicon = WordNetLexicon::Get();
  if (!lexicon.ok()) return lexicon.status();
  std::vector<internal::Cue> cues;
  const auto table = internal::IntentTable();
  for (size_t e = 0; e < table.size(); ++e) {
    for (const std::string& text : std::vector<std::string>(absl::StrSplit(View(table[e].cues), '|'))) {
      absl::StatusOr<internal::Cue> cue = internal::CompileCue(
          std::string(absl::StripAsciiWhitespace(text)), e, **lexicon, options.expand_synonyms);
      if (!cue.ok()) return cue.status();
      cues.push_back(*std::move(cue));
    }
  }
  return std::unique_ptr<OfflineGoalParser>(new OfflineGoalParser(options, *lexicon, std::move(cues)));
}

absl::StatusOr<ParsedGoal> OfflineGoalParser::Parse(std::string_view text) const {
  const std::optional<internal::NormalizedText> clean = internal::NormalizeText(text);
  if (!clean) return absl::InvalidArgumentError("the request is not valid UTF-8 text: send it UTF-8 encoded");
  if (clean->chars > options_.max_text_chars) {
    return absl::InvalidArgumentError(absl::StrCat(
        "the request is ", clean->chars, " characters long and at most ", options_.max_text_chars,
        " are accepted: say just the place or the need, e.g. \"a quiet cafe\" or \"I need cash\""));
  }
  if (absl::StripAsciiWhitespace(clean->text).empty()) {
    return absl::InvalidArgumentError(
        "the request is empty: say where to go or what you need, e.g. \"take me to a cafe\" or "
        "\"I need cash\"");
  }
  std::vector<std::string> abbreviations;
  const std::vector<internal::RequestToken> tokens = internal::AnalyzeRequest(clean->text, *lexicon_, &abbreviations);
  if (std::none_of(tokens.begin(), tokens.end(), [](const auto& t) { return t.content; })) {
    return absl::InvalidArgumentError(
        "the request names no place or need: say what to look for, e.g. \"a bench\", \"the "
        "station\" or \"I need cash\"");
  }
  std::vector<std::string> corrections;
  for (const auto& t : tokens) {
    if (!t.corrected_from.empty()) corrections.push_back(absl::StrCat(t.corrected_from, "->", t.surface));
  }
  const auto listed = [](const char* what, const std::vector<std::string>& items) {
    return items.empty() ? std::string() : absl::StrCat("; ", what, " ", absl::StrJoin(items, ", "));
  };
  const std::string spelled = absl::StrCat(listed("abbreviation", abbreviations), listed("spelling", corrections));
  std::optional<internal::CueMatch> best;
  for (const internal::Cue& cue : cues_) {
    const std::optional<internal::CueMatch> m = internal::MatchCue(cue, tokens);
    if (m && (!best || internal::MoreSpecific(*m, *best))) best = m;
  }
  if (best) {
    const internal::IntentEntry& entry = internal::IntentTable()[best->entry];
    // A request that names a kind of place outright, in a name of two or more words, gets it
    // over a need read from one of those words or elsewhere ("the parcel lockers" are not the
    // post office). One-word names are left to the need: the word may be read as a verb ("to
    // shop for medicine") or be part of the need's own cue ("the lookout tower" is a viewpoint).
    // So does a one-word name that opens the request as a noun, ahead of the need's cue: "a
    // spring where I can fill up water" is a spring, the need a clause about it. Not a key's
    // catch-all ("shop", "office"): "a shop that sells medicine" is the pharmacy.
    const std::optional<internal::NamedTag> named = internal::FindNamedTag(tokens);
    const bool opens = named && named->words == 1 && named->first < best->first_token &&
                       internal::OpensRequest(tokens, named->first) && !internal::ReadsAsVerb(tokens, named->first) &&
                       !internal::IsCatchAllTag(named->tag);
    if (named && (named->words > 1 || opens) && named->tag != entry.description) {
      return NamingKind(ParsedGoal{
          .description = named->tag,
          .rule = absl::StrCat("named:", named->tag, " (over intent:", View(entry.intent), ")", spelled),
          .alternatives = {}});
    }
    ParsedGoal goal{.description = std::string(entry.description),
                    .rule = absl::StrCat("intent:", View(entry.intent), spelled),
                    .alternatives = {}};
    for (std::string_view kind : internal::StandInKinds(entry.intent)) goal.alternatives.emplace_back(kind);
    return goal;
  }
  const std::vector<std::string> words = internal::PhraseWords(tokens);
  ParsedGoal goal{.description = PhraseDescription(words, options_.max_phrase_words),
                  .rule = absl::StrCat("phrase", spelled),
                  .alternatives = {}};
  const auto add = [&](std::string alt) {
    if (alt != goal.description &&
        std::find(goal.alternatives.begin(), goal.alternatives.end(), alt) == goal.alternatives.end()) {
      goal.alternatives.push_back(std::move(alt));
    }
  };
  // Each other word group, then its last two words and its last word (the head noun in English).
  for (const std::vector<std::string>& group : internal::ContentGroups(tokens)) {
    for (size_t keep : {group.size(), size_t{2}, size_t{1}}) {
      if (keep > group.size()) continue;
      const std::vector<std::string> tail(group.end() - static_cast<ptrdiff_t>(keep), group.end());
      add(PhraseDescription(tail, options_.max_phrase_words));
    }
  }
  // Last, the description with a word WordNet knows read as a misspelling of a place word
  // ("toilette" -> "toilet"): only reached when the words as written matched nothing.
  for (size_t i = 0; i < words.size(); ++i) {
    if (std::optional<std::string> fixed = internal::CorrectKnownWord(words[i])) {
      std::vector<std::string> respelled = words;
      respelled[i] = *std::move(fixed);
      add(PhraseDescription(std::move(respelled), options_.max_phrase_words));
    }
  }
  return NamingKind(std::move(goal));
}

}  // namespace altpilot::goal_gateway
