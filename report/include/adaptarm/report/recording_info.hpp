#pragma once
// `adaptarm info FILE.mcap`: the recorder's summary (recorder::format_info) plus what a user of
// the stack asks next: the stack-time range, where the gap counts come from, and for a file
// whose recorder was killed, what is recoverable.
#include <cstdint>
#include <map>
#include <string>

#include "adaptarm/recorder/mcap_info.hpp"

namespace adaptarm::report {

/// Per topic: the range of the messages' own stamp_ns (stack time), for types that have one.
struct StackTimeRange {
  std::uint64_t first_ns = 0, last_ns = 0;  ///< smallest and largest stamp
  std::uint64_t messages = 0;
};

/// Where the per-topic gap counts come from.
enum class GapSource {
  kRecorderMetadata,  ///< the recorder's live counts ("adaptarm.recording" metadata, written at close)
  kRecomputed,        ///< recomputed from Message.sequence (no metadata: e.g. a killed recorder)
};

struct GapCount {
  std::uint64_t missing = 0, reordered = 0;
};

struct RecordingInfo {
  recorder::McapInfo mcap;
  std::map<std::string, StackTimeRange> stack_time;  ///< by topic
  GapSource gap_source = GapSource::kRecomputed;
  std::map<std::string, GapCount> gaps;  ///< by topic
  /// Chunks the indexed reader listed or the recovering walk found complete.
  std::uint64_t complete_chunks = 0;
};

/// Never throws for a corrupt chunk (McapInfo::read_error says where reading stopped).
RecordingInfo inspect_recording(const recorder::McapReader& reader);

/// format_info() of the MCAP part, then stack time, gaps and (recovered files) what is recoverable.
std::string format_recording_info(const RecordingInfo& info);

}  // namespace adaptarm::report
