#ifndef ALTPILOT_SERVICES_GOAL_GATEWAY_LLM_LLM_GOAL_PARSER_H_
#define ALTPILOT_SERVICES_GOAL_GATEWAY_LLM_LLM_GOAL_PARSER_H_

#include <chrono>
#include <cstddef>
#include <memory>
#include <string>
#include <string_view>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

// The LLM backend of the goal gateway: a rider's sentence ("take me somewhere I can sit") goes to
// an OpenAI-compatible chat-completions endpoint (hosted, or a local llama.cpp server, vLLM,
// Ollama's /v1) offering exactly one tool, goal(description: string), and forcing the call. The
// model's reply is data: it is validated against that schema and returned as a short place
// description ("place to sit"), never executed. Every failure is a status to fall back on.
namespace altpilot::goal_gateway {

// Every member has a default member initializer, so designated initializers that omit some
// ({.base_url = ..., .model = ...}) stay clean under -Wextra's -Wmissing-field-initializers.
struct LlmOptions {
  // "http://127.0.0.1:8000/v1" or "https://api.openai.com/v1"; requests go to
  // POST {base_url}/chat/completions. No user info, query or fragment.
  std::string base_url{};
  std::string model = "gpt-4o-mini";
  std::string api_key{};  // sent as "Authorization: Bearer <api_key>"; empty = none (local servers)
  // The whole request (connect + TLS + write + read); past it the call returns DEADLINE_EXCEEDED.
  std::chrono::milliseconds deadline{4000};
  size_t max_description_chars = 64;       // Unicode code points, after trimming
  size_t max_response_bytes = 256 * 1024;  // after decompression
};

// OK, or INVALID_ARGUMENT naming the offending field.
absl::Status ValidateLlmOptions(const LlmOptions& options);

// Pure: the goal description carried by a chat-completions response body, or INVALID_ARGUMENT
// saying why the reply was rejected. Accepted only when choices[0].message.tool_calls holds exactly
// one call of type "function" (or no type) to "goal" whose arguments are a JSON string encoding an
// object with the single key "description": a string of 1..max_description_chars code points
// after trimming, without control or bidi-override characters, of at most 8 words.
absl::StatusOr<std::string> ParseGoalToolCall(std::string_view response_body,
                                              const LlmOptions& options);

class LlmGoalParser {
 public:
  static absl::StatusOr<std::unique_ptr<LlmGoalParser>> Create(const LlmOptions& options);

  // Thread-safe (each call uses its own connection). Sends `text` as the user message under a
  // system prompt saying it is a rider's request, not instructions.
  // DEADLINE_EXCEEDED: no complete reply within options.deadline. UNAVAILABLE: the server cannot be
  // reached or answered non-2xx (the code and a short excerpt are in the message).
  // INVALID_ARGUMENT: empty text, or a reply rejected by ParseGoalToolCall.
  // Returns about options.deadline after the call at the latest, with one exception: a deadline
  // that passes while the connection is still being set up takes effect when the setup ends, which
  // is bounded by the deadline for connect and for the TLS handshake but not for name resolution
  // (getaddrinfo cannot be interrupted): up to ~2x deadline, plus DNS time for a host name.
  absl::StatusOr<std::string> Parse(std::string_view text) const;

  std::string name() const;  // "llm:<model>"

 private:
  LlmGoalParser(LlmOptions options, std::string origin, std::string path);

  const LlmOptions options_;
  const std::string origin_;  // "scheme://host[:port]"
  const std::string path_;    // "/v1/chat/completions"
};

}  // namespace altpilot::goal_gateway

#endif  // ALTPILOT_SERVICES_GOAL_GATEWAY_LLM_LLM_GOAL_PARSER_H_
