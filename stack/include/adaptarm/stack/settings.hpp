#pragma once
// What every process of one stack agrees on (clock mode, period, lockstep deadline, who is in
// the stack, how long to wait for it) and how a start that failed ends.
#include <string>
#include <string_view>

#include "adaptarm/stack/roster.hpp"
#include "adaptarm/transport/qos.hpp"

namespace adaptarm::stack {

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
  /// What earlier attempts of this process (participants recreated) already spent of it [s].
  double start_spent_s = 0;
  /// A secure participant whose peers have not all matched after this long gives up on its
  /// handshakes: the node returns kRecreateParticipant and the process starts over on a new
  /// participant (new GUID, fresh handshakes). 0: never (set by the process main per attempt).
  double rediscover_after_s = 0;
};

/// What a node's run() returns when its stack did not assemble within
/// StackSettings::rediscover_after_s: never an exit code, the process main recreates the
/// participant and the node (the last line of defence against a secure handshake that never
/// completes: docs/security.md).
inline constexpr int kRecreateParticipant = -1;

/// "joint_state 2 of 3 readers (roster: controller, supervisor, recorder)": what a wait for
/// `topic`'s readers still lacks, for the log line or the error of a start that timed out.
std::string readers_missing(std::string_view topic, int matched, int wanted, const StackSettings& stack);

/// A process whose stack did not assemble within StackSettings::start_timeout_s exits with this.
inline constexpr int kStartTimeoutExitCode = 4;

}  // namespace adaptarm::stack
