#include "common/mcap/mcap.h"

#include <zlib.h>
#include <zstd.h>

#include <algorithm>
#include <cstring>
#include <utility>

#include "absl/strings/str_cat.h"

namespace altpilot::mcap {
namespace {

constexpr char kMagic[] = "\x89MCAP0\r\n";
constexpr size_t kMagicSize = 8;

enum Op : uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

uint32_t Crc(uint32_t crc, std::string_view bytes) {
  // zlib's crc32 takes a uInt length: feed large buffers in pieces.
  while (!bytes.empty()) {
    const size_t n = std::min<size_t>(bytes.size(), 1u << 30);
    crc = static_cast<uint32_t>(crc32(crc, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(n)));
    bytes.remove_prefix(n);
  }
  return crc;
}

// Little-endian encoding of the spec's primitive types.
void PutU8(std::string* out, uint8_t v) { out->push_back(static_cast<char>(v)); }
template <typename T>
void PutLe(std::string* out, T v) {
  for (size_t i = 0; i < sizeof(T); ++i)
    out->push_back(static_cast<char>((static_cast<uint64_t>(v) >> (8 * i)) & 0xff));
}
void PutString(std::string* out, std::string_view s) {
  PutLe<uint32_t>(out, static_cast<uint32_t>(s.size()));
  out->append(s);
}
void PutMap(std::string* out, const std::map<std::string, std::string>& m) {
  std::string body;
  for (const auto& [k, v] : m) PutString(&body, k), PutString(&body, v);
  PutLe<uint32_t>(out, static_cast<uint32_t>(body.size()));
  out->append(body);
}
void PutRecord(std::string* out, uint8_t op, std::string_view content) {
  PutU8(out, op);
  PutLe<uint64_t>(out, content.size());
  out->append(content);
}

std::string SchemaContent(const Schema& s) {
  std::string c;
  PutLe<uint16_t>(&c, s.id);
  PutString(&c, s.name);
  PutString(&c, s.encoding);
  PutString(&c, s.data);  // uint32 length-prefixed bytes: the same layout as a string
  return c;
}

std::string ChannelContent(const Channel& ch) {
  std::string c;
  PutLe<uint16_t>(&c, ch.id);
  PutLe<uint16_t>(&c, ch.schema_id);
  PutString(&c, ch.topic);
  PutString(&c, ch.message_encoding);
  PutMap(&c, ch.metadata);
  return c;
}

// Bounds-checked little-endian reads over one record's content.
class Cursor {
 public:
  explicit Cursor(std::string_view data) : data_(data) {}
  template <typename T>
  bool Le(T* v) {
    if (data_.size() < sizeof(T)) return false;
    uint64_t x = 0;
    for (size_t i = 0; i < sizeof(T); ++i) x |= static_cast<uint64_t>(static_cast<uint8_t>(data_[i])) << (8 * i);
    *v = static_cast<T>(x);
    data_.remove_prefix(sizeof(T));
    return true;
  }
  bool Bytes(uint64_t n, std::string_view* out) {
    if (data_.size() < n) return false;
    *out = data_.substr(0, n);
    data_.remove_prefix(n);
    return true;
  }
  bool String(std::string* out) {
    uint32_t n = 0;
    std::string_view v;
    if (!Le(&n) || !Bytes(n, &v)) return false;
    out->assign(v);
    return true;
  }
  bool Map(std::map<std::string, std::string>* out) {
    uint32_t n = 0;
    std::string_view body;
    if (!Le(&n) || !Bytes(n, &body)) return false;
    Cursor c(body);
    while (!c.empty()) {
      std::string k, v;
      if (!c.String(&k) || !c.String(&v)) return false;
      (*out)[k] = v;
    }
    return true;
  }
  std::string_view rest() const { return data_; }
  bool empty() const { return data_.empty(); }

 private:
  std::string_view data_;
};

}  // namespace

// ------------------------------------------------------------------------------------------ Writer

absl::StatusOr<std::unique_ptr<Writer>> Writer::Open(const std::string& path, WriterOptions options) {
  if (options.zstd_level < 1 || options.zstd_level > 19) {
    return absl::InvalidArgumentError(absl::StrCat("mcap: zstd level ", options.zstd_level, " not in [1, 19]"));
  }
  if (options.chunk_size == 0) return absl::InvalidArgumentError("mcap: chunk size must be > 0");
  FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr)
    return absl::PermissionDeniedError(absl::StrCat("mcap: cannot create ", path, ": ", std::strerror(errno)));
  std::unique_ptr<Writer> w(new Writer());
  w->options_ = std::move(options);
  w->file_ = f;
  w->path_ = path;
  std::string head(kMagic, kMagicSize);
  std::string header;
  PutString(&header, w->options_.profile);
  PutString(&header, w->options_.library);
  PutRecord(&head, kHeader, header);
  if (absl::Status s = w->Emit(head); !s.ok()) return s;
  return w;
}

