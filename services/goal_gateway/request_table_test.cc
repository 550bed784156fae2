#include "services/goal_gateway/request_table.h"

#include <gtest/gtest.h>

namespace altpilot::goal_gateway {
namespace {

TEST(RequestTable, ParsesRowsAndTheTagsTheirKindsImportAs) {
  auto t = ParseRequestTable(
      "# a comment\n"
      "take me somewhere I can sit\tneed\tamenity=bench;leisure=picnic_table\n"
      "\n"
      "loo\tterse\tamenity=toilets\r\n"
      "somewhere odd\tplace\tamenity=bench;made_up=thing\n");
  ASSERT_TRUE(t.ok()) << t.status();
  ASSERT_EQ(t->size(), 3u);
  EXPECT_EQ((*t)[0].line, 2);
  EXPECT_EQ((*t)[0].request_class, "need");
  EXPECT_EQ((*t)[0].kinds.size(), 2u);
  EXPECT_TRUE((*t)[0].accepted_tags.count("bench"));
  EXPECT_TRUE((*t)[0].accepted_tags.count("picnic table"));
  EXPECT_EQ((*t)[1].text, "loo");
  EXPECT_EQ((*t)[1].line, 4);
  ASSERT_EQ((*t)[2].unmapped_kinds.size(), 1u);
  EXPECT_EQ((*t)[2].unmapped_kinds[0], "made_up=thing");
}

TEST(RequestTable, AMalformedRowNamesItsLine) {
  for (const char* bad : {"a\tneed\n", "a\tneed\tx\n", "\tneed\tamenity=bench\n", "a\tweird\tamenity=bench\n",
                          "a\tneed\t=bench\n", "a\tneed\t;\n", "caf\xC3\tneed\tamenity=cafe\n"}) {
    auto t = ParseRequestTable(std::string("ok\tneed\tamenity=bench\n") + bad);
    ASSERT_FALSE(t.ok()) << bad;
    EXPECT_EQ(t.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_NE(t.status().message().find("line 2"), std::string::npos) << t.status();
  }
  EXPECT_FALSE(ParseRequestTable(std::string(kMaxRequestTableBytes + 1, 'a')).ok());
  EXPECT_EQ(LoadRequestTable("/nonexistent/table.tsv").status().code(), absl::StatusCode::kNotFound);
}

TEST(RequestTable, JudgesTheTopAndTheFirstThreeCandidates) {
  auto t = ParseRequestTable("sit\tneed\tamenity=bench\n");
  ASSERT_TRUE(t.ok());
  const TableRequest& q = (*t)[0];
  const auto candidate = [](const std::string& tag) {
    Candidate c;
    c.landmark.tag = tag;
    return c;
  };
  Resolution r;
  r.landmark = candidate("cafe");
  r.candidates = {candidate("cafe"), candidate("pub"), candidate("bench"), candidate("bench")};
  Judgement j = Judge(q, r);
  EXPECT_FALSE(j.top1);
  EXPECT_TRUE(j.top3);
  r.candidates = {candidate("cafe"), candidate("pub"), candidate("bar"), candidate("bench")};
  EXPECT_FALSE(Judge(q, r).top3);
  r.landmark = candidate("bench");
  EXPECT_TRUE(Judge(q, r).top1);
  j = Judge(q, absl::NotFoundError("no landmark matches"));
  EXPECT_TRUE(j.not_found);
  EXPECT_FALSE(j.top3);
  AccuracyReport report;
  report.Add(q, Judge(q, r));
  report.Add(q, j);
  EXPECT_EQ(report.all.n, 2);
  EXPECT_EQ(report.all.top1, 1);
  EXPECT_EQ(report.by_class["need"].not_found, 1);
}

}  // namespace
}  // namespace altpilot::goal_gateway
