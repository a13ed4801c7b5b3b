#pragma once
// What every node shares beside the stack policy (adaptarm/stack/, spelled stack::): message <->
// Eigen conversion, the lockstep poll limit, events and the parameter channel; NodeChannels, the
// one wiring of both that the plant, controller and supervisor nodes hold, and StartWait, their
// one bounded start-up wait.
#include <Eigen/Core>
#include <spdlog/logger.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "adaptarm/common/parameters.hpp"
#include "adaptarm/stack/settings.hpp"
#include "adaptarm/stack/shutdown.hpp"
#include "adaptarm/stack/stack_qos.hpp"
#include "adaptarm/stack/stamps.hpp"
#include "adaptarm/transport/participant.hpp"
#include "adaptarm/transport/queued_publisher.hpp"

namespace adaptarm::nodes {

inline Eigen::VectorXd to_eigen(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}
inline std::vector<double> to_std(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }
/// Per-step copies: into the message's own buffer (no allocation once it has the capacity).
inline void assign(std::vector<double>& to, const Eigen::VectorXd& from) { to.assign(from.data(), from.data() + from.size()); }
inline void assign(Eigen::VectorXd& to, const std::vector<double>& from) {
  to = Eigen::Map<const Eigen::VectorXd>(from.data(), static_cast<Eigen::Index>(from.size()));
}

/// How long a lockstep loop thread (plant, controller) polls its queue before it sleeps: a
/// Cyclone/Cyclone round trip on loopback is ~25 µs, so the answer usually comes within it and
/// the hand-off from the middleware thread costs no futex wake-up (docs/performance.md). The poll
/// stops by itself where answers come later (transport::SampleQueue::set_spin_limit).
inline constexpr std::chrono::microseconds kLockstepPollLimit{50};

/// A node's wait for its stack at start-up (plant, controller, supervisor), bounded as the stack's
/// settings say and logged the same way by each: past start_timeout_s (less what earlier attempts
/// of the process spent) the node gives up, with an error naming who is missing; past
/// rediscover_after_s (a secure participant) while peers are missing, the process is to recreate
/// its participant, with a warning; until then, who is missing every kReportPeriod.
class StartWait {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr std::chrono::seconds kReportPeriod{5};
  /// The wait starts at `started`.
  StartWait(const stack::StackSettings& stack, spdlog::logger& log, Clock::time_point started = Clock::now());
  /// While the node still waits: the exit code that ends the wait (stack::kStartTimeoutExitCode,
  /// stack::kRecreateParticipant), else nullopt. `missing()` says who is missing (called only to
  /// log it). `peers_missing`: false while the node waits only for what its peers wait on
  /// themselves (the plant for the supervisor's run_start): a new participant would not help.
  template <class Missing>
  std::optional<int> check(Missing&& missing, bool peers_missing = true, Clock::time_point now = Clock::now()) {
    const Due due = next_due(peers_missing, now);
    return due == Due::kNothing ? std::nullopt : report(due, missing(), now);
  }

 private:
  enum class Due { kNothing, kReport, kTimedOut, kRediscover };
  Due next_due(bool peers_missing, Clock::time_point now) const;
  std::optional<int> report(Due due, const std::string& missing, Clock::time_point now);

  double start_timeout_s_;  // 0: none
  double left_s_;           // of it, what earlier attempts did not spend
  double rediscover_after_s_;
  spdlog::logger& log_;
  Clock::time_point started_, reported_;
};

/// Publishes events with a per-source sequence number. The caller never waits on the middleware:
/// events queue for a sender thread (transport::QueuedPublisher), since a reliable write can
/// block while a dead reader is still matched.
class EventPublisher {
 public:
  EventPublisher(transport::Participant& participant, std::string source, const stack::StackSettings& stack);
  void publish(msg::EventKind kind, std::uint64_t stamp_ns, const std::string& detail, int joint = -1,
               double value = 0, double limit = 0);
  int matched_count() const { return pub_.matched_count(); }
  bool wait_for_matched(int n, std::chrono::milliseconds timeout) const { return pub_.wait_for_matched(n, timeout); }
  /// Before exiting after a last event (run_end): until it was sent and every reader acknowledged it.
  bool flush(std::chrono::milliseconds timeout) { return pub_.flush(timeout); }
  /// Events dropped because kQueueCapacity were already waiting for the sender.
  std::uint64_t dropped_count() const { return pub_.refused_count(); }
  /// Events the middleware did not take (a write that timed out on a reader that never acknowledged).
  std::uint64_t failed_count() const { return pub_.failed_count(); }

