#pragma once
// McapReader: reads an MCAP file held in memory, either through its summary (indexed) or by
// walking its records from the start (recovery of a truncated or damaged file).
//
// Every length read from the file is checked against the bytes left before anything is
// allocated, chunks are limited to kMaxChunkUncompressedSize, and every problem is an McapError
// naming the file offset and the record.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "adaptarm/recorder/mcap_types.hpp"

namespace adaptarm::recorder {

/// Largest uncompressed chunk a reader accepts (the writer's default is 1 MiB).
inline constexpr uint64_t kMaxChunkUncompressedSize = 256ull * 1024 * 1024;

enum class ReadMode {
  Indexed,    ///< footer, summary and DataEnd found and their CRCs valid
  Recovered,  ///< records walked from the start, up to the first truncated or corrupt one
};

/// How far a linear walk got.
struct RecoveryReport {
  /// Offset just past the last complete, valid record (the file size for a whole file).
  uint64_t valid_bytes = 0;
  /// The Footer and closing magic were reached.
  bool complete = false;
  /// Why the walk stopped early (the McapError text); empty when complete.
  std::string stop_reason;
};

/// Which messages read_messages() visits. Times are log times, both bounds inclusive.
struct MessageFilter {
  std::vector<std::string> topics;  ///< empty: every topic
  uint64_t start_time = 0;
  uint64_t end_time = std::numeric_limits<uint64_t>::max();
};

/// One message; `data` is valid only during the callback.
struct MessageView {
  const Channel& channel;
  const Schema* schema;  ///< nullptr for a schemaless channel
  uint32_t sequence;
  uint64_t log_time;
  uint64_t publish_time;
  const uint8_t* data;
  size_t size;
};

class McapReader {
 public:
  /// Reads through the summary: checks both magics, the Footer, the summary CRC, that DataEnd
  /// sits right before the summary and the data-section CRC. Throws McapError otherwise
  /// (including "not indexed" when the footer has no summary).
  static McapReader read_indexed(std::vector<uint8_t> bytes);
  /// Walks the records from the start, validating each chunk (decompression, CRC, inner
  /// records), and keeps everything before the first truncated or corrupt record; see
  /// recovery(). Throws McapError only if the leading magic or the Header is bad.
  static McapReader read_recovering(std::vector<uint8_t> bytes);
  /// read_indexed(), falling back to read_recovering(); index_error() then says why.
  static McapReader read(std::vector<uint8_t> bytes);
  /// read() of a whole file; throws std::runtime_error naming the path if it cannot be read.
  static McapReader open(const std::string& path);

  ReadMode mode() const { return mode_; }
  /// Why the indexed read failed (empty in ReadMode::Indexed).
  const std::string& index_error() const { return index_error_; }
  const RecoveryReport& recovery() const { return recovery_; }
  uint64_t file_size() const { return bytes_.size(); }

  const Header& header() const { return header_; }
  const std::map<uint16_t, Schema>& schemas() const { return schemas_; }
  const std::map<uint16_t, Channel>& channels() const { return channels_; }
  /// From the summary, or rebuilt from the chunks found when recovering.
  const std::vector<ChunkIndex>& chunk_indexes() const { return chunk_indexes_; }
  /// The summary's Statistics record, if the file has one (never when recovered).
  const std::optional<Statistics>& statistics() const { return statistics_; }
  const std::vector<Metadata>& metadata() const { return metadata_; }
  /// Through the AttachmentIndexes, or every complete Attachment record found when recovering;
  /// each one's CRC checked (McapError if it does not match).
  const std::vector<Attachment>& attachments() const { return attachments_; }
  /// The attachment called `name`, or nullptr.
  const Attachment* attachment(const std::string& name) const;

  /// The MessageIndex records of a chunk, read at the offsets in its ChunkIndex.
  std::vector<MessageIndex> read_message_indexes(const ChunkIndex& chunk) const;

  /// Visits the messages passing `filter` in log-time order (ties in file order), decompressing
  /// one chunk at a time as the merge needs it. Throws McapError for a corrupt chunk (CRC, codec,
  /// bad record) or a message on an unknown channel.
  void read_messages(const MessageFilter& filter,
                     const std::function<void(const MessageView&)>& on_message) const;

 private:
  explicit McapReader(std::vector<uint8_t> bytes) : bytes_(std::move(bytes)) {}
  void read_magic_and_header();
  void read_summary();
  void walk_records();
  void forget_records();  // after a failed indexed read
  void add_schema(Schema schema, uint64_t offset);
  void add_channel(Channel channel, uint64_t offset);

  std::vector<uint8_t> bytes_;
  ReadMode mode_ = ReadMode::Indexed;
  std::string index_error_;
  RecoveryReport recovery_;
  Header header_;
  std::map<uint16_t, Schema> schemas_;
  std::map<uint16_t, Channel> channels_;
  std::vector<ChunkIndex> chunk_indexes_;
  std::vector<uint64_t> loose_message_offsets_;  // Message records outside chunks (recovered)
  std::optional<Statistics> statistics_;
  std::vector<Metadata> metadata_;
  std::vector<Attachment> attachments_;
};

}  // namespace adaptarm::recorder
