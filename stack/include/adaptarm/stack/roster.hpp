#pragma once
// Who is in a stack, by role. What each process waits for before it starts (how many readers of
// its topics must have matched) derives from the roster, so `launch`, `demo` and compose share
// one description — the stack's process list — instead of copying reader counts; and a wait
// that times out names the roles it is still waiting for.
#include <array>
#include <chrono>
#include <string>
#include <string_view>
#include <vector>

namespace adaptarm::stack {

enum class Role { kPlant, kController, kSupervisor, kRecorder };

class Roster {
 public:
  /// "recorder,supervisor,plant,controller" (a role may repeat; order is free). Throws
  /// std::invalid_argument naming the entry that is no role.
  static Roster parse(std::string_view list);
  /// The role of a process verb (`record` → recorder); nullptr-like false for others (bridge…).
  static bool role_of_verb(std::string_view verb, Role& role);

  void add(Role role) { ++counts_[static_cast<std::size_t>(role)]; }
  int count(Role role) const { return counts_[static_cast<std::size_t>(role)]; }
  bool empty() const;

  /// How many of the roster's processes read `topic` (a stack topic suffix: joint_state,
  /// plant_truth, joint_command, controller_status, event); 0 for others.
  int readers_of(std::string_view topic) const;
  /// Those readers by role, for a wait that timed out: "controller, supervisor, recorder".
  std::string reader_roles(std::string_view topic) const;
  /// The canonical list, as parse() reads it.
  std::string to_string() const;

 private:
  std::array<int, 4> counts_{};
};

/// The environment variable `launch` sets for every process of a stack (compose sets it too):
/// the process options' default for --roster.
inline constexpr const char* kRosterEnv = "ADAPTARM_ROSTER";

/// How long a process waits for its stack's peers before it gives up with an error naming who
/// is missing (--start-timeout; 0 = forever). Generous: a loaded 2-core machine starting four
/// DDS processes, or a secure handshake, takes seconds, a missing process forever.
inline constexpr std::chrono::seconds kDefaultStartTimeout{120};

}  // namespace adaptarm::stack
