#ifndef ALTPILOT_COMMON_MCAP_MCAP_H_
#define ALTPILOT_COMMON_MCAP_MCAP_H_

#include <cstdint>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

// MCAP (https://mcap.dev/spec, format version 0), the open container of Foxglove and ROS 2: a
// writer that chunks messages with zstd, writes a message index per channel after each chunk and
// a summary section (schemas, channels, chunk / attachment / metadata indexes, statistics) with
// summary offsets and CRCs, so readers can seek; and a streaming reader that checks what a
// hostile file could get wrong (record lengths, chunk sizes, CRCs) and answers with a status.
namespace altpilot::mcap {

struct Schema {
  uint16_t id = 0;
  std::string name, encoding;  // e.g. "foxglove.PointCloud", "protobuf"
  std::string data;            // for protobuf: a serialized google.protobuf.FileDescriptorSet
};

struct Channel {
  uint16_t id = 0, schema_id = 0;
  std::string topic, message_encoding;  // e.g. "/lidar", "protobuf"
  std::map<std::string, std::string> metadata;
};

struct Attachment {
  uint64_t log_time = 0, create_time = 0;
  std::string name, media_type, data;
};

struct WriterOptions {
  std::string profile;  // the MCAP profile ("" for protobuf without ROS)
  std::string library = "altpilot";
  size_t chunk_size = 4 << 20;  // a chunk is closed once its records reach this (bytes)
  int zstd_level = 3;           // 1 (fast) .. 19
};

// Not thread-safe. Every write after an error fails with that error; Close() must be called for a
// complete file (the destructor closes a writer that was not, ignoring errors).
class Writer {
 public:
  static absl::StatusOr<std::unique_ptr<Writer>> Open(const std::string& path, WriterOptions options = {});
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Ids start at 1 (schema id 0 means "no schema").
  absl::StatusOr<uint16_t> AddSchema(const std::string& name, const std::string& encoding, const std::string& data);
  absl::StatusOr<uint16_t> AddChannel(uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                                      const std::map<std::string, std::string>& metadata = {});
  // Times in nanoseconds; messages should come in log-time order (the summary records the span).
  absl::Status Write(uint16_t channel_id, uint64_t log_time, uint64_t publish_time, std::string_view data);
  absl::Status Attach(const Attachment& attachment);
  absl::Status AddMetadata(const std::string& name, const std::map<std::string, std::string>& metadata);
  absl::Status Close();

  uint64_t message_count() const { return message_count_; }

 private:
  Writer() = default;
  absl::Status Emit(std::string_view bytes);  // to the file, into the data section's CRC
  absl::Status FlushChunk();

  WriterOptions options_;
  FILE* file_ = nullptr;
  std::string path_;
  absl::Status error_;
  bool closed_ = false;
  uint64_t offset_ = 0;
  uint32_t data_crc_ = 0;
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  // The open chunk: its records, and per channel (log_time, offset in the records).
  std::string chunk_;
  std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> chunk_index_;
  uint64_t chunk_start_ = 0, chunk_end_ = 0;
  std::string chunk_indexes_;       // Chunk Index records for the summary
  std::string attachment_indexes_;  // Attachment Index records
  std::string metadata_indexes_;    // Metadata Index records
  std::map<uint16_t, uint32_t> sequence_;
  std::map<uint16_t, uint64_t> channel_counts_;
  uint64_t message_count_ = 0, message_start_ = 0, message_end_ = 0;
  uint32_t chunk_count_ = 0, attachment_count_ = 0, metadata_count_ = 0;
};

struct Message {
  uint16_t channel_id = 0;
  uint32_t sequence = 0;
  uint64_t log_time = 0, publish_time = 0;
  std::string_view data;  // valid during the callback only
};

struct ReaderLimits {
  uint64_t max_record_bytes = uint64_t{1} << 32;        // one record (a chunk) at most, compressed (4 GiB)
  uint64_t max_uncompressed_chunk = uint64_t{1} << 30;  // a chunk's records at most (1 GiB)
};

// What a streaming pass found, besides the messages: every schema, channel, attachment and
// metadata record of the data section, and whether the summary section and footer were present.
struct FileInfo {
  std::map<uint16_t, Schema> schemas;
  std::map<uint16_t, Channel> channels;
  std::vector<Attachment> attachments;
  std::vector<std::pair<std::string, std::map<std::string, std::string>>> metadata;
  std::string profile, library;
  uint64_t message_count = 0;
  uint32_t chunk_count = 0;
  bool have_summary = false;
};

// Reads `path` from start to end, calling `on_message` for every message in file order (a
// non-OK status from it stops the pass and is returned). INVALID_ARGUMENT / DATA_LOSS naming the
// byte offset for a file that is not MCAP, truncated, or fails a length or CRC check; messages
// on channels never defined are an error. Memory: one chunk at a time.
absl::StatusOr<FileInfo> ReadFile(const std::string& path,
                                  const std::function<absl::Status(const Message&)>& on_message,
                                  ReaderLimits limits = {});

}  // namespace altpilot::mcap

#endif  // ALTPILOT_COMMON_MCAP_MCAP_H_
