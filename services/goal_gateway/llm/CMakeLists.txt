# The LLM backend of the goal gateway: a rider's sentence -> an OpenAI-compatible chat-completions
# call with one forced tool, goal(description) -> the validated place description.
altpilot_library(altpilot_goal_llm
  SRCS llm_goal_parser.cc internal/base_url.cc internal/text.cc
  DEPS absl::status absl::statusor
  PRIVATE_DEPS PkgConfig::HTTPLIB nlohmann_json::nlohmann_json altpilot_untrusted_json altpilot_utf8 absl::strings
    absl::synchronization absl::time)

if(ALTPILOT_BUILD_TESTS)
  # A scripted OpenAI-compatible server (httplib) and reply builders, for the tests below.
  altpilot_library(altpilot_goal_llm_testing SRCS testing/fake_chat_server.cc
    DEPS PkgConfig::HTTPLIB absl::synchronization
    PRIVATE_DEPS nlohmann_json::nlohmann_json absl::strings absl::time)
endif()

# Option validation and ParseGoalToolCall (pure).
altpilot_test(goal_llm_tool_call_test SRCS parse_goal_tool_call_test.cc
  DEPS altpilot_goal_llm altpilot_goal_llm_testing nlohmann_json::nlohmann_json)
# LlmGoalParser against the fake server on loopback.
altpilot_test(goal_llm_test SRCS llm_goal_parser_test.cc
  DEPS altpilot_goal_llm altpilot_goal_llm_testing PkgConfig::HTTPLIB nlohmann_json::nlohmann_json)