Writer::~Writer() {
  if (!closed_ && file_ != nullptr) (void)Close();
}

absl::Status Writer::Emit(std::string_view bytes) {
  if (!error_.ok()) return error_;
  if (bytes.empty()) return absl::OkStatus();
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) {
    error_ = absl::DataLossError(absl::StrCat("mcap: writing ", path_, " failed: ", std::strerror(errno)));
    return error_;
  }
  offset_ += bytes.size();
  data_crc_ = Crc(data_crc_, bytes);
  return absl::OkStatus();
}

absl::StatusOr<uint16_t> Writer::AddSchema(const std::string& name, const std::string& encoding,
                                           const std::string& data) {
  if (closed_) return absl::FailedPreconditionError("mcap: writer is closed");
  if (schemas_.size() >= 65535) return absl::ResourceExhaustedError("mcap: at most 65535 schemas");
  Schema s{static_cast<uint16_t>(schemas_.size() + 1), name, encoding, data};
  std::string rec;
  PutRecord(&rec, kSchema, SchemaContent(s));
  if (absl::Status st = Emit(rec); !st.ok()) return st;
  schemas_.push_back(std::move(s));
  return schemas_.back().id;
}

absl::StatusOr<uint16_t> Writer::AddChannel(uint16_t schema_id, const std::string& topic,
                                            const std::string& message_encoding,
                                            const std::map<std::string, std::string>& metadata) {
  if (closed_) return absl::FailedPreconditionError("mcap: writer is closed");
  if (schema_id > schemas_.size()) return absl::InvalidArgumentError(absl::StrCat("mcap: no schema ", schema_id));
  if (channels_.size() >= 65535) return absl::ResourceExhaustedError("mcap: at most 65535 channels");
  Channel ch{static_cast<uint16_t>(channels_.size() + 1), schema_id, topic, message_encoding, metadata};
  std::string rec;
  PutRecord(&rec, kChannel, ChannelContent(ch));
  if (absl::Status st = Emit(rec); !st.ok()) return st;
  channels_.push_back(std::move(ch));
  return channels_.back().id;
}

absl::Status Writer::Write(uint16_t channel_id, uint64_t log_time, uint64_t publish_time, std::string_view data) {
  if (closed_) return absl::FailedPreconditionError("mcap: writer is closed");
  if (!error_.ok()) return error_;
  if (channel_id == 0 || channel_id > channels_.size()) {
    return absl::InvalidArgumentError(absl::StrCat("mcap: no channel ", channel_id));
  }
  std::string content;
  content.reserve(22 + data.size());
  PutLe<uint16_t>(&content, channel_id);
  PutLe<uint32_t>(&content, sequence_[channel_id]++);
  PutLe<uint64_t>(&content, log_time);
  PutLe<uint64_t>(&content, publish_time);
  content.append(data);
  if (chunk_.empty()) chunk_start_ = chunk_end_ = log_time;
  chunk_start_ = std::min(chunk_start_, log_time);
  chunk_end_ = std::max(chunk_end_, log_time);
  chunk_index_[channel_id].emplace_back(log_time, chunk_.size());
  PutRecord(&chunk_, kMessage, content);
  if (message_count_ == 0) message_start_ = message_end_ = log_time;
  message_start_ = std::min(message_start_, log_time);
  message_end_ = std::max(message_end_, log_time);
  ++message_count_;
  ++channel_counts_[channel_id];
  if (chunk_.size() >= options_.chunk_size) return FlushChunk();
  return absl::OkStatus();
}

