#include "common/mcap/mcap.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace altpilot::mcap {
namespace {

std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "/mcap_test_" + std::to_string(::getpid()) + "_" + name + ".mcap";
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void WriteAll(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << bytes;
}

struct Seen {
  uint16_t channel;
  uint64_t time;
  std::string data;
};

absl::StatusOr<FileInfo> ReadSeen(const std::string& path, std::vector<Seen>* seen, ReaderLimits limits = {}) {
  return ReadFile(
      path,
      [&](const Message& m) {
        seen->push_back({m.channel_id, m.log_time, std::string(m.data)});
        return absl::OkStatus();
      },
      limits);
}

// A file with two channels over several chunks, an attachment and a metadata record.
std::string WriteSample(const std::string& name, size_t chunk_size = 64) {
  const std::string path = TempPath(name);
  WriterOptions o;
  o.chunk_size = chunk_size;
  auto w = Writer::Open(path, o);
  EXPECT_TRUE(w.ok()) << w.status();
  const uint16_t schema = *(*w)->AddSchema("test.Thing", "protobuf", std::string("\x0a\x03\x61\x62\x63", 5));
  const uint16_t a = *(*w)->AddChannel(schema, "/a", "protobuf", {{"k", "v"}});
  const uint16_t b = *(*w)->AddChannel(0, "/b", "json");
  for (int i = 0; i < 50; ++i) {
    EXPECT_TRUE((*w)->Write(a, 1000 + i, 1000 + i, "a" + std::to_string(i)).ok());
    if (i % 5 == 0) {
      EXPECT_TRUE((*w)->Write(b, 1000 + i, 1000 + i, "{\"i\":" + std::to_string(i) + "}").ok());
    }
  }
  EXPECT_TRUE((*w)->Attach({5, 6, "map.osm", "application/xml", std::string(1000, 'x')}).ok());
  EXPECT_TRUE((*w)->AddMetadata("run", {{"seed", "7"}}).ok());
  EXPECT_TRUE((*w)->Close().ok());
  return path;
}

TEST(McapTest, WhatIsWrittenIsReadBackInOrderWithEverySideRecord) {
  const std::string path = WriteSample("roundtrip");
  std::vector<Seen> seen;
  auto info = ReadSeen(path, &seen);
  ASSERT_TRUE(info.ok()) << info.status();
  ASSERT_EQ(seen.size(), 60u);
  EXPECT_EQ(seen[0].data, "a0");
  EXPECT_EQ(seen[1].data, "{\"i\":0}");
  EXPECT_EQ(seen.back().data, "a49");
  EXPECT_EQ(info->message_count, 60u);
  EXPECT_GT(info->chunk_count, 5u);  // 64-byte chunks
  ASSERT_EQ(info->schemas.size(), 1u);
  EXPECT_EQ(info->schemas.at(1).name, "test.Thing");
  ASSERT_EQ(info->channels.size(), 2u);
  EXPECT_EQ(info->channels.at(1).metadata.at("k"), "v");
  EXPECT_EQ(info->channels.at(2).schema_id, 0);
  ASSERT_EQ(info->attachments.size(), 1u);
  EXPECT_EQ(info->attachments[0].data, std::string(1000, 'x'));
  ASSERT_EQ(info->metadata.size(), 1u);
  EXPECT_EQ(info->metadata[0].second.at("seed"), "7");
  EXPECT_TRUE(info->have_summary);
  const std::string bytes = ReadAll(path);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89MCAP0\r\n", 8));
  EXPECT_EQ(bytes.substr(bytes.size() - 8), std::string("\x89MCAP0\r\n", 8));
}

TEST(McapTest, ACorruptedByteInAChunkIsDataLoss) {
  const std::string path = WriteSample("corrupt", 1 << 20);  // one chunk
  std::string bytes = ReadAll(path);
  // The chunk's zstd frame sits after the header and the schema/channel records: flip a byte in
  // the middle of the file (inside the compressed records or the attachment).
  const size_t at = bytes.find("zstd");
  ASSERT_NE(at, std::string::npos);
  bytes[at + 30] ^= 0x5a;
  WriteAll(path, bytes);
  std::vector<Seen> seen;
  auto info = ReadSeen(path, &seen);
  ASSERT_FALSE(info.ok());
  EXPECT_EQ(info.status().code(), absl::StatusCode::kDataLoss) << info.status();
}

TEST(McapTest, ATruncatedFileSaysWhereItEnds) {
  const std::string path = WriteSample("truncated");
  const std::string bytes = ReadAll(path);
  for (size_t keep : {size_t{0}, size_t{5}, size_t{8}, size_t{20}, bytes.size() / 2, bytes.size() - 9}) {
    WriteAll(path, bytes.substr(0, keep));
    std::vector<Seen> seen;
    auto info = ReadSeen(path, &seen);
    EXPECT_FALSE(info.ok()) << "kept " << keep << " bytes";
  }
}

TEST(McapTest, AHostileLengthIsRefusedBeforeAnythingIsAllocated) {
  const std::string path = TempPath("hostile");
  std::string bytes("\x89MCAP0\r\n", 8);
  bytes.push_back(0x06);  // a chunk claiming 2^60 bytes
  for (int i = 0; i < 8; ++i) bytes.push_back(i == 7 ? 0x10 : 0);
  bytes += std::string(64, '\0');
  WriteAll(path, bytes);
  std::vector<Seen> seen;
  auto info = ReadSeen(path, &seen);
  ASSERT_FALSE(info.ok());
  EXPECT_EQ(info.status().code(), absl::StatusCode::kDataLoss);
  EXPECT_NE(info.status().message().find("claims"), std::string::npos) << info.status();

  // A chunk whose uncompressed size is over the reader's limit.
  const std::string big = WriteSample("limit", 1 << 20);
  ReaderLimits tight;
  tight.max_uncompressed_chunk = 100;
  auto limited = ReadSeen(big, &seen, tight);
  ASSERT_FALSE(limited.ok());
  EXPECT_EQ(limited.status().code(), absl::StatusCode::kResourceExhausted);
}

TEST(McapTest, NotMcapAndMissingFilesAreClearErrors) {
  const std::string path = TempPath("notmcap");
  WriteAll(path, "<osm version=\"0.6\"></osm>");
  std::vector<Seen> seen;
  EXPECT_EQ(ReadSeen(path, &seen).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(ReadSeen(TempPath("absent"), &seen).status().code(), absl::StatusCode::kNotFound);
}

TEST(McapTest, TheWriterRefusesUnknownIdsAndWritesAfterClose) {
  const std::string path = TempPath("misuse");
  auto w = Writer::Open(path);
  ASSERT_TRUE(w.ok());
  EXPECT_EQ((*w)->Write(3, 0, 0, "x").code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ((*w)->AddChannel(9, "/x", "json").status().code(), absl::StatusCode::kInvalidArgument);
  ASSERT_TRUE((*w)->Close().ok());
  EXPECT_EQ((*w)->AddSchema("a", "b", "c").status().code(), absl::StatusCode::kFailedPrecondition);
  std::vector<Seen> seen;
  auto info = ReadSeen(path, &seen);  // an empty recording is still a valid file
  ASSERT_TRUE(info.ok()) << info.status();
  EXPECT_EQ(info->message_count, 0u);
  EXPECT_FALSE(Writer::Open("/nonexistent-dir/x.mcap").ok());
}

}  // namespace
}  // namespace altpilot::mcap
