#include "adaptarm/report/recording_info.hpp"

#include <algorithm>
#include <cstdio>
#include <optional>
#include <sstream>

#include "adaptarm/recorder/recording.hpp"
#include "adaptarm/transport/cdr.hpp"
#include "recorded_layouts.hpp"

namespace adaptarm::report {
namespace {

template <class T>
std::optional<std::uint64_t> decoded_stamp(const recorder::MessageView& m, const transport::AbsentFields& absent) {
  T msg;
  if (!transport::cdr_decode_without(m.data, m.size, absent, msg)) return std::nullopt;
  return msg.stamp_ns;
}

/// stamp_ns of a message whose type has one (ParamRequest and ParamEvent have none); `absent`:
/// the fields its schema (an older build's IDL) lacks.
std::optional<std::uint64_t> stamp_of(const recorder::MessageView& m, const transport::AbsentFields& absent) {
  if (m.schema == nullptr) return std::nullopt;
  const std::string& type = m.schema->name;
  if (type == "adaptarm::msg::JointState") return decoded_stamp<msg::JointState>(m, absent);
  if (type == "adaptarm::msg::JointCommand") return decoded_stamp<msg::JointCommand>(m, absent);
  if (type == "adaptarm::msg::ControllerStatus") return decoded_stamp<msg::ControllerStatus>(m, absent);
  if (type == "adaptarm::msg::PlantTruth") return decoded_stamp<msg::PlantTruth>(m, absent);
  if (type == "adaptarm::msg::Disturbance") return decoded_stamp<msg::Disturbance>(m, absent);
  if (type == "adaptarm::msg::Event") return decoded_stamp<msg::Event>(m, absent);
  return std::nullopt;
}

std::string seconds(std::uint64_t ns) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6f", static_cast<double>(ns) * 1e-9);
  return text;
}

std::uint64_t parse_count(const std::string& text) {
  try {
    return std::stoull(text);
  } catch (const std::exception&) {
    return 0;  // a malformed count is shown as the raw metadata by format_info anyway
  }
}

}  // namespace

RecordingInfo inspect_recording(const recorder::McapReader& reader) {
  RecordingInfo info;
  info.mcap = recorder::summarize(reader);
  info.complete_chunks = reader.chunk_indexes().size();
  RecordedLayouts layouts;
  try {
    reader.read_messages({}, [&](const recorder::MessageView& m) {
      if (m.schema == nullptr) return;
      const std::optional<std::uint64_t> stamp = stamp_of(m, layouts.absent_in(*m.schema));
      if (!stamp) return;
      StackTimeRange& range = info.stack_time[m.channel.topic];
      range.first_ns = range.messages == 0 ? *stamp : std::min(range.first_ns, *stamp);
      range.last_ns = std::max(range.last_ns, *stamp);
      ++range.messages;
    });
  } catch (const recorder::McapError&) {
    // summarize() already recorded where reading stopped (McapInfo::read_error).
  }
  const auto recorder_metadata = std::find_if(info.mcap.metadata.begin(), info.mcap.metadata.end(),
                                              [](const recorder::Metadata& m) { return m.name == recorder::kRecordingMetadataName; });
  if (recorder_metadata != info.mcap.metadata.end()) {
    info.gap_source = GapSource::kRecorderMetadata;
    for (const recorder::ChannelInfo& channel : info.mcap.channels) {
      const auto& values = recorder_metadata->metadata;
      const auto missing = values.find(channel.topic + ".missing");
      const auto reordered = values.find(channel.topic + ".reordered");
      info.gaps[channel.topic] = {missing != values.end() ? parse_count(missing->second) : 0,
                                  reordered != values.end() ? parse_count(reordered->second) : 0};
    }
  } else {
    info.gap_source = GapSource::kRecomputed;
    for (const recorder::ChannelInfo& channel : info.mcap.channels) info.gaps[channel.topic] = {channel.missing, channel.reordered};
  }
  return info;
}

std::string format_recording_info(const RecordingInfo& info) {
  std::ostringstream out;
  out << recorder::format_info(info.mcap);
  if (!info.stack_time.empty()) {
    out << "stack time (stamp_ns):\n";
    for (const auto& [topic, range] : info.stack_time) {
      out << "  " << topic << "  " << seconds(range.first_ns) << " .. " << seconds(range.last_ns) << " s\n";
    }
  }
  std::uint64_t missing = 0, reordered = 0;
  for (const auto& [topic, gap] : info.gaps) {
    missing += gap.missing;
    reordered += gap.reordered;
  }
  out << "gaps:        " << (info.gap_source == GapSource::kRecorderMetadata
                                 ? "from the recorder's live counts (" + std::string(recorder::kRecordingMetadataName) + ")"
                                 : std::string("recomputed from Message.sequence (no recorder metadata)"))
      << ": " << (missing == 0 && reordered == 0 ? "nothing lost" : std::to_string(missing) + " missing, " +
                                                                       std::to_string(reordered) + " reordered")
      << "\n";
  for (const auto& [topic, gap] : info.gaps) {
    if (gap.missing != 0 || gap.reordered != 0) {
      out << "  " << topic << ": missing " << gap.missing << ", reordered " << gap.reordered << "\n";
    }
  }
  if (info.mcap.mode == recorder::ReadMode::Recovered) {
    const double percent = info.mcap.file_size > 0 ? 100.0 * static_cast<double>(info.mcap.recovery.valid_bytes) /
                                                         static_cast<double>(info.mcap.file_size)
                                                   : 0.0;
    char share[32];
    std::snprintf(share, sizeof share, "%.1f", percent);
    out << "recoverable: " << info.mcap.recovery.valid_bytes << " of " << info.mcap.file_size << " bytes (" << share
        << " %), " << info.complete_chunks << " complete chunks, " << info.mcap.message_count << " messages"
        << (info.mcap.recovery.complete ? "" : "; the rest (open chunk, summary, gap metadata) is lost") << "\n";
  }
  return out.str();
}

}  // namespace adaptarm::report
