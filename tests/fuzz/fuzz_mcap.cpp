// libFuzzer target: the MCAP reader, indexed with fallback to recovery, then every message read.
// A damaged file must end in recorder::McapError (offset and record named); a crash, a sanitizer
// report, any other exception or an allocation over libFuzzer's -malloc_limit_mb is a finding.
#include <cstdint>
#include <vector>

#include "adaptarm/recorder/mcap_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace adaptarm::recorder;
  try {
    const McapReader reader = McapReader::read(std::vector<uint8_t>(data, data + size));
    size_t bytes = 0;
    reader.read_messages({}, [&](const MessageView& m) { bytes += m.size; });
    for (const ChunkIndex& chunk : reader.chunk_indexes()) reader.read_message_indexes(chunk);
  } catch (const McapError&) {
  }
  return 0;
}
