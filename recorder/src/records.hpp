#pragma once
// The byte layout of each MCAP record, written and parsed in one place (internal).
// append_*: a whole record (opcode, content length, content) at the end of `out`.
// parse_*: a record's content, from a ByteReader over exactly that content.

#include <cstdint>
#include <vector>

#include "adaptarm/recorder/mcap_types.hpp"
#include "byte_io.hpp"

namespace adaptarm::recorder::detail {

/// A Message record's fields; `data` points into the buffer it was parsed from.
struct MessageRecord {
  uint16_t channel_id = 0;
  uint32_t sequence = 0;
  uint64_t log_time = 0;
  uint64_t publish_time = 0;
  ByteView data;
};

/// A Chunk record's fields; `records` points into the file.
struct ChunkRecord {
  uint64_t message_start_time = 0;
  uint64_t message_end_time = 0;
  uint64_t uncompressed_size = 0;
  uint32_t uncompressed_crc = 0;
  std::string compression;
  ByteView records;
};

struct Footer {
  uint64_t summary_start = 0;
  uint64_t summary_offset_start = 0;
  uint32_t summary_crc = 0;
};

struct SummaryOffset {
  uint8_t group_opcode = 0;
  uint64_t group_start = 0;
  uint64_t group_length = 0;
};

/// Message record header bytes before the data: channel_id, sequence, log_time, publish_time.
inline constexpr uint64_t kMessageHeaderSize = 2 + 4 + 8 + 8;
/// Footer content: summary_start, summary_offset_start, summary_crc.
inline constexpr uint64_t kFooterContentSize = 8 + 8 + 4;
/// Footer record + closing magic: the last 37 bytes of an indexed file.
inline constexpr uint64_t kFooterAndMagicSize = kRecordPrefixSize + kFooterContentSize + 8;

void append_header(std::vector<uint8_t>& out, const Header& header);
void append_schema(std::vector<uint8_t>& out, const Schema& schema);
void append_channel(std::vector<uint8_t>& out, const Channel& channel);
void append_message(std::vector<uint8_t>& out, uint16_t channel_id, uint32_t sequence,
                    uint64_t log_time, uint64_t publish_time, const uint8_t* data, size_t size);
void append_chunk(std::vector<uint8_t>& out, const ChunkRecord& chunk);
void append_message_index(std::vector<uint8_t>& out, const MessageIndex& index);
void append_chunk_index(std::vector<uint8_t>& out, const ChunkIndex& index);
void append_statistics(std::vector<uint8_t>& out, const Statistics& statistics);
void append_metadata(std::vector<uint8_t>& out, const Metadata& metadata);
/// Writes attachment.crc as given (the writer computes it with attachment_crc()).
void append_attachment(std::vector<uint8_t>& out, const Attachment& attachment);
void append_attachment_index(std::vector<uint8_t>& out, const AttachmentIndex& index);
/// CRC-32 of an Attachment record's fields before its crc field (what Attachment.crc covers).
uint32_t attachment_crc(const Attachment& attachment);
void append_metadata_index(std::vector<uint8_t>& out, const MetadataIndex& index);
void append_summary_offset(std::vector<uint8_t>& out, const SummaryOffset& offset);
void append_data_end(std::vector<uint8_t>& out, uint32_t data_section_crc);
/// The Footer record without its summary_crc field (the summary CRC covers these bytes).
void append_footer_prefix(std::vector<uint8_t>& out, uint64_t summary_start,
                          uint64_t summary_offset_start);

Header parse_header(ByteReader& in);
Schema parse_schema(ByteReader& in);
Channel parse_channel(ByteReader& in);
MessageRecord parse_message(ByteReader& in);
ChunkRecord parse_chunk(ByteReader& in);
MessageIndex parse_message_index(ByteReader& in);
ChunkIndex parse_chunk_index(ByteReader& in);
Statistics parse_statistics(ByteReader& in);
Metadata parse_metadata(ByteReader& in);
Attachment parse_attachment(ByteReader& in);
AttachmentIndex parse_attachment_index(ByteReader& in);
MetadataIndex parse_metadata_index(ByteReader& in);
SummaryOffset parse_summary_offset(ByteReader& in);
uint32_t parse_data_end(ByteReader& in);
Footer parse_footer(ByteReader& in);

}  // namespace adaptarm::recorder::detail
