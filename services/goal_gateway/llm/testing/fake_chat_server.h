#ifndef ALTPILOT_SERVICES_GOAL_GATEWAY_LLM_TESTING_FAKE_CHAT_SERVER_H_
#define ALTPILOT_SERVICES_GOAL_GATEWAY_LLM_TESTING_FAKE_CHAT_SERVER_H_

#include <httplib.h>

#include <chrono>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/synchronization/mutex.h"
#include "absl/synchronization/notification.h"

// A scripted OpenAI-compatible server for tests: POST /v1/chat/completions on 127.0.0.1 at a free
// port answers every request with the current Reply and records what it received.
namespace altpilot::goal_gateway::testing {

struct Reply {
  int status = 200;
  std::string body{};
  std::chrono::milliseconds delay{0};  // before answering (a slow model)
  // Stream the body a byte per trickle_interval (chunked), so that no single read ever times out.
  bool trickle = false;
  std::chrono::milliseconds trickle_interval{50};
};

struct ReceivedRequest {
  std::string body{};
  std::string authorization{};  // "" when the header was absent
};

class FakeChatServer {
 public:
  FakeChatServer();
  ~FakeChatServer();  // Stop()s
  FakeChatServer(const FakeChatServer&) = delete;
  FakeChatServer& operator=(const FakeChatServer&) = delete;

  // Binds 127.0.0.1 to a free port and serves on a thread; false if it could not.
  bool Start();
  // Wakes any handler still delaying or trickling, then stops and joins. Idempotent.
  void Stop();

  void set_reply(Reply reply);
  // Requests whose Content-Length is above this get 413 without the body being read.
  void set_payload_max_length(size_t bytes) { server_.set_payload_max_length(bytes); }
  int port() const { return port_; }
  std::string base_url() const;  // "http://127.0.0.1:<port>/v1"
  std::vector<ReceivedRequest> received() const;

 private:
  void Handle(const httplib::Request& request, httplib::Response& response);

  httplib::Server server_;
  std::thread thread_;
  int port_ = -1;
  absl::Notification stopping_;
  mutable absl::Mutex mutex_;
  Reply reply_ ABSL_GUARDED_BY(mutex_);
  std::vector<ReceivedRequest> received_ ABSL_GUARDED_BY(mutex_);
};

// A chat.completion body whose message carries `tool_calls` (a JSON array) and `content` (JSON).
std::string ChatCompletion(std::string_view tool_calls_json,
                           std::string_view content_json = "null");
// A chat.completion body with one function call to `name` with `arguments` (the JSON text the
// model produced, sent as a JSON string as OpenAI does).
std::string ToolCallCompletion(std::string_view name, std::string_view arguments);

}  // namespace altpilot::goal_gateway::testing

#endif  // ALTPILOT_SERVICES_GOAL_GATEWAY_LLM_TESTING_FAKE_CHAT_SERVER_H_
