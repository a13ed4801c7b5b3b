#pragma once
// The supervisor's logic (SPEC §8, §11): the safety monitor over every state and tracking error,
// the e-stop latch (tripped by the first breach or by the operator, cleared by the operator), the
// limits and the latch as live parameters, and the run's end. Pure: no transport, no logging.
// The supervisor node (nodes/) feeds it what arrives and publishes the transitions it reports.
#include <cstdint>
#include <functional>
#include <string>

#include "adaptarm/common/parameters.hpp"
#include "adaptarm/supervisor/safety_monitor.hpp"

namespace adaptarm::supervisor {

struct SupervisorStats {
  std::uint64_t states = 0;  ///< checked
  std::uint64_t estops = 0;
  std::uint64_t last_seq = 0;  ///< the newest state's seq, checked or not (the run's end)
  std::uint64_t states_unchecked = 0;    ///< joint states refused by the node's full queue
  std::uint64_t tracking_unchecked = 0;  ///< controller statuses refused by the node's full queue
  std::uint64_t states_distinct = 0;     ///< checked states of a seq newer than every one before
  std::string first_estop;  ///< "e-stop at step k: <breach>" of the first e-stop, empty if none
  /// States of steps 0..last_seq that never arrived (lost on the way, or written before this
  /// reader received from the plant: a best-effort reader, or one in its matching gap), neither
  /// checked nor refused. A state arriving after a newer one counts as missed (rare; an upper bound).
  std::uint64_t states_missed() const {
    if (states == 0 && states_unchecked == 0) return 0;
    const std::uint64_t seen = states_distinct + states_unchecked;
    return last_seq + 1 > seen ? last_seq + 1 - seen : 0;
  }
};

/// An e-stop tripped (`breach` says why: a limit, or SafetyBreach::Limit::Operator) or cleared.
struct Transition {
  enum class Kind { Estop, Clear };
  Kind kind;
  std::uint64_t seq;     ///< the step it happened at
  SafetyBreach breach;   ///< Estop only
  std::string what;      ///< "velocity limit on joint 2: …", "requested (parameter estop = 1)", "cleared by parameter request"
};

class Supervisor {
 public:
  using Notify = std::function<void(const Transition&)>;
  /// `end_seq`: the run's last step (its duration over the control period). `notify` hears every
  /// transition as it happens (from a state, a status or a parameter set). `name` names the
  /// registry ("supervisor"). Throws std::invalid_argument for invalid limits (SafetyMonitor).
  Supervisor(SafetyLimits limits, std::uint64_t end_seq, std::string name, Notify notify);
  Supervisor(const Supervisor&) = delete;  // the registry's entries capture this
  Supervisor& operator=(const Supervisor&) = delete;

  /// The limits of visit_limit_parameters, then `estop` (flag: 1 = e-stop now, 0 = clear).
  common::ParameterRegistry& parameters() { return registry_; }
  const common::ParameterRegistry& parameters() const { return registry_; }

  using Joints = SafetyMonitor::Joints;
  /// A joint state of step `seq` (q, q̇, applied τ): checked against the limits.
  void on_state(std::uint64_t seq, const Joints& q, const Joints& qd, const Joints& tau);
  /// The controller's tracking error at the state of step `state_seq`.
  void on_tracking_error(std::uint64_t state_seq, const Joints& error);
  /// `count` more joint states (UncheckedStates) or controller statuses (UncheckedTracking) were
  /// never checked: the node's queue of `capacity` was full. The monitor failed, so the e-stop
  /// trips (SafetyBreach::unchecked) unless `count` is 0. `newest_seq`: the newest unchecked
  /// state's seq (states only): it still counts toward the run's end.
  void on_unchecked(SafetyBreach::Limit which, std::uint64_t count, std::uint64_t newest_seq, std::size_t capacity);

  /// A state at or past the run's end arrived.
  bool run_over() const { return stats_.last_seq >= end_seq_ && stats_.states > 0; }
  bool estopped() const { return estop_; }
  const SupervisorStats& stats() const { return stats_; }
  const SafetyMonitor& monitor() const { return monitor_; }

 private:
  void trip(const SafetyBreach& breach, std::uint64_t seq);
  void set_estop(bool on);

  SafetyMonitor monitor_;
  std::uint64_t end_seq_;
  Notify notify_;
  SupervisorStats stats_;
  bool estop_ = false;
  common::ParameterRegistry registry_;
};

}  // namespace adaptarm::supervisor
