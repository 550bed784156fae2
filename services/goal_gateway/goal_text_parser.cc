#include "services/goal_gateway/goal_text_parser.h"

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "common/logging.h"

namespace altpilot::goal_gateway {

absl::StatusOr<std::unique_ptr<GoalTextParser>> GoalTextParser::Create(const OfflineParserOptions& offline,
                                                                        const std::optional<LlmOptions>& llm) {
  std::unique_ptr<GoalTextParser> p(new GoalTextParser());
  p->max_text_chars_ = offline.max_text_chars;
  auto o = OfflineGoalParser::Create(offline);
  if (!o.ok()) return o.status();
  p->offline_ = std::move(*o);
  if (llm) {
    auto l = LlmGoalParser::Create(*llm);
    if (!l.ok()) return l.status();
    p->llm_ = std::move(*l);
  }
  return p;
}

absl::StatusOr<ParsedText> GoalTextParser::Parse(std::string_view text) const {
  if (!llm_) {
    auto offline = offline_->Parse(text);
    if (!offline.ok()) return offline.status();
    return ParsedText{offline->description, "offline", offline->rule, offline->alternatives, offline->names_kind};
  }
  // What no parser may take is refused before anything leaves the machine.
  const std::string trimmed(absl::StripAsciiWhitespace(std::string(text)));
  if (trimmed.empty()) return absl::InvalidArgumentError("the request is empty: say where to go");
  if (text.size() > max_text_chars_) {
    return absl::InvalidArgumentError(
        absl::StrCat("the request is ", text.size(), " bytes; at most ", max_text_chars_, " are accepted"));
  }
  // The model first (it reads requests the lexicon has no cue for); the offline parser whenever
  // the model fails, is slow, or says anything but one valid goal call.
  auto d = llm_->Parse(text);
  if (d.ok()) return ParsedText{*d, llm_->name(), "", {}, false};
  const char* what = d.status().code() == absl::StatusCode::kInvalidArgument    ? "rejected"
                     : d.status().code() == absl::StatusCode::kDeadlineExceeded ? "timed out"
                                                                                : "unavailable";
  ALTPILOT_LOG(WARNING) << "goal: " << llm_->name() << " " << what << " (" << d.status().message()
                        << "); using the offline parser";
  auto offline = offline_->Parse(text);
  if (!offline.ok()) return offline.status();
  return ParsedText{offline->description,
                    absl::StrCat("offline (", llm_->name(), " ", what, ": ", d.status().message(), ")"), offline->rule,
                    offline->alternatives, offline->names_kind};
}

}  // namespace altpilot::goal_gateway
