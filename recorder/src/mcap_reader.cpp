#include "adaptarm/recorder/mcap_reader.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <queue>
#include <set>

#include "compression.hpp"
#include "crc32.hpp"
#include "records.hpp"

namespace adaptarm::recorder {

using detail::ByteReader;
using detail::ByteView;

namespace {

std::string hex32(uint32_t value) {
  char text[16];
  std::snprintf(text, sizeof text, "0x%08X", value);
  return text;
}

/// One record framed inside a byte range: opcode, content and the record's start offset.
struct Record {
  uint8_t opcode = 0;
  uint64_t offset = 0;  // of the opcode byte
  ByteView content;
  uint64_t end() const { return content.file_offset + content.size; }
};

/// Frames the record at `pos` of `range`, checking its length against what is left. `where`
/// names the range in errors ("data section", "chunk at file offset 1234").
Record frame_record(ByteView range, uint64_t pos, const std::string& where) {
  const uint64_t left = range.size - pos;
  const uint64_t at = range.file_offset + pos;
  if (left < kRecordPrefixSize) {
    throw McapError(at, "record in " + where,
                    "truncated record prefix: " + std::to_string(left) + " of 9 bytes");
  }
  Record record;
  record.opcode = range.data[pos];
  record.offset = at;
  ByteReader prefix(ByteView{range.data + pos + 1, 8, at + 1}, opcode_name(record.opcode) + " record");
  const uint64_t length = prefix.u64("content length");
  if (record.opcode == 0) {
    throw McapError(at, "record in " + where, "invalid opcode 0x00");
  }
  if (length > left - kRecordPrefixSize) {
    throw McapError(at, opcode_name(record.opcode) + " record",
                    "truncated: content length " + std::to_string(length) + " but only " +
                        std::to_string(left - kRecordPrefixSize) + " bytes left in the " + where);
  }
  record.content = ByteView{range.data + pos + kRecordPrefixSize, length, at + kRecordPrefixSize};
  return record;
}

ByteReader reader_of(const Record& record) {
  return ByteReader(record.content, opcode_name(record.opcode) + " record at " +
                                        std::to_string(record.offset));
}

/// Decompresses and CRC-checks the Chunk record `record` into `out`.
detail::ChunkRecord decode_chunk(const Record& record, std::vector<uint8_t>& out) {
  ByteReader in = reader_of(record);
  detail::ChunkRecord chunk = detail::parse_chunk(in);
  const std::string where = "Chunk record at " + std::to_string(record.offset);
  if (chunk.uncompressed_size > kMaxChunkUncompressedSize) {
    throw McapError(record.offset, where,
                    "uncompressed_size " + std::to_string(chunk.uncompressed_size) +
                        " exceeds the reader's limit of " + std::to_string(kMaxChunkUncompressedSize));
  }
  try {
    detail::decompress(chunk.compression, chunk.records.data, chunk.records.size,
                       chunk.uncompressed_size, out);
  } catch (const std::runtime_error& e) {
    throw McapError(record.offset, where, std::string("cannot decompress: ") + e.what());
  }
  if (chunk.uncompressed_crc != 0) {
    const uint32_t crc = detail::crc32_update(0, out.data(), out.size());
    if (crc != chunk.uncompressed_crc) {
      throw McapError(record.offset, where,
                      "uncompressed CRC mismatch: stored " + hex32(chunk.uncompressed_crc) +
                          ", computed " + hex32(crc));
    }
  }
  return chunk;
}

/// Calls `visit(record)` for each record of decompressed chunk content. Offsets in the records
/// are relative to the uncompressed chunk content.
template <typename Visit>
void walk_chunk(const std::vector<uint8_t>& records, uint64_t chunk_offset, Visit&& visit) {
  const std::string where = "chunk at file offset " + std::to_string(chunk_offset) +
                            " (offsets within its uncompressed records)";
  const ByteView range{records.data(), records.size(), 0};
  for (uint64_t pos = 0; pos < range.size;) {
    const Record record = frame_record(range, pos, where);
    visit(record, where);
    pos = record.end();
  }
}

/// Parses the Attachment record `record` and checks its CRC.
Attachment read_attachment(const Record& record) {
  ByteReader in = reader_of(record);
  Attachment attachment = detail::parse_attachment(in);
  if (attachment.crc != 0) {
    const uint32_t crc = detail::attachment_crc(attachment);
    if (crc != attachment.crc) {
      throw McapError(record.offset, "Attachment '" + attachment.name + "'",
                      "CRC mismatch: stored " + hex32(attachment.crc) + ", computed " + hex32(crc));
    }
  }
  return attachment;
}

std::vector<uint8_t> read_whole_file(const std::string& path) {
  std::ifstream file(path, std::ios::binary | std::ios::ate);
  if (!file) throw std::runtime_error("cannot open MCAP file '" + path + "'");
  const std::streamoff size = file.tellg();
  std::vector<uint8_t> bytes(static_cast<size_t>(size));
  file.seekg(0);
  if (!file.read(reinterpret_cast<char*>(bytes.data()), size)) {
    throw std::runtime_error("cannot read MCAP file '" + path + "'");
  }
  return bytes;
}

}  // namespace

McapReader McapReader::read_indexed(std::vector<uint8_t> bytes) {
  McapReader reader(std::move(bytes));
  reader.read_magic_and_header();
  reader.read_summary();
  reader.mode_ = ReadMode::Indexed;
  reader.recovery_ = RecoveryReport{reader.bytes_.size(), true, ""};
  return reader;
}

McapReader McapReader::read_recovering(std::vector<uint8_t> bytes) {
  McapReader reader(std::move(bytes));
  reader.read_magic_and_header();
  reader.mode_ = ReadMode::Recovered;
  reader.walk_records();
  return reader;
}

McapReader McapReader::read(std::vector<uint8_t> bytes) {
  McapReader reader(std::move(bytes));
  reader.read_magic_and_header();
  try {
    reader.read_summary();
    reader.mode_ = ReadMode::Indexed;
    reader.recovery_ = RecoveryReport{reader.bytes_.size(), true, ""};
    return reader;
  } catch (const McapError& e) {
    reader.index_error_ = e.what();
  }
  reader.forget_records();
  reader.mode_ = ReadMode::Recovered;
  reader.walk_records();
  return reader;
}

void McapReader::forget_records() {
  schemas_.clear();
  channels_.clear();
  chunk_indexes_.clear();
  loose_message_offsets_.clear();
  statistics_.reset();
  metadata_.clear();
  attachments_.clear();
}

const Attachment* McapReader::attachment(const std::string& name) const {
  for (const Attachment& a : attachments_) {
    if (a.name == name) return &a;
  }
  return nullptr;
}

McapReader McapReader::open(const std::string& path) { return read(read_whole_file(path)); }

void McapReader::read_magic_and_header() {
  const uint64_t size = bytes_.size();
  if (size < sizeof kMagic || std::memcmp(bytes_.data(), kMagic, sizeof kMagic) != 0) {
    throw McapError(0, "magic", size == 0 ? "empty file"
                                          : "not an MCAP file: the first 8 bytes are not "
                                            "0x89 'MCAP0' CR LF");
  }
  const ByteView after_magic{bytes_.data() + sizeof kMagic, size - sizeof kMagic, sizeof kMagic};
  const Record record = frame_record(after_magic, 0, "file");
  if (record.opcode != static_cast<uint8_t>(Opcode::Header)) {
    throw McapError(record.offset, opcode_name(record.opcode) + " record",
                    "the first record must be a Header");
  }
  ByteReader in = reader_of(record);
  header_ = detail::parse_header(in);
}

void McapReader::add_schema(Schema schema, uint64_t offset) {
  if (schema.id == 0) {
    throw McapError(offset, "Schema record", "schema id 0 is invalid");
  }
  const auto [it, inserted] = schemas_.try_emplace(schema.id, schema);
  if (!inserted && (it->second.name != schema.name || it->second.encoding != schema.encoding ||
                    it->second.data != schema.data)) {
    throw McapError(offset, "Schema record",
                    "schema id " + std::to_string(schema.id) + " redefined differently");
  }
}

void McapReader::add_channel(Channel channel, uint64_t offset) {
  if (channel.schema_id != 0 && schemas_.count(channel.schema_id) == 0) {
    throw McapError(offset, "Channel record",
                    "channel '" + channel.topic + "' refers to unknown schema id " +
                        std::to_string(channel.schema_id));
  }
  const auto [it, inserted] = channels_.try_emplace(channel.id, channel);
  if (!inserted && (it->second.topic != channel.topic || it->second.schema_id != channel.schema_id ||
                    it->second.message_encoding != channel.message_encoding ||
                    it->second.metadata != channel.metadata)) {
    throw McapError(offset, "Channel record",
                    "channel id " + std::to_string(channel.id) + " redefined differently");
  }
}

void McapReader::read_summary() {
  const uint64_t size = bytes_.size();
  const uint64_t footer_offset = size - std::min<uint64_t>(size, detail::kFooterAndMagicSize);
  if (size < sizeof kMagic + kRecordPrefixSize + detail::kFooterAndMagicSize ||
      std::memcmp(bytes_.data() + size - sizeof kMagic, kMagic, sizeof kMagic) != 0) {
    throw McapError(size, "magic", "no closing magic: the file is truncated or was not closed");
  }
  const ByteView tail{bytes_.data() + footer_offset, detail::kFooterAndMagicSize - sizeof kMagic,
                      footer_offset};
  const Record footer_record = frame_record(tail, 0, "footer");
  if (footer_record.opcode != static_cast<uint8_t>(Opcode::Footer) ||
      footer_record.content.size != detail::kFooterContentSize) {
    throw McapError(footer_offset, "Footer record", "no 20-byte Footer record before the closing magic");
  }
  ByteReader footer_in = reader_of(footer_record);
  const detail::Footer footer = detail::parse_footer(footer_in);
  if (footer.summary_start == 0) {
    throw McapError(footer_offset, "Footer record", "file is not indexed (summary_start is 0)");
  }
  const uint64_t data_end_offset = footer.summary_start - std::min<uint64_t>(footer.summary_start, 13);
  if (footer.summary_start > footer_offset || data_end_offset < sizeof kMagic) {
    throw McapError(footer_offset, "Footer record",
                    "summary_start " + std::to_string(footer.summary_start) + " is outside the file");
  }
  const uint64_t summary_end = footer.summary_offset_start != 0 ? footer.summary_offset_start : footer_offset;
  if (summary_end < footer.summary_start || summary_end > footer_offset) {
    throw McapError(footer_offset, "Footer record",
                    "summary_offset_start " + std::to_string(footer.summary_offset_start) +
                        " is outside the summary");
  }
  if (footer.summary_crc != 0) {
    const uint64_t covered_end = size - sizeof kMagic - 4;  // up to the summary_crc field
    const uint32_t crc = detail::crc32_update(0, bytes_.data() + footer.summary_start,
                                              covered_end - footer.summary_start);
    if (crc != footer.summary_crc) {
      throw McapError(footer.summary_start, "summary",
                      "summary CRC mismatch: stored " + hex32(footer.summary_crc) + ", computed " +
                          hex32(crc));
    }
  }

  // DataEnd must sit right before the summary (as @mcap/core's indexed reader demands).
  const ByteView data_end_view{bytes_.data() + data_end_offset, 13, data_end_offset};
  const Record data_end = frame_record(data_end_view, 0, "data section");
  if (data_end.opcode != static_cast<uint8_t>(Opcode::DataEnd) || data_end.content.size != 4) {
    throw McapError(data_end_offset, "DataEnd record", "no DataEnd record right before the summary");
  }
  ByteReader data_end_in = reader_of(data_end);
  const uint32_t data_crc = detail::parse_data_end(data_end_in);
  if (data_crc != 0) {
    const uint32_t crc = detail::crc32_update(0, bytes_.data(), data_end_offset);
    if (crc != data_crc) {
      throw McapError(data_end_offset, "DataEnd record",
                      "data section CRC mismatch: stored " + hex32(data_crc) + ", computed " +
                          hex32(crc));
    }
  }

  const ByteView summary{bytes_.data() + footer.summary_start, summary_end - footer.summary_start,
                         footer.summary_start};
  std::vector<MetadataIndex> metadata_indexes;
  std::vector<AttachmentIndex> attachment_indexes;
  for (uint64_t pos = 0; pos < summary.size;) {
    const Record record = frame_record(summary, pos, "summary");
    ByteReader in = reader_of(record);
    switch (static_cast<Opcode>(record.opcode)) {
      case Opcode::Schema: add_schema(detail::parse_schema(in), record.offset); break;
      case Opcode::Channel: add_channel(detail::parse_channel(in), record.offset); break;
      case Opcode::ChunkIndex: {
        ChunkIndex index = detail::parse_chunk_index(in);
        if (index.chunk_start_offset < sizeof kMagic || index.chunk_length > data_end_offset ||
            index.chunk_start_offset > data_end_offset - index.chunk_length) {
          throw McapError(record.offset, "ChunkIndex record",
                          "chunk at " + std::to_string(index.chunk_start_offset) + " length " +
                              std::to_string(index.chunk_length) + " is outside the data section");
        }
        chunk_indexes_.push_back(std::move(index));
        break;
      }
      case Opcode::Statistics: statistics_ = detail::parse_statistics(in); break;
      case Opcode::MetadataIndex: metadata_indexes.push_back(detail::parse_metadata_index(in)); break;
      case Opcode::AttachmentIndex: attachment_indexes.push_back(detail::parse_attachment_index(in)); break;
      default: break;  // future records: not needed here
    }
    pos = record.end() - summary.file_offset;
  }
  // The data-section record an index entry (`entry`) points at; `fits` says whether it is the
  // record `expected` describes.
  const ByteView data{bytes_.data(), data_end_offset, 0};
  auto indexed_record = [&](uint64_t offset, const std::string& entry, const std::string& expected, auto fits) {
    if (offset < sizeof kMagic || offset >= data_end_offset) {
      throw McapError(offset, entry, "offset outside the data section");
    }
    const Record record = frame_record(data, offset, "data section");
    if (!fits(record)) {
      throw McapError(record.offset, opcode_name(record.opcode) + " record", entry + " does not point at " + expected);
    }
    return record;
  };
  for (const MetadataIndex& index : metadata_indexes) {
    const Record record = indexed_record(index.offset, "MetadataIndex '" + index.name + "'", "a Metadata record",
                                         [](const Record& r) { return r.opcode == static_cast<uint8_t>(Opcode::Metadata); });
    ByteReader in = reader_of(record);
    metadata_.push_back(detail::parse_metadata(in));
  }
  for (const AttachmentIndex& index : attachment_indexes) {
    const Record record = indexed_record(
        index.offset, "AttachmentIndex '" + index.name + "'",
        "an Attachment record of length " + std::to_string(index.length), [&](const Record& r) {
          return r.opcode == static_cast<uint8_t>(Opcode::Attachment) && r.end() - r.offset == index.length;
        });
    attachments_.push_back(read_attachment(record));
  }
}

void McapReader::walk_records() {
  const ByteView file{bytes_.data(), bytes_.size(), 0};
  uint64_t pos = frame_record(ByteView{bytes_.data() + 8, bytes_.size() - 8, 8}, 0, "file").end();
  recovery_ = RecoveryReport{pos, false, ""};
  std::vector<uint8_t> chunk_buffer;
  bool in_summary = false;  // after DataEnd: summary records are not data
  try {
    while (true) {
      if (pos == file.size) {
        throw McapError(pos, "end of file", "file ends without a Footer (truncated)");
      }
      const Record record = frame_record(file, pos, "file");
      ByteReader in = reader_of(record);
      switch (static_cast<Opcode>(record.opcode)) {
        case Opcode::Schema: add_schema(detail::parse_schema(in), record.offset); break;
        case Opcode::Channel: add_channel(detail::parse_channel(in), record.offset); break;
        case Opcode::Message: {
          const detail::MessageRecord message = detail::parse_message(in);
          if (channels_.count(message.channel_id) == 0) {
            throw McapError(record.offset, "Message record",
                            "unknown channel id " + std::to_string(message.channel_id));
          }
          loose_message_offsets_.push_back(record.offset);
          break;
        }
        case Opcode::Chunk: {
          const detail::ChunkRecord chunk = decode_chunk(record, chunk_buffer);
          // Register the chunk's schemas/channels only once all of it is known good.
          std::vector<std::pair<Schema, uint64_t>> schemas;
          std::vector<std::pair<Channel, uint64_t>> channels;
          walk_chunk(chunk_buffer, record.offset, [&](const Record& inner, const std::string& where) {
            ByteReader inner_in(inner.content, opcode_name(inner.opcode) + " record in " + where);
            if (inner.opcode == static_cast<uint8_t>(Opcode::Schema)) {
              schemas.emplace_back(detail::parse_schema(inner_in), record.offset);
            } else if (inner.opcode == static_cast<uint8_t>(Opcode::Channel)) {
              channels.emplace_back(detail::parse_channel(inner_in), record.offset);
            } else if (inner.opcode == static_cast<uint8_t>(Opcode::Message)) {
              detail::parse_message(inner_in);
            }
          });
          for (auto& [schema, at] : schemas) add_schema(std::move(schema), at);
          for (auto& [channel, at] : channels) add_channel(std::move(channel), at);
          ChunkIndex index;
          index.message_start_time = chunk.message_start_time;
          index.message_end_time = chunk.message_end_time;
          index.chunk_start_offset = record.offset;
          index.chunk_length = record.end() - record.offset;
          index.compression = chunk.compression;
          index.compressed_size = chunk.records.size;
          index.uncompressed_size = chunk.uncompressed_size;
          chunk_indexes_.push_back(std::move(index));
          break;
        }
        case Opcode::MessageIndex:
          if (!chunk_indexes_.empty()) {
            ChunkIndex& last = chunk_indexes_.back();
            last.message_index_offsets[detail::parse_message_index(in).channel_id] = record.offset;
            last.message_index_length += record.end() - record.offset;
          }
          break;
        case Opcode::Metadata:
          if (!in_summary) metadata_.push_back(detail::parse_metadata(in));
          break;
        case Opcode::Attachment:
          if (!in_summary) attachments_.push_back(read_attachment(record));
          break;
        case Opcode::DataEnd: {
          const uint32_t stored = detail::parse_data_end(in);
          const uint32_t crc = detail::crc32_update(0, bytes_.data(), record.offset);
          if (stored != 0 && stored != crc) {
            throw McapError(record.offset, "DataEnd record",
                            "data section CRC mismatch: stored " + hex32(stored) + ", computed " +
                                hex32(crc));
          }
          in_summary = true;
          break;
        }
        case Opcode::Footer: {
          detail::parse_footer(in);
          if (file.size - record.end() != sizeof kMagic ||
              std::memcmp(bytes_.data() + record.end(), kMagic, sizeof kMagic) != 0) {
            throw McapError(record.end(), "magic", "the Footer is not followed by the closing magic");
          }
          recovery_ = RecoveryReport{file.size, true, ""};
          return;
        }
        default: break;  // summary copies, private records
      }
      pos = record.end();
      recovery_.valid_bytes = pos;
    }
  } catch (const McapError& e) {
    recovery_.stop_reason = e.what();
  }
}

std::vector<MessageIndex> McapReader::read_message_indexes(const ChunkIndex& chunk) const {
  const ByteView file{bytes_.data(), bytes_.size(), 0};
  std::vector<MessageIndex> indexes;
  for (const auto& [channel_id, offset] : chunk.message_index_offsets) {
    if (offset >= file.size) {
      throw McapError(offset, "MessageIndex of channel " + std::to_string(channel_id),
                      "offset outside the file");
    }
    const Record record = frame_record(file, offset, "file");
    if (record.opcode != static_cast<uint8_t>(Opcode::MessageIndex)) {
      throw McapError(offset, opcode_name(record.opcode) + " record",
                      "ChunkIndex points at it as the MessageIndex of channel " + std::to_string(channel_id));
    }
    ByteReader in = reader_of(record);
    indexes.push_back(detail::parse_message_index(in));
  }
  return indexes;
}

void McapReader::read_messages(const MessageFilter& filter,
                               const std::function<void(const MessageView&)>& on_message) const {
  std::set<uint16_t> wanted;  // channel ids
  for (const auto& [id, channel] : channels_) {
    if (filter.topics.empty() ||
        std::find(filter.topics.begin(), filter.topics.end(), channel.topic) != filter.topics.end()) {
      wanted.insert(id);
    }
  }
  const auto in_window = [&](uint64_t t) { return t >= filter.start_time && t <= filter.end_time; };

  // Chunks that can hold wanted messages, by start time then file order.
  std::vector<const ChunkIndex*> chunks;
  for (const ChunkIndex& chunk : chunk_indexes_) {
    if (chunk.message_end_time < filter.start_time || chunk.message_start_time > filter.end_time) continue;
    const bool has_wanted =
        chunk.message_index_offsets.empty() ||
        std::any_of(chunk.message_index_offsets.begin(), chunk.message_index_offsets.end(),
                    [&](const auto& entry) { return wanted.count(entry.first) != 0; });
    if (has_wanted) chunks.push_back(&chunk);
  }
  std::stable_sort(chunks.begin(), chunks.end(), [](const ChunkIndex* a, const ChunkIndex* b) {
    return a->message_start_time < b->message_start_time;
  });

  // K-way merge: a heap of pending messages; a chunk is decompressed only when its start time is
  // reached, and its buffer released once its last message is emitted.
  struct Pending {
    uint64_t log_time;
    uint64_t source_offset;  // file offset of the chunk (or loose message): tie-break
    uint64_t record_offset;  // within the source
    size_t slot;             // decompressed buffer, or kFileSlot
    detail::MessageRecord message;
  };
  constexpr size_t kFileSlot = static_cast<size_t>(-1);
  const auto later = [](const Pending& a, const Pending& b) {
    if (a.log_time != b.log_time) return a.log_time > b.log_time;
    if (a.source_offset != b.source_offset) return a.source_offset > b.source_offset;
    return a.record_offset > b.record_offset;
  };
  std::priority_queue<Pending, std::vector<Pending>, decltype(later)> heap(later);
  struct Slot {
    std::vector<uint8_t> records;
    size_t pending = 0;
  };
  std::vector<Slot> slots;
  std::vector<size_t> free_slots;

  const ByteView file{bytes_.data(), bytes_.size(), 0};
  const auto check_channel = [&](const detail::MessageRecord& message, uint64_t offset, const std::string& where) {
    if (channels_.count(message.channel_id) == 0) {
      throw McapError(offset, "Message record in " + where,
                      "unknown channel id " + std::to_string(message.channel_id));
    }
  };
  for (const uint64_t offset : loose_message_offsets_) {
    const Record record = frame_record(file, offset, "file");
    ByteReader in = reader_of(record);
    const detail::MessageRecord message = detail::parse_message(in);
    check_channel(message, offset, "the data section");
    if (wanted.count(message.channel_id) != 0 && in_window(message.log_time)) {
      heap.push(Pending{message.log_time, offset, 0, kFileSlot, message});
    }
  }

  const auto load_chunk = [&](const ChunkIndex& chunk) {
    const uint64_t offset = chunk.chunk_start_offset;
    const Record record = frame_record(file, offset, "file");
    if (record.opcode != static_cast<uint8_t>(Opcode::Chunk) ||
        record.end() - record.offset != chunk.chunk_length) {
      throw McapError(offset, opcode_name(record.opcode) + " record",
                      "ChunkIndex points at it as a Chunk of length " + std::to_string(chunk.chunk_length));
    }
    size_t slot_id;
    if (free_slots.empty()) {
      slot_id = slots.size();
      slots.emplace_back();
    } else {
      slot_id = free_slots.back();
      free_slots.pop_back();
    }
    Slot& slot = slots[slot_id];
    decode_chunk(record, slot.records);
    walk_chunk(slot.records, offset, [&](const Record& inner, const std::string& where) {
      if (inner.opcode != static_cast<uint8_t>(Opcode::Message)) return;
      ByteReader in(inner.content, "Message record in " + where);
      const detail::MessageRecord message = detail::parse_message(in);
      check_channel(message, inner.offset, where);
      if (wanted.count(message.channel_id) != 0 && in_window(message.log_time)) {
        heap.push(Pending{message.log_time, offset, inner.offset, slot_id, message});
        ++slot.pending;
      }
    });
    if (slot.pending == 0) free_slots.push_back(slot_id);
  };

  size_t next_chunk = 0;
  while (true) {
    while (next_chunk < chunks.size() &&
           (heap.empty() || chunks[next_chunk]->message_start_time <= heap.top().log_time)) {
      load_chunk(*chunks[next_chunk++]);
    }
    if (heap.empty()) break;
    const Pending top = heap.top();
    heap.pop();
    const Channel& channel = channels_.at(top.message.channel_id);
    const auto schema = schemas_.find(channel.schema_id);
    on_message(MessageView{channel, schema == schemas_.end() ? nullptr : &schema->second,
                           top.message.sequence, top.message.log_time, top.message.publish_time,
                           top.message.data.data, static_cast<size_t>(top.message.data.size)});
    if (top.slot != kFileSlot && --slots[top.slot].pending == 0) {
      slots[top.slot].records.clear();
      free_slots.push_back(top.slot);
    }
  }
}

}  // namespace adaptarm::recorder
