#include "records.hpp"

#include "crc32.hpp"

namespace adaptarm::recorder::detail {
namespace {

/// Writes opcode and reserves the content length, runs `content`, then writes the length in.
template <typename Content>
void append_record(std::vector<uint8_t>& out, Opcode opcode, Content&& content) {
  ByteWriter w(out);
  w.u8(static_cast<uint8_t>(opcode));
  const size_t length_at = w.reserve_length_u64();
  content(w);
  w.patch_u64(length_at, out.size() - length_at - 8);
}

template <typename Value>
void append_u16_map(ByteWriter& w, std::vector<uint8_t>& out, const std::map<uint16_t, Value>& map) {
  const size_t length_at = out.size();
  w.u32(0);
  for (const auto& [key, value] : map) {
    w.u16(key);
    w.u64(value);
  }
  w.patch_u32(length_at, static_cast<uint32_t>(out.size() - length_at - 4));
}

std::map<uint16_t, uint64_t> parse_u16_u64_map(ByteReader& in, const char* field) {
  ByteReader entries(in.bytes_u32(field), "map");
  std::map<uint16_t, uint64_t> map;
  while (entries.remaining() > 0) {
    const uint16_t key = entries.u16(field);
    map[key] = entries.u64(field);
  }
  return map;
}

}  // namespace

void append_header(std::vector<uint8_t>& out, const Header& header) {
  append_record(out, Opcode::Header, [&](ByteWriter& w) {
    w.string(header.profile);
    w.string(header.library);
  });
}

void append_schema(std::vector<uint8_t>& out, const Schema& schema) {
  append_record(out, Opcode::Schema, [&](ByteWriter& w) {
    w.u16(schema.id);
    w.string(schema.name);
    w.string(schema.encoding);
    w.u32(static_cast<uint32_t>(schema.data.size()));
    w.raw(schema.data.data(), schema.data.size());
  });
}

void append_channel(std::vector<uint8_t>& out, const Channel& channel) {
  append_record(out, Opcode::Channel, [&](ByteWriter& w) {
    w.u16(channel.id);
    w.u16(channel.schema_id);
    w.string(channel.topic);
    w.string(channel.message_encoding);
    w.string_map(channel.metadata);
  });
}

void append_message(std::vector<uint8_t>& out, uint16_t channel_id, uint32_t sequence,
                    uint64_t log_time, uint64_t publish_time, const uint8_t* data, size_t size) {
  ByteWriter w(out);
  w.u8(static_cast<uint8_t>(Opcode::Message));
  w.u64(kMessageHeaderSize + size);
  w.u16(channel_id);
  w.u32(sequence);
  w.u64(log_time);
  w.u64(publish_time);
  w.raw(data, size);
}

void append_chunk(std::vector<uint8_t>& out, const ChunkRecord& chunk) {
  append_record(out, Opcode::Chunk, [&](ByteWriter& w) {
    w.u64(chunk.message_start_time);
    w.u64(chunk.message_end_time);
    w.u64(chunk.uncompressed_size);
    w.u32(chunk.uncompressed_crc);
    w.string(chunk.compression);
    w.u64(chunk.records.size);
    w.raw(chunk.records.data, chunk.records.size);
  });
}

void append_message_index(std::vector<uint8_t>& out, const MessageIndex& index) {
  append_record(out, Opcode::MessageIndex, [&](ByteWriter& w) {
    w.u16(index.channel_id);
    w.u32(static_cast<uint32_t>(index.records.size() * 16));
    for (const MessageIndexEntry& entry : index.records) {
      w.u64(entry.log_time);
      w.u64(entry.offset);
    }
  });
}

void append_chunk_index(std::vector<uint8_t>& out, const ChunkIndex& index) {
  append_record(out, Opcode::ChunkIndex, [&](ByteWriter& w) {
    w.u64(index.message_start_time);
    w.u64(index.message_end_time);
    w.u64(index.chunk_start_offset);
    w.u64(index.chunk_length);
    append_u16_map(w, out, index.message_index_offsets);
    w.u64(index.message_index_length);
    w.string(index.compression);
    w.u64(index.compressed_size);
    w.u64(index.uncompressed_size);
  });
}

void append_statistics(std::vector<uint8_t>& out, const Statistics& s) {
  append_record(out, Opcode::Statistics, [&](ByteWriter& w) {
    w.u64(s.message_count);
    w.u16(s.schema_count);
    w.u32(s.channel_count);
    w.u32(s.attachment_count);
    w.u32(s.metadata_count);
    w.u32(s.chunk_count);
    w.u64(s.message_start_time);
    w.u64(s.message_end_time);
    append_u16_map(w, out, s.channel_message_counts);
  });
}

void append_metadata(std::vector<uint8_t>& out, const Metadata& metadata) {
  append_record(out, Opcode::Metadata, [&](ByteWriter& w) {
    w.string(metadata.name);
    w.string_map(metadata.metadata);
  });
}

namespace {

void append_attachment_fields(ByteWriter& w, const Attachment& a) {
  w.u64(a.log_time);
  w.u64(a.create_time);
  w.string(a.name);
  w.string(a.media_type);
  w.u64(a.data.size());
  w.raw(a.data.data(), a.data.size());
}

}  // namespace

uint32_t attachment_crc(const Attachment& attachment) {
  std::vector<uint8_t> fields;
  ByteWriter w(fields);
  append_attachment_fields(w, attachment);
  return crc32_update(0, fields.data(), fields.size());
}

void append_attachment(std::vector<uint8_t>& out, const Attachment& attachment) {
  append_record(out, Opcode::Attachment, [&](ByteWriter& w) {
    append_attachment_fields(w, attachment);
    w.u32(attachment.crc);
  });
}

void append_attachment_index(std::vector<uint8_t>& out, const AttachmentIndex& index) {
  append_record(out, Opcode::AttachmentIndex, [&](ByteWriter& w) {
    w.u64(index.offset);
    w.u64(index.length);
    w.u64(index.log_time);
    w.u64(index.create_time);
    w.u64(index.data_size);
    w.string(index.name);
    w.string(index.media_type);
  });
}

void append_metadata_index(std::vector<uint8_t>& out, const MetadataIndex& index) {
  append_record(out, Opcode::MetadataIndex, [&](ByteWriter& w) {
    w.u64(index.offset);
    w.u64(index.length);
    w.string(index.name);
  });
}

void append_summary_offset(std::vector<uint8_t>& out, const SummaryOffset& offset) {
  append_record(out, Opcode::SummaryOffset, [&](ByteWriter& w) {
    w.u8(offset.group_opcode);
    w.u64(offset.group_start);
    w.u64(offset.group_length);
  });
}

void append_data_end(std::vector<uint8_t>& out, uint32_t data_section_crc) {
  append_record(out, Opcode::DataEnd, [&](ByteWriter& w) { w.u32(data_section_crc); });
}

void append_footer_prefix(std::vector<uint8_t>& out, uint64_t summary_start,
                          uint64_t summary_offset_start) {
  ByteWriter w(out);
  w.u8(static_cast<uint8_t>(Opcode::Footer));
  w.u64(kFooterContentSize);
  w.u64(summary_start);
  w.u64(summary_offset_start);
}

Header parse_header(ByteReader& in) {
  Header header;
  header.profile = in.string("profile");
  header.library = in.string("library");
  return header;
}

Schema parse_schema(ByteReader& in) {
  Schema schema;
  schema.id = in.u16("id");
  schema.name = in.string("name");
  schema.encoding = in.string("encoding");
  const ByteView data = in.bytes_u32("data");
  schema.data.assign(data.data, data.data + data.size);
  return schema;
}

Channel parse_channel(ByteReader& in) {
  Channel channel;
  channel.id = in.u16("id");
  channel.schema_id = in.u16("schema_id");
  channel.topic = in.string("topic");
  channel.message_encoding = in.string("message_encoding");
  channel.metadata = in.string_map("metadata");
  return channel;
}

MessageRecord parse_message(ByteReader& in) {
  MessageRecord message;
  message.channel_id = in.u16("channel_id");
  message.sequence = in.u32("sequence");
  message.log_time = in.u64("log_time");
  message.publish_time = in.u64("publish_time");
  message.data = in.rest();
  return message;
}

ChunkRecord parse_chunk(ByteReader& in) {
  ChunkRecord chunk;
  chunk.message_start_time = in.u64("message_start_time");
  chunk.message_end_time = in.u64("message_end_time");
  chunk.uncompressed_size = in.u64("uncompressed_size");
  chunk.uncompressed_crc = in.u32("uncompressed_crc");
  chunk.compression = in.string("compression");
  chunk.records = in.bytes_u64("records");
  return chunk;
}

MessageIndex parse_message_index(ByteReader& in) {
  MessageIndex index;
  index.channel_id = in.u16("channel_id");
  ByteReader entries(in.bytes_u32("records"), "MessageIndex records");
  index.records.reserve(entries.remaining() / 16);
  while (entries.remaining() > 0) {
    MessageIndexEntry entry;
    entry.log_time = entries.u64("log_time");
    entry.offset = entries.u64("offset");
    index.records.push_back(entry);
  }
  return index;
}

ChunkIndex parse_chunk_index(ByteReader& in) {
  ChunkIndex index;
  index.message_start_time = in.u64("message_start_time");
  index.message_end_time = in.u64("message_end_time");
  index.chunk_start_offset = in.u64("chunk_start_offset");
  index.chunk_length = in.u64("chunk_length");
  index.message_index_offsets = parse_u16_u64_map(in, "message_index_offsets");
  index.message_index_length = in.u64("message_index_length");
  index.compression = in.string("compression");
  index.compressed_size = in.u64("compressed_size");
  index.uncompressed_size = in.u64("uncompressed_size");
  return index;
}

Statistics parse_statistics(ByteReader& in) {
  Statistics s;
  s.message_count = in.u64("message_count");
  s.schema_count = in.u16("schema_count");
  s.channel_count = in.u32("channel_count");
  s.attachment_count = in.u32("attachment_count");
  s.metadata_count = in.u32("metadata_count");
  s.chunk_count = in.u32("chunk_count");
  s.message_start_time = in.u64("message_start_time");
  s.message_end_time = in.u64("message_end_time");
  s.channel_message_counts = parse_u16_u64_map(in, "channel_message_counts");
  return s;
}

Metadata parse_metadata(ByteReader& in) {
  Metadata metadata;
  metadata.name = in.string("name");
  metadata.metadata = in.string_map("metadata");
  return metadata;
}

Attachment parse_attachment(ByteReader& in) {
  Attachment a;
  a.log_time = in.u64("log_time");
  a.create_time = in.u64("create_time");
  a.name = in.string("name");
  a.media_type = in.string("media_type");
  const ByteView data = in.bytes_u64("data");
  a.data.assign(data.data, data.data + data.size);
  a.crc = in.u32("crc");
  return a;
}

AttachmentIndex parse_attachment_index(ByteReader& in) {
  AttachmentIndex index;
  index.offset = in.u64("offset");
  index.length = in.u64("length");
  index.log_time = in.u64("log_time");
  index.create_time = in.u64("create_time");
  index.data_size = in.u64("data_size");
  index.name = in.string("name");
  index.media_type = in.string("media_type");
  return index;
}

MetadataIndex parse_metadata_index(ByteReader& in) {
  MetadataIndex index;
  index.offset = in.u64("offset");
  index.length = in.u64("length");
  index.name = in.string("name");
  return index;
}

SummaryOffset parse_summary_offset(ByteReader& in) {
  SummaryOffset offset;
  offset.group_opcode = in.u8("group_opcode");
  offset.group_start = in.u64("group_start");
  offset.group_length = in.u64("group_length");
  return offset;
}

uint32_t parse_data_end(ByteReader& in) { return in.u32("data_section_crc"); }

Footer parse_footer(ByteReader& in) {
  Footer footer;
  footer.summary_start = in.u64("summary_start");
  footer.summary_offset_start = in.u64("summary_offset_start");
  footer.summary_crc = in.u32("summary_crc");
  return footer;
}

}  // namespace adaptarm::recorder::detail
