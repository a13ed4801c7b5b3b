#pragma once
// What every node shares beside the stack policy (adaptarm/stack/): message <-> Eigen conversion,
// the end-of-run flush, events and the parameter channel.
#include <Eigen/Core>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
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

// The nodes are built on the stack policy: its names are theirs.
using namespace adaptarm::stack;

inline Eigen::VectorXd to_eigen(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}
inline std::vector<double> to_std(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }
/// Per-step copies: into the message's own buffer (no allocation once it has the capacity).
inline void assign(std::vector<double>& to, const Eigen::VectorXd& from) { to.assign(from.data(), from.data() + from.size()); }
inline void assign(Eigen::VectorXd& to, const std::vector<double>& from) {
  to = Eigen::Map<const Eigen::VectorXd>(from.data(), static_cast<Eigen::Index>(from.size()));
}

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
/// How long a lockstep loop thread (plant, controller) polls its queue before it sleeps: a
/// Cyclone/Cyclone round trip on loopback is ~25 µs, so the answer usually comes within it and
/// the hand-off from the middleware thread costs no futex wake-up (docs/performance.md). The poll
/// stops by itself where answers come later (transport::SampleQueue::set_spin_limit).
inline constexpr std::chrono::microseconds kLockstepPollLimit{50};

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

/// Publishes events with a per-source sequence number. The caller never waits on the middleware:
/// events queue for a sender thread (transport::QueuedPublisher), since a reliable write can
/// block while a dead reader is still matched.
class EventPublisher {
 public:
  EventPublisher(transport::Participant& participant, std::string source, const StackSettings& stack);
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
  ParameterChannel(transport::Participant& participant, std::string target, const StackSettings& stack);
  /// Requests for this node not seen before, in arrival order.
  std::vector<msg::ParamRequest> take_requests();
  /// Answers request `request_id` about `name` (0 and "": the unsolicited current set).
  void answer(std::uint64_t request_id, const std::string& name, const common::ParameterResult& result,
              std::uint64_t applied_at_seq, const std::vector<common::ParameterValue>& current);
  /// The unsolicited current set (at start-up, so late joiners see it: transient-local).
  void announce(const std::vector<common::ParameterValue>& current) {
    answer(0, "", common::ParameterResult::accepted(), 0, current);
  }

 private:
  std::string target_;
  RequestDeduper dedupe_;
  std::unique_ptr<transport::Publisher<msg::ParamEvent>> pub_;
  std::unique_ptr<transport::Subscriber<msg::ParamRequest>> sub_;
};

}  // namespace adaptarm::nodes