absl::Status Writer::FlushChunk() {
  if (chunk_.empty()) return absl::OkStatus();
  std::string compressed(ZSTD_compressBound(chunk_.size()), '\0');
  const size_t n =
      ZSTD_compress(compressed.data(), compressed.size(), chunk_.data(), chunk_.size(), options_.zstd_level);
  if (ZSTD_isError(n)) {
    error_ = absl::InternalError(absl::StrCat("mcap: zstd: ", ZSTD_getErrorName(n)));
    return error_;
  }
  compressed.resize(n);
  std::string content;
  PutLe<uint64_t>(&content, chunk_start_);
  PutLe<uint64_t>(&content, chunk_end_);
  PutLe<uint64_t>(&content, chunk_.size());
  PutLe<uint32_t>(&content, Crc(0, chunk_));
  PutString(&content, "zstd");
  PutLe<uint64_t>(&content, compressed.size());
  content.append(compressed);
  std::string rec;
  PutRecord(&rec, kChunk, content);
  const uint64_t chunk_offset = offset_;
  if (absl::Status s = Emit(rec); !s.ok()) return s;
  const uint64_t chunk_length = rec.size();
  // One Message Index per channel of the chunk, right after it.
  std::map<uint16_t, uint64_t> index_offsets;
  const uint64_t indexes_start = offset_;
  for (const auto& [channel, entries] : chunk_index_) {
    std::string c;
    PutLe<uint16_t>(&c, channel);
    PutLe<uint32_t>(&c, static_cast<uint32_t>(entries.size() * 16));
    for (const auto& [time, off] : entries) PutLe<uint64_t>(&c, time), PutLe<uint64_t>(&c, off);
    std::string r;
    PutRecord(&r, kMessageIndex, c);
    index_offsets[channel] = offset_;
    if (absl::Status s = Emit(r); !s.ok()) return s;
  }
  std::string ci;
  PutLe<uint64_t>(&ci, chunk_start_);
  PutLe<uint64_t>(&ci, chunk_end_);
  PutLe<uint64_t>(&ci, chunk_offset);
  PutLe<uint64_t>(&ci, chunk_length);
  std::string offsets;
  for (const auto& [channel, off] : index_offsets) PutLe<uint16_t>(&offsets, channel), PutLe<uint64_t>(&offsets, off);
  PutLe<uint32_t>(&ci, static_cast<uint32_t>(offsets.size()));
  ci.append(offsets);
  PutLe<uint64_t>(&ci, offset_ - indexes_start);
  PutString(&ci, "zstd");
  PutLe<uint64_t>(&ci, compressed.size());
  PutLe<uint64_t>(&ci, chunk_.size());
  PutRecord(&chunk_indexes_, kChunkIndex, ci);
  ++chunk_count_;
  chunk_.clear();
  chunk_index_.clear();
  return absl::OkStatus();
}

absl::Status Writer::Attach(const Attachment& a) {
  if (closed_) return absl::FailedPreconditionError("mcap: writer is closed");
  std::string c;
  PutLe<uint64_t>(&c, a.log_time);
  PutLe<uint64_t>(&c, a.create_time);
  PutString(&c, a.name);
  PutString(&c, a.media_type);
  PutLe<uint64_t>(&c, a.data.size());
  c.append(a.data);
  PutLe<uint32_t>(&c, Crc(0, c));
  std::string rec;
  PutRecord(&rec, kAttachment, c);
  const uint64_t at = offset_;
  if (absl::Status s = Emit(rec); !s.ok()) return s;
  std::string idx;
  PutLe<uint64_t>(&idx, at);
  PutLe<uint64_t>(&idx, rec.size());
  PutLe<uint64_t>(&idx, a.log_time);
  PutLe<uint64_t>(&idx, a.create_time);
  PutLe<uint64_t>(&idx, a.data.size());
  PutString(&idx, a.name);
  PutString(&idx, a.media_type);
  PutRecord(&attachment_indexes_, kAttachmentIndex, idx);
  ++attachment_count_;
  return absl::OkStatus();
}

absl::Status Writer::AddMetadata(const std::string& name, const std::map<std::string, std::string>& metadata) {
  if (closed_) return absl::FailedPreconditionError("mcap: writer is closed");
  std::string c;
  PutString(&c, name);
  PutMap(&c, metadata);
  std::string rec;
  PutRecord(&rec, kMetadata, c);
  const uint64_t at = offset_;
  if (absl::Status s = Emit(rec); !s.ok()) return s;
  std::string idx;
  PutLe<uint64_t>(&idx, at);
  PutLe<uint64_t>(&idx, rec.size());
  PutString(&idx, name);
  PutRecord(&metadata_indexes_, kMetadataIndex, idx);
  ++metadata_count_;
  return absl::OkStatus();
}

