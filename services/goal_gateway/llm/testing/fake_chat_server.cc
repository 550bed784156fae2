#include "services/goal_gateway/llm/testing/fake_chat_server.h"

#include <memory>
#include <utility>

#include <nlohmann/json.hpp>

#include "absl/strings/str_cat.h"
#include "absl/time/time.h"

namespace altpilot::goal_gateway::testing {

FakeChatServer::FakeChatServer() {
  server_.Post("/v1/chat/completions",
               [this](const httplib::Request& request, httplib::Response& response) {
                 Handle(request, response);
               });
}

FakeChatServer::~FakeChatServer() { Stop(); }

bool FakeChatServer::Start() {
  port_ = server_.bind_to_any_port("127.0.0.1");
  if (port_ <= 0) return false;
  thread_ = std::thread([this] { server_.listen_after_bind(); });
  // httplib 0.11.4 has no wait_until_ready(): poll for up to 5 s.
  for (int i = 0; i < 5000 && !server_.is_running(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return server_.is_running();
}

void FakeChatServer::Stop() {
  if (!stopping_.HasBeenNotified()) stopping_.Notify();
  server_.stop();
  if (thread_.joinable()) thread_.join();
}

void FakeChatServer::set_reply(Reply reply) {
  absl::MutexLock lock(&mutex_);
  reply_ = std::move(reply);
}

std::string FakeChatServer::base_url() const {
  return absl::StrCat("http://127.0.0.1:", port_, "/v1");
}

std::vector<ReceivedRequest> FakeChatServer::received() const {
  absl::MutexLock lock(&mutex_);
  return received_;
}

void FakeChatServer::Handle(const httplib::Request& request, httplib::Response& response) {
  Reply reply;
  {
    absl::MutexLock lock(&mutex_);
    received_.push_back(
        {.body = request.body, .authorization = request.get_header_value("Authorization")});
    reply = reply_;
  }
  if (reply.delay > std::chrono::milliseconds::zero() &&
      stopping_.WaitForNotificationWithTimeout(absl::FromChrono(reply.delay))) {
    return;
  }
  response.status = reply.status;
  if (!reply.trickle) {
    response.set_content(reply.body, "application/json");
    return;
  }
  auto body = std::make_shared<std::string>(std::move(reply.body));
  response.set_chunked_content_provider(
      "application/json",
      [this, body, interval = reply.trickle_interval](size_t offset, httplib::DataSink& sink) {
        if (stopping_.WaitForNotificationWithTimeout(absl::FromChrono(interval))) return false;
        if (offset >= body->size()) {
          sink.done();
          return true;
        }
        return sink.write(body->data() + offset, 1);
      });
}

std::string ChatCompletion(std::string_view tool_calls_json, std::string_view content_json) {
  return std::string(R"({"id":"chatcmpl-1","object":"chat.completion","created":1,)") +
         R"("model":"test-model","choices":[{"index":0,"finish_reason":"tool_calls",)" +
         R"("message":{"role":"assistant","content":)" + std::string(content_json) +
         R"(,"tool_calls":)" + std::string(tool_calls_json) + "}}]}";
}

std::string ToolCallCompletion(std::string_view name, std::string_view arguments) {
  const nlohmann::json call = {
      {"id", "call_1"},
      {"type", "function"},
      {"function", {{"name", std::string(name)}, {"arguments", std::string(arguments)}}}};
  return ChatCompletion(nlohmann::json::array({call}).dump());
}

}  // namespace altpilot::goal_gateway::testing
