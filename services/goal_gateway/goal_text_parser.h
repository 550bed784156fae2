#ifndef ALTPILOT_SERVICES_GOAL_GATEWAY_GOAL_TEXT_PARSER_H_
#define ALTPILOT_SERVICES_GOAL_GATEWAY_GOAL_TEXT_PARSER_H_

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "services/goal_gateway/language/offline_goal_parser.h"
#include "services/goal_gateway/llm/llm_goal_parser.h"

namespace altpilot::goal_gateway {

struct ParsedText {
  std::string description;
  std::string backend;  // "offline", "llm:<model>", "offline (llm …: why)"
  std::string rule;     // the offline parser's rule; empty for the LLM
  std::vector<std::string> alternatives;  // the offline parser's (ParsedGoal::alternatives)
  bool names_kind = false;                // the offline parser's (ParsedGoal::names_kind)
};

// A rider's sentence → goal(description): the LLM when one is configured, else (and whenever the
// LLM fails, is slow, or says anything but one valid goal call) the built-in offline parser.
// Thread-safe.
class GoalTextParser {
 public:
  static absl::StatusOr<std::unique_ptr<GoalTextParser>> Create(const OfflineParserOptions& offline,
                                                                const std::optional<LlmOptions>& llm);
  // INVALID_ARGUMENT for empty or oversized text (refused before any model is asked), and for
  // text the offline parser refuses when it is the one answering (no content word).
  absl::StatusOr<ParsedText> Parse(std::string_view text) const;
  bool has_llm() const { return llm_ != nullptr; }

 private:
  GoalTextParser() = default;
  size_t max_text_chars_ = 500;
  std::unique_ptr<OfflineGoalParser> offline_;
  std::unique_ptr<LlmGoalParser> llm_;
};

}  // namespace altpilot::goal_gateway

#endif  // ALTPILOT_SERVICES_GOAL_GATEWAY_GOAL_TEXT_PARSER_H_