absl::Status Writer::Close() {
  if (closed_) return error_;
  closed_ = true;
  absl::Status s = FlushChunk();
  if (s.ok()) {
    std::string end;
    std::string c;
    PutLe<uint32_t>(&c, data_crc_);
    PutRecord(&end, kDataEnd, c);
    s = Emit(end);
  }
  if (s.ok()) {
    // Summary: one group per record kind, then a Summary Offset per group, then the footer.
    const uint64_t summary_start = offset_;
    std::string summary;
    std::vector<std::tuple<uint8_t, uint64_t, uint64_t>> groups;
    auto group = [&](uint8_t op, const std::string& records) {
      if (records.empty()) return;
      groups.emplace_back(op, summary_start + summary.size(), records.size());
      summary.append(records);
    };
    std::string schemas, channels;
    for (const Schema& sc : schemas_) PutRecord(&schemas, kSchema, SchemaContent(sc));
    for (const Channel& ch : channels_) PutRecord(&channels, kChannel, ChannelContent(ch));
    group(kSchema, schemas);
    group(kChannel, channels);
    group(kChunkIndex, chunk_indexes_);
    group(kAttachmentIndex, attachment_indexes_);
    group(kMetadataIndex, metadata_indexes_);
    std::string st;
    PutLe<uint64_t>(&st, message_count_);
    PutLe<uint16_t>(&st, static_cast<uint16_t>(schemas_.size()));
    PutLe<uint32_t>(&st, static_cast<uint32_t>(channels_.size()));
    PutLe<uint32_t>(&st, attachment_count_);
    PutLe<uint32_t>(&st, metadata_count_);
    PutLe<uint32_t>(&st, chunk_count_);
    PutLe<uint64_t>(&st, message_start_);
    PutLe<uint64_t>(&st, message_end_);
    std::string counts;
    for (const auto& [channel, n] : channel_counts_) PutLe<uint16_t>(&counts, channel), PutLe<uint64_t>(&counts, n);
    PutLe<uint32_t>(&st, static_cast<uint32_t>(counts.size()));
    st.append(counts);
    std::string stats;
    PutRecord(&stats, kStatistics, st);
    group(kStatistics, stats);
    const uint64_t offsets_start = summary_start + summary.size();
    for (const auto& [op, start, length] : groups) {
      std::string o;
      PutU8(&o, op);
      PutLe<uint64_t>(&o, start);
      PutLe<uint64_t>(&o, length);
      PutRecord(&summary, kSummaryOffset, o);
    }
    // Footer: the CRC covers the summary through the footer's summary_offset_start field.
    PutU8(&summary, kFooter);
    PutLe<uint64_t>(&summary, 20);
    PutLe<uint64_t>(&summary, summary_start);
    PutLe<uint64_t>(&summary, offsets_start);
    PutLe<uint32_t>(&summary, Crc(0, summary));
    summary.append(kMagic, kMagicSize);
    s = Emit(summary);
  }
  if (std::fclose(file_) != 0 && s.ok()) {
    s = absl::DataLossError(absl::StrCat("mcap: closing ", path_, " failed: ", std::strerror(errno)));
  }
  file_ = nullptr;
  if (!s.ok()) error_ = s;
  return s;
}

// ------------------------------------------------------------------------------------------ Reader

namespace {

absl::Status Malformed(const char* what, uint64_t offset) {
  return absl::DataLossError(absl::StrCat("mcap: malformed ", what, " record at byte ", offset));
}

// Schema, Channel and Message records (the kinds a chunk may hold, and the data section outside
// chunks), into `info` / the callback.
absl::Status HandleRecord(uint8_t op, std::string_view content, uint64_t offset, FileInfo* info,
                          const std::function<absl::Status(const Message&)>& on_message) {
  Cursor c(content);
  switch (op) {
    case kSchema: {
      Schema s;
      std::string data;
      if (!c.Le(&s.id) || !c.String(&s.name) || !c.String(&s.encoding) || !c.String(&data)) {
        return Malformed("schema", offset);
      }
      if (s.id == 0) return absl::DataLossError(absl::StrCat("mcap: schema id 0 at byte ", offset));
      s.data = std::move(data);
      info->schemas[s.id] = std::move(s);
      return absl::OkStatus();
    }
    case kChannel: {
      Channel ch;
      if (!c.Le(&ch.id) || !c.Le(&ch.schema_id) || !c.String(&ch.topic) || !c.String(&ch.message_encoding) ||
          !c.Map(&ch.metadata)) {
        return Malformed("channel", offset);
      }
      if (ch.schema_id != 0 && info->schemas.count(ch.schema_id) == 0) {
        return absl::DataLossError(
            absl::StrCat("mcap: channel ", ch.id, " names unknown schema ", ch.schema_id, " at byte ", offset));
      }
      info->channels[ch.id] = std::move(ch);
      return absl::OkStatus();
    }
    case kMessage: {
      Message m;
      if (!c.Le(&m.channel_id) || !c.Le(&m.sequence) || !c.Le(&m.log_time) || !c.Le(&m.publish_time)) {
        return Malformed("message", offset);
      }
      if (info->channels.count(m.channel_id) == 0) {
        return absl::DataLossError(
            absl::StrCat("mcap: message on unknown channel ", m.channel_id, " at byte ", offset));
      }
      m.data = c.rest();
      ++info->message_count;
      return on_message(m);
    }
    default:
      return absl::OkStatus();  // other records are indexes: nothing a streaming pass needs
  }
}

}  // namespace

