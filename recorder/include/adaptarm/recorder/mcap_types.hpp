#pragma once
// MCAP record types and shared vocabulary of the adaptarm MCAP library (spec: mcap.dev/spec,
// major version 0). Field names follow the spec; all integers are little-endian on disk.

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace adaptarm::recorder {

/// Chunk compression. The on-disk strings are "", "zstd" and "lz4" (LZ4 frame format).
enum class Compression { None, Zstd, Lz4 };

/// The MCAP `compression` string of `compression`.
const char* compression_name(Compression compression);

/// Parses an MCAP `compression` string; throws std::invalid_argument naming it if unknown.
Compression parse_compression(const std::string& name);

/// Record opcodes (spec table "Records").
enum class Opcode : uint8_t {
  Header = 0x01,
  Footer = 0x02,
  Schema = 0x03,
  Channel = 0x04,
  Message = 0x05,
  Chunk = 0x06,
  MessageIndex = 0x07,
  ChunkIndex = 0x08,
  Attachment = 0x09,
  AttachmentIndex = 0x0A,
  Statistics = 0x0B,
  Metadata = 0x0C,
  MetadataIndex = 0x0D,
  SummaryOffset = 0x0E,
  DataEnd = 0x0F,
};

/// Human-readable record name of an opcode ("Chunk", "opcode 0x42" if unknown).
std::string opcode_name(uint8_t opcode);

/// The 8 magic bytes at both ends of a file: 0x89 "MCAP0\r\n".
inline constexpr uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};
/// opcode (1) + content length (8).
inline constexpr uint64_t kRecordPrefixSize = 9;

using KeyValueMap = std::map<std::string, std::string>;

struct Header {
  std::string profile;
  std::string library;
};

struct Schema {
  uint16_t id = 0;
  std::string name;
  std::string encoding;
  std::vector<uint8_t> data;
};

struct Channel {
  uint16_t id = 0;
  uint16_t schema_id = 0;  ///< 0: schemaless
  std::string topic;
  std::string message_encoding;
  KeyValueMap metadata;
};

struct ChunkIndex {
  uint64_t message_start_time = 0;
  uint64_t message_end_time = 0;
  uint64_t chunk_start_offset = 0;  ///< file offset of the Chunk record's opcode
  uint64_t chunk_length = 0;        ///< whole Chunk record, opcode and length included
  std::map<uint16_t, uint64_t> message_index_offsets;  ///< channel id -> file offset
  uint64_t message_index_length = 0;                   ///< all MessageIndex records of the chunk
  std::string compression;
  uint64_t compressed_size = 0;
  uint64_t uncompressed_size = 0;
};

struct Statistics {
  uint64_t message_count = 0;
  uint16_t schema_count = 0;
  uint32_t channel_count = 0;
  uint32_t attachment_count = 0;
  uint32_t metadata_count = 0;
  uint32_t chunk_count = 0;
  uint64_t message_start_time = 0;
  uint64_t message_end_time = 0;
  std::map<uint16_t, uint64_t> channel_message_counts;
};

struct Metadata {
  std::string name;
  KeyValueMap metadata;
};

/// A file stored beside the messages (a robot file, a run's YAML...). crc: CRC-32 of all the
/// record's fields before it (0 = not computed).
struct Attachment {
  uint64_t log_time = 0;
  uint64_t create_time = 0;
  std::string name;
  std::string media_type;
  std::vector<uint8_t> data;
  uint32_t crc = 0;
};

struct AttachmentIndex {
  uint64_t offset = 0;  ///< file offset of the Attachment record's opcode
  uint64_t length = 0;  ///< whole record, opcode and length included
  uint64_t log_time = 0;
  uint64_t create_time = 0;
  uint64_t data_size = 0;
  std::string name;
  std::string media_type;
};

struct MetadataIndex {
  uint64_t offset = 0;
  uint64_t length = 0;
  std::string name;
};

/// One (log_time, offset into the uncompressed chunk records) entry of a MessageIndex.
struct MessageIndexEntry {
  uint64_t log_time = 0;
  uint64_t offset = 0;
};

struct MessageIndex {
  uint16_t channel_id = 0;
  std::vector<MessageIndexEntry> records;
};

/// Result of an operation that can fail at run time (I/O, unknown channel). Configuration
/// mistakes throw std::invalid_argument instead.
class Status {
 public:
  static Status ok() { return Status(); }
  static Status error(std::string message) { return Status(std::move(message)); }
  bool is_ok() const { return message_.empty(); }
  explicit operator bool() const { return is_ok(); }
  /// Empty when ok; otherwise what failed and where.
  const std::string& message() const { return message_; }

 private:
  Status() = default;
  explicit Status(std::string message)
      : message_(message.empty() ? std::string("unspecified error") : std::move(message)) {}
  std::string message_;
};

/// A malformed, truncated or corrupt MCAP file. `offset` is the file offset of the record (or
/// byte) at fault and `record` its kind, both also part of what().
class McapError : public std::runtime_error {
 public:
  McapError(uint64_t offset, std::string record, const std::string& problem);
  uint64_t offset() const { return offset_; }
  const std::string& record() const { return record_; }

 private:
  uint64_t offset_;
  std::string record_;
};

}  // namespace adaptarm::recorder
