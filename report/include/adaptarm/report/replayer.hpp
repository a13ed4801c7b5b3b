#pragma once
// `adaptarm replay`: republishes the recorded bytes (no decode/re-encode) on their topics with
// their original spacing, like `ros2 bag play`. The pacing clock is injected so tests need no
// sleeping.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "adaptarm/stack/stack_qos.hpp"
#include "adaptarm/recorder/mcap_reader.hpp"
#include "adaptarm/transport/cdr.hpp"
#include "adaptarm/transport/participant.hpp"

namespace adaptarm::report {

/// Time source of the pacing: steady time in ns (any origin).
class ReplayClock {
 public:
  virtual ~ReplayClock() = default;
  virtual std::int64_t now_ns() = 0;
  /// Returns at `deadline_ns` or soon after; may return early (the replayer re-checks).
  virtual void sleep_until_ns(std::int64_t deadline_ns) = 0;
};

/// std::chrono::steady_clock and std::this_thread::sleep_until.
class SteadyReplayClock : public ReplayClock {
 public:
  std::int64_t now_ns() override;
  void sleep_until_ns(std::int64_t deadline_ns) override;
};

struct ReplayOptions {
  double rate = 1.0;  ///< > 0; log-time deltas are scaled by 1/rate
  bool loop = false;  ///< start over after the last message until stopped
  /// Topic suffixes ("joint_state") or recorded topic names ("adaptarm/joint_state"); empty = all.
  std::vector<std::string> topics;
  double start_offset_s = 0;  ///< skip the first S seconds of log time (from the first message)
  /// > 0: after the first sample of each topic, wait up to this long until every matched reader
  /// acknowledged it. A writer reports a match when it discovered the reader, possibly before
  /// the reader discovered the writer; samples sent in between were seen lost at the start of a
  /// replay into a recorder. An acknowledgment means both sides have matched.
  double first_ack_timeout_s = 0;
};

struct ReplayProgress {
  std::uint64_t published = 0;  ///< messages so far (all loops)
  std::uint64_t per_loop = 0;   ///< messages one pass publishes
  int loop = 0;                 ///< 0-based pass
  double log_time_s = 0;        ///< position in the recording, from its first message
  double duration_s = 0;        ///< log-time span of the recording
};

/// One recorded channel and where it is replayed.
struct ReplayTopic {
  std::string recorded_topic;  ///< "adaptarm/joint_state"
  std::string suffix;          ///< "joint_state"; published as participant prefix + suffix
  std::string type_name;       ///< "adaptarm::msg::JointState"
  std::uint64_t messages = 0;  ///< in the replayed window
  transport::QosProfile qos;   ///< what the replayer offers (replay_qos)
  bool qos_recorded = false;   ///< the recording had the channel's offered QoS (else the stack default)
  /// Fields today's type has and the recording's schema lacks (an older build wrote it): each
  /// sample is re-encoded in today's layout, the fields empty, so today's readers decode it.
  transport::AbsentFields absent_fields;
};

/// Least writer history the replayer keeps: the lockstep depth, so a reliable reader that
/// acknowledges late (a recorder at 1 kHz) loses nothing.
inline constexpr int kReplayMinDepth = 16384;

/// What the replayer offers on a channel: the QoS the recorded writers offered (its
/// Channel.metadata; for a file without it, the stack's QoS of the topic), raised to reliable,
/// transient-local and a history of at least kReplayMinDepth. Offered ≥ requested matches, so this
/// strongest offer matches every reader: a lockstep recorder (reliable, transient-local) as well
/// as a realtime controller (best-effort, volatile); a best-effort reader is served best-effort.
/// The recorded deadline and history kind are kept. `recorded` tells whether the metadata had it.
transport::QosProfile replay_qos(const recorder::Channel& channel, const std::string& suffix,
                                 const stack::StackSettings& stack, bool* recorded = nullptr);

class Replayer {
 public:
  /// Creates one raw publisher per selected channel with replay_qos(). Throws
  /// std::invalid_argument for a bad rate/offset or a --topics entry matching no channel.
  /// Channels of unknown type or topic are skipped (see skipped()).
  Replayer(const recorder::McapReader& reader, transport::Participant& participant, const stack::StackSettings& stack,
           ReplayOptions options, ReplayClock& clock);
  ~Replayer();

  const std::vector<ReplayTopic>& topics() const { return topics_; }
  /// Recorded topics not replayed and why ("adaptarm/foo: not an adaptarm topic").
  const std::vector<std::string>& skipped() const { return skipped_; }

  /// Waits until every replayed topic has a matched reader, at most `timeout` (wall time);
  /// returns the topics still without one. Gives up early when `stop` is set.
  std::vector<std::string> wait_for_readers(std::chrono::milliseconds timeout, const std::atomic<bool>& stop);

  /// Publishes until the end (or forever with loop) or until `stop` is set; `on_progress` after
  /// every message. Returns the number of messages published. Throws std::runtime_error naming
  /// the topic if the middleware refuses a sample.
  std::uint64_t run(const std::atomic<bool>& stop, const std::function<void(const ReplayProgress&)>& on_progress = {});

  /// Waits until every matched reader acknowledged everything published (reliable readers), at
  /// most `timeout`; true if all did. Call before exiting, or the last samples die with the writers.
  bool flush(std::chrono::milliseconds timeout);

 private:
  const recorder::McapReader& reader_;
  ReplayOptions options_;
  ReplayClock& clock_;
  std::vector<ReplayTopic> topics_;
  std::vector<std::string> skipped_;
  std::vector<std::unique_ptr<transport::RawPublisher>> publishers_;  ///< by topics_ index
  std::vector<int> publisher_of_channel_;                             ///< by channel id, -1: not replayed
  std::uint64_t window_start_ = 0, window_end_ = 0;                   ///< log times replayed
  std::uint64_t per_loop_ = 0;
  double duration_s_ = 0;
};

}  // namespace adaptarm::report