absl::StatusOr<FileInfo> ReadFile(const std::string& path,
                                  const std::function<absl::Status(const Message&)>& on_message, ReaderLimits limits) {
  std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (f == nullptr) return absl::NotFoundError(absl::StrCat("mcap: cannot open ", path, ": ", std::strerror(errno)));
  if (std::fseek(f.get(), 0, SEEK_END) != 0)
    return absl::InvalidArgumentError(absl::StrCat("mcap: ", path, " is not seekable"));
  const long end = std::ftell(f.get());
  if (end < 0) return absl::InvalidArgumentError(absl::StrCat("mcap: ", path, " is not seekable"));
  std::rewind(f.get());
  const uint64_t size = static_cast<uint64_t>(end);
  char magic[kMagicSize];
  if (size < kMagicSize || std::fread(magic, 1, kMagicSize, f.get()) != kMagicSize ||
      std::memcmp(magic, kMagic, kMagicSize) != 0) {
    return absl::InvalidArgumentError(absl::StrCat("mcap: ", path, " does not start with the MCAP magic"));
  }
  FileInfo info;
  uint64_t offset = kMagicSize;
  uint32_t crc = Crc(0, std::string_view(magic, kMagicSize));
  bool in_data = true;
  std::string content, records;
  while (true) {
    if (size - offset < 9) {
      return absl::DataLossError(
          absl::StrCat("mcap: ", path, " ends at byte ", size, " before its footer (truncated)"));
    }
    char head[9];
    if (std::fread(head, 1, 9, f.get()) != 9)
      return absl::DataLossError(absl::StrCat("mcap: read error at byte ", offset));
    Cursor hc(std::string_view(head, 9));
    uint8_t op = 0;
    uint64_t length = 0;
    hc.Le(&op);
    hc.Le(&length);
    if (length > size - offset - 9) {
      return absl::DataLossError(absl::StrCat("mcap: record at byte ", offset, " claims ", length,
                                              " bytes; the file has ", size - offset - 9, " left (truncated)"));
    }
    if (length > limits.max_record_bytes) {
      return absl::ResourceExhaustedError(absl::StrCat("mcap: record at byte ", offset, " is ", length,
                                                       " bytes, over the limit ", limits.max_record_bytes));
    }
    content.resize(length);
    if (length > 0 && std::fread(content.data(), 1, length, f.get()) != length) {
      return absl::DataLossError(absl::StrCat("mcap: read error at byte ", offset));
    }
    if (op == kDataEnd) {
      Cursor c(content);
      uint32_t want = 0;
      if (!c.Le(&want)) return Malformed("data end", offset);
      if (want != 0 && want != crc) {
        return absl::DataLossError(
            absl::StrCat("mcap: data section CRC mismatch (file says ", want, ", data gives ", crc, ")"));
      }
      in_data = false;
    }
    if (in_data) crc = Crc(Crc(crc, std::string_view(head, 9)), content);
    if (op == kFooter) {
      char tail[kMagicSize];
      if (size - offset - 9 - length < kMagicSize || std::fread(tail, 1, kMagicSize, f.get()) != kMagicSize ||
          std::memcmp(tail, kMagic, kMagicSize) != 0) {
        return absl::DataLossError(absl::StrCat("mcap: no closing magic after the footer at byte ", offset));
      }
      return info;
    }
    switch (op) {
      case kHeader: {
        Cursor c(content);
        if (!c.String(&info.profile) || !c.String(&info.library)) return Malformed("header", offset);
        break;
      }
      case kSchema:
      case kChannel:
      case kMessage:
        if (in_data) {
          if (absl::Status s = HandleRecord(op, content, offset, &info, on_message); !s.ok()) return s;
        }
        break;
      case kChunk: {
        Cursor c(content);
        uint64_t start = 0, stop = 0, uncompressed = 0, compressed_size = 0;
        uint32_t chunk_crc = 0;
        std::string compression;
        std::string_view data;
        if (!c.Le(&start) || !c.Le(&stop) || !c.Le(&uncompressed) || !c.Le(&chunk_crc) || !c.String(&compression) ||
            !c.Le(&compressed_size) || !c.Bytes(compressed_size, &data)) {
          return Malformed("chunk", offset);
        }
        if (uncompressed > limits.max_uncompressed_chunk) {
          return absl::ResourceExhaustedError(absl::StrCat("mcap: chunk at byte ", offset, " holds ", uncompressed,
                                                           " bytes, over the limit ", limits.max_uncompressed_chunk));
        }
        if (compression.empty()) {
          if (data.size() != uncompressed) return Malformed("chunk (size)", offset);
          records.assign(data);
        } else if (compression == "zstd") {
          // A frame that states its size must state the chunk's: checked before allocating it.
          const unsigned long long framed = ZSTD_getFrameContentSize(data.data(), data.size());
          if (framed == ZSTD_CONTENTSIZE_ERROR || (framed != ZSTD_CONTENTSIZE_UNKNOWN && framed != uncompressed)) {
            return absl::DataLossError(
                absl::StrCat("mcap: chunk at byte ", offset, " is not a zstd frame of its ", uncompressed, " bytes"));
          }
          records.resize(uncompressed);
          const size_t n = ZSTD_decompress(records.data(), records.size(), data.data(), data.size());
          if (ZSTD_isError(n) || n != uncompressed) {
            return absl::DataLossError(absl::StrCat("mcap: chunk at byte ", offset, " does not decompress to its ",
                                                    uncompressed, " bytes",
                                                    ZSTD_isError(n) ? absl::StrCat(": ", ZSTD_getErrorName(n)) : ""));
          }
        } else {
          return absl::UnimplementedError(absl::StrCat("mcap: chunk at byte ", offset, " uses compression '",
                                                       compression, "' (supported: zstd, none)"));
        }
        if (chunk_crc != 0 && Crc(0, records) != chunk_crc) {
          return absl::DataLossError(absl::StrCat("mcap: chunk at byte ", offset, " fails its CRC"));
        }
        Cursor rc(records);
        while (!rc.empty()) {
          uint8_t rop = 0;
          uint64_t rlen = 0;
          std::string_view rcontent;
          if (!rc.Le(&rop) || !rc.Le(&rlen) || !rc.Bytes(rlen, &rcontent)) return Malformed("chunk's inner", offset);
          if (absl::Status s = HandleRecord(rop, rcontent, offset, &info, on_message); !s.ok()) return s;
        }
        ++info.chunk_count;
        break;
      }
      case kAttachment: {
        if (!in_data) break;
        Cursor c(content);
        Attachment a;
        uint64_t n = 0;
        std::string_view data;
        uint32_t want = 0;
        if (!c.Le(&a.log_time) || !c.Le(&a.create_time) || !c.String(&a.name) || !c.String(&a.media_type) ||
            !c.Le(&n) || !c.Bytes(n, &data)) {
          return Malformed("attachment", offset);
        }
        const size_t covered = content.size() - c.rest().size();
        if (!c.Le(&want)) return Malformed("attachment", offset);
        if (want != 0 && Crc(0, std::string_view(content).substr(0, covered)) != want) {
          return absl::DataLossError(
              absl::StrCat("mcap: attachment '", a.name, "' at byte ", offset, " fails its CRC"));
        }
        a.data.assign(data);
        info.attachments.push_back(std::move(a));
        break;
      }
      case kMetadata: {
        if (!in_data) break;
        Cursor c(content);
        std::string name;
        std::map<std::string, std::string> m;
        if (!c.String(&name) || !c.Map(&m)) return Malformed("metadata", offset);
        info.metadata.emplace_back(std::move(name), std::move(m));
        break;
      }
      default:
        if (!in_data) info.have_summary = true;
        break;
    }
    offset += 9 + length;
  }
}

}  // namespace altpilot::mcap
