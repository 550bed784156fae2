#include "services/goal_gateway/goal_text_parser.h"

#include "absl/strings/str_cat.h"
#include "common/logging.h"

namespace altpilot::goal_gateway {

absl::StatusOr<std::unique_ptr<GoalTextParser>> GoalTextParser::Create(const OfflineParserOptions& offline,
                                                                        const std::optional<LlmOptions>& llm) {
  std::unique_ptr<GoalTextParser> p(new GoalTextParser());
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
  // The offline parse runs first: it validates the text (empty, oversized) before anything is sent
  // to a model, and it is the answer whenever the model's is not usable.
  auto offline = offline_->Parse(text);
  if (!offline.ok()) return offline.status();
  ParsedText out{offline->description, "offline", offline->rule};
  if (!llm_) return out;
  auto d = llm_->Parse(text);
  if (d.ok()) return ParsedText{*d, llm_->name(), ""};
  const char* what = d.status().code() == absl::StatusCode::kInvalidArgument    ? "rejected"
                     : d.status().code() == absl::StatusCode::kDeadlineExceeded ? "timed out"
                                                                                : "unavailable";
  ALTPILOT_LOG(WARNING) << "goal: " << llm_->name() << " " << what << " (" << d.status().message()
                        << "); using the offline parser";
  out.backend = absl::StrCat("offline (", llm_->name(), " ", what, ": ", d.status().message(), ")");
  return out;
}

}  // namespace altpilot::goal_gateway
