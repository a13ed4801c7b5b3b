#include "adaptarm/recorder/mcap_types.hpp"

#include <cstdio>

namespace adaptarm::recorder {

const char* compression_name(Compression compression) {
  switch (compression) {
    case Compression::None: return "";
    case Compression::Zstd: return "zstd";
    case Compression::Lz4: return "lz4";
  }
  return "?";
}

Compression parse_compression(const std::string& name) {
  if (name.empty() || name == "none") return Compression::None;
  if (name == "zstd") return Compression::Zstd;
  if (name == "lz4") return Compression::Lz4;
  throw std::invalid_argument("unknown compression '" + name + "' (expected none, zstd or lz4)");
}

std::string opcode_name(uint8_t opcode) {
  static const char* const kNames[] = {
      nullptr,       "Header",     "Footer",         "Schema",     "Channel",
      "Message",     "Chunk",      "MessageIndex",   "ChunkIndex", "Attachment",
      "AttachmentIndex", "Statistics", "Metadata",   "MetadataIndex", "SummaryOffset",
      "DataEnd"};
  if (opcode >= 1 && opcode <= 0x0F) return kNames[opcode];
  char text[24];
  std::snprintf(text, sizeof text, "opcode 0x%02X", opcode);
  return text;
}

McapError::McapError(uint64_t offset, std::string record, const std::string& problem)
    : std::runtime_error("MCAP offset " + std::to_string(offset) + " (" + record + "): " + problem),
      offset_(offset),
      record_(std::move(record)) {}

}  // namespace adaptarm::recorder
