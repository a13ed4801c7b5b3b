#pragma once
// Recording: the DDS-free core of the recorder process. The process registers each topic, then
// calls on_message() from its raw-bytes subscription callbacks (any thread); Recording writes an
// MCAP file (docs/recording.md) and counts per-topic sequence gaps.

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

#include "adaptarm/recorder/mcap_sink.hpp"
#include "adaptarm/recorder/mcap_writer.hpp"
#include "adaptarm/recorder/sequence_gaps.hpp"

namespace adaptarm::recorder {

/// Name of the Metadata record holding the gap counts, written at close().
inline constexpr char kRecordingMetadataName[] = "adaptarm.recording";

struct RecordingOptions {
  McapWriterOptions writer;
  /// false: refuse to replace an existing file (the `record` default; --overwrite sets it).
  bool overwrite = true;
};

struct TopicStats {
  std::string topic;
  std::string type_name;
  uint64_t count = 0;      ///< messages recorded
  uint64_t missing = 0;    ///< sequence numbers skipped (see SequenceGapCounter)
  uint64_t reordered = 0;  ///< late or repeated sequence numbers
  uint64_t bytes = 0;      ///< message data bytes
};

struct RecordingStats {
  std::vector<TopicStats> topics;  ///< in add_topic() order
  uint64_t file_bytes = 0;         ///< written to the file so far (closed chunks)
  uint32_t chunks = 0;
  /// Messages refused (unknown topic, write error) and the first such error.
  uint64_t dropped = 0;
  std::string first_error;
};

class Recording {
 public:
  /// Creates `path` (std::runtime_error naming it if that fails) and writes the MCAP header.
  Recording(const std::string& path, RecordingOptions options = {});
  /// Records into `sink` (tests, benchmarks).
  Recording(std::unique_ptr<McapSink> sink, RecordingOptions options = {});
  /// close(), errors ignored.
  ~Recording();
  Recording(const Recording&) = delete;
  Recording& operator=(const Recording&) = delete;

  /// Registers `topic` with its IDL type name ("JointState") and the omgidl schema text (e.g.
  /// adaptarm_idl_text()); topics of one type share one Schema record. Throws
  /// std::invalid_argument for an empty or already registered topic or an empty type name.
  /// `channel_metadata` goes into the Channel record (the recorder puts the offered QoS and the DDS
  /// type there, see nodes/channel_metadata.hpp).
  void add_topic(const std::string& topic, const std::string& type_name, const std::string& schema_text,
                 const KeyValueMap& channel_metadata = {});

  /// Stores a file (robot, URDF, run YAML...) as an MCAP Attachment, logged at `time_ns`.
  /// Thread-safe; a write failure is returned and counted as the first error.
  Status add_attachment(const std::string& name, const std::string& media_type, const std::vector<uint8_t>& data,
                        uint64_t time_ns);
  /// Writes a Metadata record now (the run description); thread-safe.
  Status add_metadata(const std::string& name, const KeyValueMap& metadata);

  /// Records one CDR sample (encapsulation header included). `sequence` is the topic's sample
  /// sequence number (its low 32 bits become Message.sequence), `receive_time_ns` the log time.
  /// Thread-safe. Never throws: an unknown topic or a write failure is returned and counted.
  Status on_message(const std::string& topic, uint64_t sequence, uint64_t receive_time_ns,
                    uint64_t publish_time_ns, const uint8_t* data, size_t size);

  /// Closes the open chunk if it is older than the writer's chunk_max_age_ns at `now_ns` (call
  /// from a timer so a quiet topic's samples reach the file). Thread-safe.
  Status close_chunk_if_older(uint64_t now_ns);

  RecordingStats stats() const;

  /// Writes the "adaptarm.recording" Metadata (per topic: received, missing, reordered, bytes)
  /// and closes the file. Idempotent; later on_message() calls fail.
  Status close();

 private:
  struct Topic {
    TopicStats stats;
    uint16_t channel_id = 0;
    SequenceGapCounter gaps;
  };

  Status note_failure(Status status);  // counts a dropped message; needs mutex_

  mutable std::mutex mutex_;
  std::unique_ptr<McapSink> sink_;
  McapWriter writer_;
  std::vector<Topic> topics_;
  std::unordered_map<std::string, size_t> topic_index_;
  std::unordered_map<std::string, uint16_t> schema_ids_;  // by type name
  uint64_t dropped_ = 0;
  std::string first_error_;
  bool closed_ = false;
  Status close_status_ = Status::ok();
};

}  // namespace adaptarm::recorder
