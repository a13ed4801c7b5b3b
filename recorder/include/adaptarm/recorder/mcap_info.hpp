#pragma once
// What `adaptarm info FILE.mcap` reports: the summary of a recording, indexed or recovered.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "adaptarm/recorder/mcap_reader.hpp"

namespace adaptarm::recorder {

struct ChannelInfo {
  uint16_t id = 0;
  std::string topic;
  std::string schema_name;  ///< empty for a schemaless channel
  std::string message_encoding;
  KeyValueMap metadata;  ///< Channel.metadata (the recorder's offered QoS and DDS type)
  uint64_t message_count = 0;
  uint64_t bytes = 0;  ///< message data bytes
  uint64_t start_time = 0;
  uint64_t end_time = 0;
  /// From Message.sequence (the recorder stores each topic's sample sequence there), counted in
  /// log-time order as SequenceGapCounter does.
  uint64_t missing = 0;
  uint64_t reordered = 0;
};

struct AttachmentInfo {
  std::string name;
  std::string media_type;
  uint64_t size = 0;  ///< data bytes
  uint32_t crc = 0;   ///< verified when the file was read (0: none stored)
  uint64_t log_time = 0;
};

struct McapInfo {
  uint64_t file_size = 0;
  ReadMode mode = ReadMode::Indexed;
  std::string index_error;  ///< why the summary was not usable (recovered files)
  RecoveryReport recovery;
  std::string profile;
  std::string library;
  uint64_t chunk_count = 0;
  std::map<std::string, uint64_t> chunks_by_compression;  ///< "" = uncompressed
  uint64_t message_count = 0;
  uint64_t start_time = 0;  ///< log time of the first message (0 if none)
  uint64_t end_time = 0;
  std::vector<ChannelInfo> channels;  ///< by channel id
  std::vector<Metadata> metadata;
  std::vector<AttachmentInfo> attachments;
  /// A chunk that failed while reading the messages (counts then stop there).
  std::string read_error;
};

/// Reads every message of `reader` to count them; never throws for a corrupt chunk (see
/// McapInfo::read_error).
McapInfo summarize(const McapReader& reader);

/// A human-readable multi-line report of `info`.
std::string format_info(const McapInfo& info);

}  // namespace adaptarm::recorder