  // 10 s of a dead reader's lease at the event rate of a plant whose controller answers late on
  // a loaded host (~300 events/s), while the sender's writes wait on that reader; ~1.3 MB.
  static constexpr std::size_t kQueueCapacity = 4096;

 private:
  std::string source_;
  std::atomic<std::uint64_t> seq_{0};
  transport::QueuedPublisher<msg::Event> pub_;
};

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
  ParameterChannel(transport::Participant& participant, std::string target, const stack::StackSettings& stack);
  /// Requests for this node not seen before, in arrival order.
  std::vector<msg::ParamRequest> take_requests();
  /// Answers request `request_id` about `name` (0 and "": the unsolicited current set).
  void answer(std::uint64_t request_id, const std::string& name, const common::ParameterResult& result,
              std::uint64_t applied_at_seq, const std::vector<common::ParameterValue>& current);
  /// The unsolicited current set (at start-up, so late joiners see it: transient-local).
  void announce(const std::vector<common::ParameterValue>& current) {
    answer(0, "", common::ParameterResult::accepted(), 0, current);
  }
  /// Applies each new request to `registry` at once and answers it as applied at step `seq`,
  /// logging the change or the refusal (the plant and the supervisor; the controller checks at
  /// once and applies at its next step, with take_requests and answer).
  void apply_requests(common::ParameterRegistry& registry, std::uint64_t seq, spdlog::logger& log);

 private:
  std::string target_;
  RequestDeduper dedupe_;
  std::unique_ptr<transport::Publisher<msg::ParamEvent>> pub_;
  std::unique_ptr<transport::Subscriber<msg::ParamRequest>> sub_;
};

/// A node's end of the topics every process of the stack shares, wired the same way for the
/// plant, the controller and the supervisor: its events out, stamped in stack time; the other
/// processes' events in, of which it keeps the run's end and the e-stop latch; its parameter
/// channel. A node adds only its own topics, its library and what it does with them.
class NodeChannels {
 public:
  /// kNone: the node reads no events (the supervisor: every event reader matched to it is then
  /// another process, which is what its start waits for).
  enum class EventInput { kRead, kNone };
  NodeChannels(transport::Participant& participant, std::string name, const stack::StackSettings& stack,
               EventInput input);

  const std::string& name() const { return name_; }
  /// Stack time of step `seq` (lockstep) or now (realtime), in ns: what the node's events carry.
  std::uint64_t stamp(std::uint64_t seq) const;
  EventPublisher& events() { return events_; }
  const EventPublisher& events() const { return events_; }
  ParameterChannel& params() { return params_; }

  /// Takes the other processes' events, oldest first (the node's own are skipped): run_end and
  /// e-stop/e-stop clear update run_ended() and estop() (logged on `log`); `also` then sees each.
  template <class Also>
  void take_events(spdlog::logger& log, Also&& also);
  void take_events(spdlog::logger& log) {
    take_events(log, [](const msg::Event&) {});
  }
  /// Until an event arrived or `timeout` passed; false at once without an event reader.
  bool wait_for_events(std::chrono::milliseconds timeout);
  /// A run_end came (from the supervisor, or the plant of a stack without one).
  bool run_ended() const { return run_ended_; }
  /// Latched by an e-stop event, released by an e-stop clear.
  bool estop() const { return estop_; }

 private:
  void keep(const msg::Event& e, spdlog::logger& log);

  std::string name_;
  transport::ClockMode mode_;
  double period_;
  EventPublisher events_;
  std::unique_ptr<transport::Subscriber<msg::Event>> event_sub_;  // null: EventInput::kNone
  ParameterChannel params_;
  bool run_ended_ = false;
  bool estop_ = false;
};

template <class Also>
void NodeChannels::take_events(spdlog::logger& log, Also&& also) {
  if (!event_sub_) return;
  for (const msg::Event& e : event_sub_->take_all()) {
    if (e.source == name_) continue;
    keep(e, log);
    also(e);
  }
}

}  // namespace adaptarm::nodes
