#include "adaptarm/recorder/mcap_writer.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "compression.hpp"
#include "crc32.hpp"
#include "records.hpp"

namespace adaptarm::recorder {

using detail::ByteView;

namespace {

struct ChannelState {
  Channel channel;
  bool in_open_chunk = false;
  bool in_some_chunk = false;  // its Channel record was repeated in a chunk
  std::vector<MessageIndexEntry> open_chunk_index;  // entries of the open chunk
};

}  // namespace

struct McapWriter::State {
  State(McapSink& sink_in, McapWriterOptions options_in)
      : sink(sink_in),
        options(std::move(options_in)),
        compressor(options.compression, options.zstd_level) {}

  McapSink& sink;
  McapWriterOptions options;
  detail::Compressor compressor;

  uint64_t offset = 0;    // bytes handed to the sink
  uint32_t data_crc = 0;  // CRC of those bytes while still in the data section
  Status health = Status::ok();  // the first error sticks
  bool closed = false;

  std::vector<Schema> schemas;          // id = index + 1
  std::vector<ChannelState> channels;   // id = index + 1
  std::vector<bool> schema_in_some_chunk;  // repeated in a chunk already

  // The open chunk.
  std::vector<uint8_t> chunk_records;
  std::vector<uint16_t> chunk_channel_ids;
  uint64_t chunk_message_count = 0;
  uint64_t chunk_start_time = 0;
  uint64_t chunk_end_time = 0;

  std::vector<uint8_t> compressed;  // reused buffers
  std::vector<uint8_t> out;

  std::vector<ChunkIndex> chunk_indexes;
  std::vector<AttachmentIndex> attachment_indexes;
  std::vector<MetadataIndex> metadata_indexes;
  Statistics statistics;

  /// Hands `bytes` to the sink; the first error sticks and is returned from then on.
  Status emit(const std::vector<uint8_t>& bytes) {
    if (!health) return health;
    Status status = sink.write(bytes.data(), bytes.size());
    if (!status) {
      health = Status::error("MCAP write at file offset " + std::to_string(offset) + ": " +
                              status.message());
      return health;
    }
    data_crc = detail::crc32_update(data_crc, bytes.data(), bytes.size());
    offset += bytes.size();
    return status;
  }

