#pragma once
// McapWriter: a chunked, indexed MCAP writer.
//
// File layout: magic, Header, then in the data section each Schema/Channel when it is added,
// Metadata and Attachments when added, and closed Chunks each followed at once by one MessageIndex per channel in
// the chunk. The first chunk to carry a channel also repeats its Schema and Channel records, so
// the chunks alone describe the file. close() writes DataEnd (data-section CRC), the
// summary (Schemas, Channels, ChunkIndexes, AttachmentIndexes, MetadataIndexes, Statistics), SummaryOffsets, Footer
// (summary CRC) and the closing magic.
//
// Durability: the open chunk is the only thing held in memory. A closed chunk and its message
// indexes reach the sink in one write(), so with a FileSink a SIGKILL loses at most the open
// chunk. A chunk closes when it reaches chunk_size bytes or when it spans chunk_max_age_ns of
// log time (so a slow topic does not sit in memory), or on flush_chunk()/close().
//
// Not thread-safe; Recording adds the locking.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "adaptarm/recorder/build_info.hpp"
#include "adaptarm/recorder/mcap_sink.hpp"
#include "adaptarm/recorder/mcap_types.hpp"

namespace adaptarm::recorder {

struct McapWriterOptions {
  Compression compression = Compression::Zstd;
  /// Zstandard level (1 = fastest; the library's default is 3). Ignored for other compressions.
  int zstd_level = 1;
  /// Uncompressed chunk size that closes a chunk; 1 MiB as the current MCAP libraries.
  uint64_t chunk_size = 1024 * 1024;
  /// A chunk whose messages span this much log time is closed; 0 disables the age limit.
  uint64_t chunk_max_age_ns = 1'000'000'000;
  std::string profile;
  std::string library = mcap_library_string();
};

class McapWriter {
 public:
  /// Writes magic and Header to `sink` at once. The sink must outlive the writer. Throws
  /// std::invalid_argument for a zero chunk_size or a bad zstd level, std::runtime_error if the
  /// sink refuses the header.
  McapWriter(McapSink& sink, McapWriterOptions options);
  /// Closes the file if close() was not called (errors are then lost: call close()).
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// Registers a schema and writes it; returns its id (1, 2, ...). Throws std::invalid_argument
  /// for an empty name, std::runtime_error after a sink failure.
  uint16_t add_schema(const std::string& name, const std::string& encoding,
                      const std::vector<uint8_t>& data);
  /// Registers a channel and writes it; returns its id (1, 2, ...). schema_id 0 = schemaless.
  /// Throws std::invalid_argument for an empty topic or an unknown schema id.
  uint16_t add_channel(const std::string& topic, uint16_t schema_id,
                       const std::string& message_encoding, const KeyValueMap& metadata = {});
  /// Writes a Metadata record to the data section (indexed in the summary).
  Status add_metadata(const std::string& name, const KeyValueMap& metadata);

  /// Writes an Attachment record (with its CRC) to the data section, indexed in the summary.
  /// Times in ns; throws std::invalid_argument for an empty name.
  Status add_attachment(const std::string& name, const std::string& media_type, const std::vector<uint8_t>& data,
                        uint64_t log_time_ns, uint64_t create_time_ns);

  /// Appends one message to the open chunk; may close the chunk (size or age limit).
  Status write(uint16_t channel_id, uint32_t sequence, uint64_t log_time_ns,
               uint64_t publish_time_ns, const uint8_t* data, size_t size);
  /// Closes the open chunk if its messages span at least chunk_max_age_ns up to `now_log_time_ns`
  /// (call it from a timer so a quiet recording still reaches the file).
  Status close_chunk_if_older(uint64_t now_log_time_ns);
  /// Compresses and writes the open chunk and its message indexes (no-op when empty).
  Status flush_chunk();
  /// Flushes, writes DataEnd, summary and footer, closes the sink. Idempotent.
  Status close();

  /// Bytes handed to the sink so far (the current file size).
  uint64_t bytes_written() const;
  uint64_t message_count() const;
  uint32_t chunk_count() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace adaptarm::recorder
