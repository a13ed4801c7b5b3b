#pragma once
// What every node shares: the stack settings, message <-> Eigen conversion, events, shutdown.
#include <Eigen/Core>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "adaptarm/controller/parameters.hpp"
#include "adaptarm/nodes/roster.hpp"
#include "adaptarm/transport/participant.hpp"

namespace adaptarm::nodes {

/// Settings every process of one stack agrees on.
struct StackSettings {
  transport::ClockMode mode = transport::ClockMode::kLockstep;
  double control_period = 1e-3;  ///< s
  /// Lockstep: a controller that answered none of the plant's re-sends of a state for this long
  /// (wall time) is gone (deadline missed, safe mode): the loop's heartbeat, not a data gap, so
  /// lost samples and link cuts shorter than this only make the plant wait. Realtime deadlines
  /// are multiples of the period (SPEC §4).
  double lockstep_deadline_s = 2.0;
  /// Who is in the stack (empty: not known, the processes' own reader counts apply).
  Roster roster;
  /// How long a process waits for its peers before it fails naming who is missing (0: forever).
  double start_timeout_s = static_cast<double>(kDefaultStartTimeout.count());
  /// A secure participant whose peers have not all matched after this long gives up on its
  /// handshakes: the node returns kRecreateParticipant and the process starts over on a new
  /// participant (new GUID, fresh handshakes). 0: never (set by the process main per attempt).
  double rediscover_after_s = 0;
};

/// What a node's run() returns when its stack did not assemble within
/// StackSettings::rediscover_after_s: never an exit code, the process main recreates the
/// participant and the node (a Fast DDS 2.9 handshake that stalled: docs/security.md).
inline constexpr int kRecreateParticipant = -1;

/// "joint_state 2 of 3 readers (roster: controller, supervisor, recorder)": what a wait for
/// `topic`'s readers still lacks, for the log line or the error of a start that timed out.
std::string readers_missing(std::string_view topic, int matched, int wanted, const StackSettings& stack);

/// A process whose stack did not assemble within StackSettings::start_timeout_s exits with this.
inline constexpr int kStartTimeoutExitCode = 4;

/// History depth of the per-step topics' writers in lockstep: a few seconds of lockstep steps
/// of slack for a descheduled recorder (a reliable keep-last writer can repair only what it keeps).
inline constexpr int kLockstepHistoryDepth = 16384;

/// The QoS of `topic` in this stack: SPEC §4 defaults, with the lockstep deadline on the loop
/// topics and the telemetry topics reliable in lockstep, so a recording of a deterministic run
/// is complete.
transport::QosProfile stack_qos(std::string_view topic, const StackSettings& stack);

/// For the writers of the four per-step topics (joint_state, joint_command, controller_status,
/// plant_truth) and the recorder's readers of them: in lockstep also transient-local, so a
/// recorder whose reader matched a moment after the writer still gets the run from step 0
/// (volatile readers — controller, plant, supervisor — never get old samples).
transport::QosProfile recorded_qos(std::string_view topic, const StackSettings& stack);

/// For the loop's own readers of joint_state (controller) and joint_command (plant): in lockstep
/// best-effort (matching the reliable writers), because the loop repairs a lost sample itself —
/// the plant re-sends an unanswered state, the controller answers it with its cached command,
/// both deduplicated by seq — in about a millisecond, where a reliable reader would hold every
/// later sample back until the middleware's heartbeat/NACK cycle repaired the gap (tens to
/// hundreds of ms per lost packet on a lossy link). Recorder and supervisor stay reliable.
transport::QosProfile loop_reader_qos(std::string_view topic, const StackSettings& stack);

inline Eigen::VectorXd to_eigen(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}
inline std::vector<double> to_std(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

/// Stack time of step `seq` in ns: round(seq · period · 1e9).
std::uint64_t step_stamp_ns(std::uint64_t seq, double period);
/// CLOCK_MONOTONIC now, in ns (the realtime stack clock).
std::uint64_t monotonic_ns();

/// Waits until every matched reliable reader acknowledged everything each writer (null: skipped)
/// wrote, within one shared `bound`; a reader that left never acknowledges. True when every
/// writer was acknowledged.
template <class... Writers>
bool wait_for_writers(std::chrono::milliseconds bound, Writers*... writers) {
  using Clock = std::chrono::steady_clock;
  const auto end = Clock::now() + bound;
  auto left = [&] {
    return std::max(std::chrono::milliseconds(0), std::chrono::duration_cast<std::chrono::milliseconds>(end - Clock::now()));
  };
  bool all = true;
  ((all = (writers == nullptr || writers->wait_for_acknowledgments(left())) && all), ...);
  return all;
}

/// Before a node exits, what its readers have not acknowledged yet dies with its writers: a
/// recorder thousands of steps behind a lockstep loop on a loaded machine (a secure one decrypts
/// every sample), or one waiting for a repair. The bound is below `launch`'s 5 s grace. A node
/// stopped by a signal flushes for kStopFlush only: a reader that died (a SIGKILLed recorder)
/// stays matched until its lease ends and never acknowledges, and flush plus the bounded
/// middleware teardown (3 s) must end within the 5 s `launch` grants after SIGTERM.
inline constexpr std::chrono::milliseconds kEndOfRunFlush{4000};
inline constexpr std::chrono::milliseconds kStopFlush{1000};
template <class... Writers>
bool flush_writers(const std::atomic<bool>& stop, Writers*... writers) {
  using Clock = std::chrono::steady_clock;
  const auto started = Clock::now();
  for (;;) {  // in slices, so a signal during the flush shortens it too
    if (wait_for_writers(std::chrono::milliseconds(100), writers...)) return true;
    const auto spent = Clock::now() - started;
    if (spent >= kEndOfRunFlush || (stop && spent >= kStopFlush)) return false;
  }
}

/// Publishes events with a per-source sequence number.
class EventPublisher {
 public:
  EventPublisher(transport::Participant& participant, std::string source, const StackSettings& stack);
  void publish(msg::EventKind kind, std::uint64_t stamp_ns, const std::string& detail, int joint = -1,
               double value = 0, double limit = 0);
  int matched_count() const { return pub_->matched_count(); }
  bool wait_for_matched(int n, std::chrono::milliseconds timeout) const { return pub_->wait_for_matched(n, timeout); }
  /// Before exiting after a last event (run_end): until every reader acknowledged it.
  bool flush(std::chrono::milliseconds timeout) { return pub_->wait_for_acknowledgments(timeout); }

 private:
  std::string source_;
  std::uint64_t seq_ = 0;
  std::unique_ptr<transport::Publisher<msg::Event>> pub_;
};

std::string_view to_string(msg::EventKind kind);

/// Remembers recently handled param_request ids: a client that re-sends a request it got no
/// answer to (discovery race) must not have it applied twice.
class RequestDeduper {
 public:
  /// True the first time `id` is seen (id 0 is never deduplicated).
  bool first_time(std::uint64_t id);

 private:
  std::vector<std::uint64_t> recent_;  // ring of the last kCapacity ids
  std::size_t next_ = 0;
  static constexpr std::size_t kCapacity = 256;
};

/// A node's end of param_request / param_event: the requests addressed to it (each id once) and
/// its answers, which always carry the node's full current parameter set.
class ParameterChannel {
 public:
  ParameterChannel(transport::Participant& participant, std::string target, const StackSettings& stack);
  /// Requests for this node not seen before, in arrival order.
  std::vector<msg::ParamRequest> take_requests();
  /// Answers request `request_id` about `name` (0 and "": the unsolicited current set).
  void answer(std::uint64_t request_id, const std::string& name, const controller::ParameterResult& result,
              std::uint64_t applied_at_seq, const std::vector<controller::ParameterValue>& current);
  /// The unsolicited current set (at start-up, so late joiners see it: transient-local).
  void announce(const std::vector<controller::ParameterValue>& current) {
    answer(0, "", controller::ParameterResult::accepted(), 0, current);
  }

 private:
  std::string target_;
  RequestDeduper dedupe_;
  std::unique_ptr<transport::Publisher<msg::ParamEvent>> pub_;
  std::unique_ptr<transport::Subscriber<msg::ParamRequest>> sub_;
};

/// SIGINT/SIGTERM set this flag (the handler does nothing else). install() once per process.
class ShutdownFlag {
 public:
  static void install();
  static bool requested();
  static const std::atomic<bool>& flag();
  /// For tests and for nodes that end the run themselves.
  static void request();
};

}  // namespace adaptarm::nodes
