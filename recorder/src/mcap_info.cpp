#include "adaptarm/recorder/mcap_info.hpp"

#include <cstdio>
#include <sstream>

#include "adaptarm/recorder/sequence_gaps.hpp"

namespace adaptarm::recorder {

McapInfo summarize(const McapReader& reader) {
  McapInfo info;
  info.file_size = reader.file_size();
  info.mode = reader.mode();
  info.index_error = reader.index_error();
  info.recovery = reader.recovery();
  info.profile = reader.header().profile;
  info.library = reader.header().library;
  info.chunk_count = reader.chunk_indexes().size();
  for (const ChunkIndex& chunk : reader.chunk_indexes()) ++info.chunks_by_compression[chunk.compression];
  info.metadata = reader.metadata();
  for (const Attachment& a : reader.attachments()) {
    info.attachments.push_back({a.name, a.media_type, a.data.size(), a.crc, a.log_time});
  }

  std::map<uint16_t, ChannelInfo> channels;
  std::map<uint16_t, SequenceGapCounter> gaps;
  for (const auto& [id, channel] : reader.channels()) {
    ChannelInfo& entry = channels[id];
    entry.id = id;
    entry.topic = channel.topic;
    entry.message_encoding = channel.message_encoding;
    entry.metadata = channel.metadata;
    const auto schema = reader.schemas().find(channel.schema_id);
    if (schema != reader.schemas().end()) entry.schema_name = schema->second.name;
  }
  try {
    reader.read_messages({}, [&](const MessageView& message) {
      ChannelInfo& entry = channels[message.channel.id];
      if (entry.message_count == 0) entry.start_time = message.log_time;
      entry.end_time = message.log_time;  // log-time order: the last one is the latest
      ++entry.message_count;
      entry.bytes += message.size;
      gaps[message.channel.id].add(message.sequence);
      if (info.message_count++ == 0) info.start_time = message.log_time;
      info.end_time = message.log_time;
    });
  } catch (const McapError& e) {
    info.read_error = e.what();
  }
  for (auto& [id, entry] : channels) {
    entry.missing = gaps[id].missing();
    entry.reordered = gaps[id].reordered();
    info.channels.push_back(entry);
  }
  return info;
}

namespace {

std::string seconds(uint64_t ns) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9f", static_cast<double>(ns) * 1e-9);
  return text;
}

}  // namespace

std::string format_info(const McapInfo& info) {
  std::ostringstream out;
  out << "file size:   " << info.file_size << " bytes\n";
  if (info.mode == ReadMode::Indexed) {
    out << "index:       complete (summary and CRCs valid)\n";
  } else {
    out << "index:       unusable: " << info.index_error << "\n";
    out << "recovered:   " << info.recovery.valid_bytes << " of " << info.file_size << " bytes readable";
    if (!info.recovery.stop_reason.empty()) out << "; stopped: " << info.recovery.stop_reason;
    out << "\n";
  }
  out << "library:     " << info.library << (info.profile.empty() ? "" : ", profile " + info.profile) << "\n";
  out << "chunks:      " << info.chunk_count;
  for (const auto& [compression, count] : info.chunks_by_compression) {
    out << "  " << (compression.empty() ? "none" : compression) << ": " << count;
  }
  out << "\n";
  out << "messages:    " << info.message_count << "\n";
  if (info.message_count > 0) {
    out << "time:        " << seconds(info.start_time) << " .. " << seconds(info.end_time) << " s ("
        << seconds(info.end_time - info.start_time) << " s)\n";
  }
  out << "channels:\n";
  for (const ChannelInfo& channel : info.channels) {
    out << "  " << channel.id << " " << channel.topic << "  [" << channel.schema_name << ", "
        << channel.message_encoding << "]  " << channel.message_count << " msgs, " << channel.bytes
        << " B, missing " << channel.missing << ", reordered " << channel.reordered << "\n";
    if (!channel.metadata.empty()) {
      out << "     ";
      for (const auto& [key, value] : channel.metadata) out << " " << key << "=" << value;
      out << "\n";
    }
  }
  if (!info.attachments.empty()) out << "attachments:\n";
  for (const AttachmentInfo& a : info.attachments) {
    char crc[16];
    std::snprintf(crc, sizeof crc, "%08x", a.crc);
    out << "  " << a.name << "  [" << a.media_type << "]  " << a.size << " B, crc "
        << (a.crc == 0 ? std::string("none") : std::string(crc) + " ok") << "\n";
  }
  for (const Metadata& metadata : info.metadata) {
    out << "metadata '" << metadata.name << "':\n";
    for (const auto& [key, value] : metadata.metadata) out << "  " << key << " = " << value << "\n";
  }
  if (!info.read_error.empty()) out << "read error:  " << info.read_error << "\n";
  return out.str();
}

}  // namespace adaptarm::recorder