  void throw_if_failed() const {
    if (!health) throw std::runtime_error(health.message());
  }
};

McapWriter::McapWriter(McapSink& sink, McapWriterOptions options) {
  if (options.chunk_size == 0) throw std::invalid_argument("McapWriterOptions.chunk_size is 0");
  state_ = std::make_unique<State>(sink, std::move(options));
  State& s = *state_;
  s.out.assign(std::begin(kMagic), std::end(kMagic));
  detail::append_header(s.out, Header{s.options.profile, s.options.library});
  s.emit(s.out);
  s.throw_if_failed();
}

McapWriter::~McapWriter() {
  if (state_ && !state_->closed) close();
}

uint16_t McapWriter::add_schema(const std::string& name, const std::string& encoding,
                                const std::vector<uint8_t>& data) {
  State& s = *state_;
  if (name.empty()) throw std::invalid_argument("add_schema: empty schema name");
  if (s.closed) throw std::logic_error("add_schema('" + name + "') after close()");
  if (s.schemas.size() >= std::numeric_limits<uint16_t>::max()) {
    throw std::invalid_argument("add_schema('" + name + "'): more than 65535 schemas");
  }
  Schema schema{static_cast<uint16_t>(s.schemas.size() + 1), name, encoding, data};
  s.out.clear();
  detail::append_schema(s.out, schema);
  s.emit(s.out);
  s.throw_if_failed();
  s.schemas.push_back(std::move(schema));
  s.schema_in_some_chunk.push_back(false);
  return s.schemas.back().id;
}

uint16_t McapWriter::add_channel(const std::string& topic, uint16_t schema_id,
                                 const std::string& message_encoding, const KeyValueMap& metadata) {
  State& s = *state_;
  if (topic.empty()) throw std::invalid_argument("add_channel: empty topic");
  if (schema_id > s.schemas.size()) {
    throw std::invalid_argument("add_channel('" + topic + "'): unknown schema id " +
                                std::to_string(schema_id));
  }
  if (s.closed) throw std::logic_error("add_channel('" + topic + "') after close()");
  if (s.channels.size() >= std::numeric_limits<uint16_t>::max()) {
    throw std::invalid_argument("add_channel('" + topic + "'): more than 65535 channels");
  }
  ChannelState state;
  state.channel = Channel{static_cast<uint16_t>(s.channels.size() + 1), schema_id, topic,
                          message_encoding, metadata};
  s.out.clear();
  detail::append_channel(s.out, state.channel);
  s.emit(s.out);
  s.throw_if_failed();
  s.statistics.channel_message_counts[state.channel.id] = 0;
  s.channels.push_back(std::move(state));
  return s.channels.back().channel.id;
}

Status McapWriter::add_metadata(const std::string& name, const KeyValueMap& metadata) {
  State& s = *state_;
  if (s.closed) return Status::error("add_metadata('" + name + "') after close()");
  s.out.clear();
  detail::append_metadata(s.out, Metadata{name, metadata});
  const uint64_t record_offset = s.offset;
  Status status = s.emit(s.out);
  if (status) {
    s.metadata_indexes.push_back(MetadataIndex{record_offset, s.out.size(), name});
    ++s.statistics.metadata_count;
  }
  return status;
}

Status McapWriter::add_attachment(const std::string& name, const std::string& media_type,
                                  const std::vector<uint8_t>& data, uint64_t log_time_ns, uint64_t create_time_ns) {
  State& s = *state_;
  if (name.empty()) throw std::invalid_argument("add_attachment: empty attachment name");
  if (s.closed) return Status::error("add_attachment('" + name + "') after close()");
  Attachment attachment{log_time_ns, create_time_ns, name, media_type, data, 0};
  attachment.crc = detail::attachment_crc(attachment);
  s.out.clear();
  detail::append_attachment(s.out, attachment);
  const uint64_t record_offset = s.offset;
  Status status = s.emit(s.out);
  if (status) {
    s.attachment_indexes.push_back(
        AttachmentIndex{record_offset, s.out.size(), log_time_ns, create_time_ns, data.size(), name, media_type});
    ++s.statistics.attachment_count;
  }
  return status;
}

Status McapWriter::write(uint16_t channel_id, uint32_t sequence, uint64_t log_time_ns,
                         uint64_t publish_time_ns, const uint8_t* data, size_t size) {
  State& s = *state_;
  if (!s.health) return s.health;
  if (s.closed) return Status::error("write on channel " + std::to_string(channel_id) + " after close()");
  if (channel_id == 0 || channel_id > s.channels.size()) {
    return Status::error("write: unknown channel id " + std::to_string(channel_id));
  }
  ChannelState& channel = s.channels[channel_id - 1];
  if (!channel.in_some_chunk) {  // the first chunk of this channel describes it
    const uint16_t schema_id = channel.channel.schema_id;
    if (schema_id != 0 && !s.schema_in_some_chunk[schema_id - 1]) {
      detail::append_schema(s.chunk_records, s.schemas[schema_id - 1]);
      s.schema_in_some_chunk[schema_id - 1] = true;
    }
    detail::append_channel(s.chunk_records, channel.channel);
    channel.in_some_chunk = true;
  }
  if (!channel.in_open_chunk) {
    channel.in_open_chunk = true;
    s.chunk_channel_ids.push_back(channel_id);
  }
  if (s.chunk_message_count == 0) {
    s.chunk_start_time = s.chunk_end_time = log_time_ns;
  } else {
    s.chunk_start_time = std::min(s.chunk_start_time, log_time_ns);
    s.chunk_end_time = std::max(s.chunk_end_time, log_time_ns);
  }
  channel.open_chunk_index.push_back(MessageIndexEntry{log_time_ns, s.chunk_records.size()});
  detail::append_message(s.chunk_records, channel_id, sequence, log_time_ns, publish_time_ns, data,
                         size);
  ++s.chunk_message_count;

  Statistics& stats = s.statistics;
  if (stats.message_count == 0) {
    stats.message_start_time = stats.message_end_time = log_time_ns;
  } else {
    stats.message_start_time = std::min(stats.message_start_time, log_time_ns);
    stats.message_end_time = std::max(stats.message_end_time, log_time_ns);
  }
  ++stats.message_count;
  ++stats.channel_message_counts[channel_id];

  if (s.chunk_records.size() >= s.options.chunk_size) return flush_chunk();
  return close_chunk_if_older(log_time_ns);
}

Status McapWriter::close_chunk_if_older(uint64_t now_log_time_ns) {
  const State& s = *state_;
  const uint64_t max_age = s.options.chunk_max_age_ns;
  if (max_age == 0 || s.chunk_message_count == 0 || now_log_time_ns < s.chunk_start_time ||
      now_log_time_ns - s.chunk_start_time < max_age) {
    return s.health;
  }
  return flush_chunk();
}

Status McapWriter::flush_chunk() {
  State& s = *state_;
  if (!s.health || s.chunk_message_count == 0) return s.health;

  const uint32_t crc = detail::crc32_update(0, s.chunk_records.data(), s.chunk_records.size());
  try {
    s.compressor.compress(s.chunk_records, s.compressed);
  } catch (const std::exception& e) {
    s.health = Status::error(std::string("chunk compression: ") + e.what());
    return s.health;
  }
  ChunkIndex index;
  index.message_start_time = s.chunk_start_time;
  index.message_end_time = s.chunk_end_time;
  index.chunk_start_offset = s.offset;
  index.compression = compression_name(s.options.compression);
  index.compressed_size = s.compressed.size();
  index.uncompressed_size = s.chunk_records.size();

  s.out.clear();
  detail::append_chunk(s.out, detail::ChunkRecord{s.chunk_start_time, s.chunk_end_time,
                                                  s.chunk_records.size(), crc, index.compression,
                                                  ByteView{s.compressed.data(), s.compressed.size(), 0}});
  index.chunk_length = s.out.size();

  // One MessageIndex per channel of the chunk, in channel id order, entries in log-time order.
  std::sort(s.chunk_channel_ids.begin(), s.chunk_channel_ids.end());
  for (const uint16_t id : s.chunk_channel_ids) {
    ChannelState& channel = s.channels[id - 1];
    auto& entries = channel.open_chunk_index;
    const auto by_time = [](const MessageIndexEntry& a, const MessageIndexEntry& b) {
      return a.log_time < b.log_time;
    };
    if (!std::is_sorted(entries.begin(), entries.end(), by_time)) {
      std::stable_sort(entries.begin(), entries.end(), by_time);
    }
    index.message_index_offsets[id] = s.offset + s.out.size();
    detail::append_message_index(s.out, MessageIndex{id, entries});
    entries.clear();
    channel.in_open_chunk = false;
  }
  index.message_index_length = s.out.size() - index.chunk_length;

  s.chunk_records.clear();
  s.chunk_channel_ids.clear();
  s.chunk_message_count = 0;

  Status status = s.emit(s.out);  // the chunk and its indexes in one write(2)
  if (status) {
    s.chunk_indexes.push_back(std::move(index));
    ++s.statistics.chunk_count;
  }
  return status;
}

Status McapWriter::close() {
  State& s = *state_;
  if (s.closed) return s.health;
  flush_chunk();
  s.closed = true;
  if (!s.health) {
    s.sink.close();
    return s.health;
  }

  s.out.clear();
  detail::append_data_end(s.out, s.data_crc);
  s.emit(s.out);

  const uint64_t summary_start = s.offset;
  std::vector<uint8_t>& summary = s.out;
  summary.clear();
  std::vector<detail::SummaryOffset> groups;
  const auto group = [&](Opcode opcode, const auto& append_all) {
    const size_t start = summary.size();
    append_all();
    if (summary.size() > start) {
      groups.push_back({static_cast<uint8_t>(opcode), summary_start + start, summary.size() - start});
    }
  };
  group(Opcode::Schema, [&] {
    for (const Schema& schema : s.schemas) detail::append_schema(summary, schema);
  });
  group(Opcode::Channel, [&] {
    for (const ChannelState& channel : s.channels) detail::append_channel(summary, channel.channel);
  });
  group(Opcode::ChunkIndex, [&] {
    for (const ChunkIndex& index : s.chunk_indexes) detail::append_chunk_index(summary, index);
  });
  group(Opcode::AttachmentIndex, [&] {
    for (const AttachmentIndex& index : s.attachment_indexes) detail::append_attachment_index(summary, index);
  });
  group(Opcode::MetadataIndex, [&] {
    for (const MetadataIndex& index : s.metadata_indexes) detail::append_metadata_index(summary, index);
  });
  group(Opcode::Statistics, [&] {
    Statistics stats = s.statistics;
    stats.schema_count = static_cast<uint16_t>(s.schemas.size());
    stats.channel_count = static_cast<uint32_t>(s.channels.size());
    detail::append_statistics(summary, stats);
  });
  const uint64_t summary_offset_start = summary_start + summary.size();
  for (const detail::SummaryOffset& offset : groups) detail::append_summary_offset(summary, offset);
  detail::append_footer_prefix(summary, summary_start, summary_offset_start);
  const uint32_t summary_crc = detail::crc32_update(0, summary.data(), summary.size());
  detail::ByteWriter(summary).u32(summary_crc);
  summary.insert(summary.end(), std::begin(kMagic), std::end(kMagic));
  s.emit(summary);

  Status sink_status = s.sink.close();
  if (s.health && !sink_status) s.health = sink_status;
  return s.health;
}

uint64_t McapWriter::bytes_written() const { return state_->offset; }
uint64_t McapWriter::message_count() const { return state_->statistics.message_count; }
uint32_t McapWriter::chunk_count() const { return state_->statistics.chunk_count; }

}  // namespace adaptarm::recorder
