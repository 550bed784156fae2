#include "services/goal_gateway/goal_text_parser.h"

#include <gtest/gtest.h>

#include "services/goal_gateway/llm/testing/fake_chat_server.h"

namespace altpilot::goal_gateway {
namespace {

using testing::FakeChatServer;
using testing::Reply;
using testing::ToolCallCompletion;

class GoalTextParserTest : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(server_.Start()); }
  std::unique_ptr<GoalTextParser> Parser(std::chrono::milliseconds deadline = std::chrono::milliseconds(2000)) {
    LlmOptions o;
    o.base_url = server_.base_url();
    o.model = "test-model";
    o.deadline = deadline;
    auto p = GoalTextParser::Create({}, o);
    EXPECT_TRUE(p.ok()) << p.status();
    return p.ok() ? std::move(*p) : nullptr;
  }
  FakeChatServer server_;
};

TEST_F(GoalTextParserTest, TheModelsGoalCallIsUsed) {
  server_.set_reply(Reply{200, ToolCallCompletion("goal", R"({"description": "place to sit"})")});
  auto r = Parser()->Parse("my legs hurt, I need a break");
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(r->description, "place to sit");
  EXPECT_EQ(r->backend, "llm:test-model");
  EXPECT_EQ(server_.received().size(), 1u);
}

TEST_F(GoalTextParserTest, AnythingButOneValidGoalCallFallsBackToTheOfflineParser) {
  auto parser = Parser(std::chrono::milliseconds(300));
  const std::vector<std::pair<Reply, std::string>> cases = {
      {Reply{200, ToolCallCompletion("delete_landmark", R"({"id": "lm_1"})")}, "rejected"},
      {Reply{200, ToolCallCompletion("goal", R"({"description": "atm", "x": 1e9})")}, "rejected"},
      {Reply{200, "I think you want an ATM!"}, "rejected"},
      {Reply{500, "{}"}, "unavailable"},
      {Reply{200, ToolCallCompletion("goal", R"({"description": "atm"})"), std::chrono::milliseconds(3000)}, "timed out"},
  };
  for (const auto& [reply, why] : cases) {
    server_.set_reply(reply);
    auto r = parser->Parse("I need to take out some cash");
    ASSERT_TRUE(r.ok()) << r.status();
    EXPECT_EQ(r->description, "atm") << why;  // the offline parser's answer
    EXPECT_EQ(r->backend.rfind("offline (llm:test-model " + why, 0), 0u) << r->backend;
  }
  server_.Stop();
  auto r = parser->Parse("I need to take out some cash");
  ASSERT_TRUE(r.ok());
  EXPECT_NE(r->backend.find("unavailable"), std::string::npos) << r->backend;
}

TEST_F(GoalTextParserTest, TheModelIsAskedFirstSoItCanReadWhatTheLexiconCannot) {
  auto parser = Parser(std::chrono::milliseconds(500));
  server_.set_reply(Reply{200, ToolCallCompletion("goal", R"({"description": "bench"})")});
  auto r = parser->Parse("take me there");  // no place, no need: the offline parser refuses it
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(r->description, "bench");
  server_.set_reply(Reply{500, "{}"});
  EXPECT_EQ(parser->Parse("take me there").status().code(), absl::StatusCode::kInvalidArgument);
}

TEST_F(GoalTextParserTest, BadTextIsRefusedBeforeAnythingIsSent) {
  auto parser = Parser();
  EXPECT_EQ(parser->Parse("   ").status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(parser->Parse(std::string(1000, 'x')).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_TRUE(server_.received().empty());
}

}  // namespace
}  // namespace altpilot::goal_gateway
