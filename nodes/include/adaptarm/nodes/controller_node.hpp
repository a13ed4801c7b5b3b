#pragma once
// The controller process: answers each joint_state with a joint_command (SPEC §2, §3.2), publishes
// its telemetry, takes live parameter changes at step boundaries (SPEC §5, §11), and never sends a
// command computed from a stale or invalid state.
#include <atomic>
#include <cstdint>
#include <memory>

#include "adaptarm/config/robot_config.hpp"
#include "adaptarm/config/scenario_config.hpp"
#include "adaptarm/controller/config.hpp"
#include "adaptarm/nodes/node_support.hpp"

namespace adaptarm::nodes {

struct ControllerNodeConfig {
  config::RobotConfig robot;  ///< nominal model (computed torque, Lyapunov diagnostic), dof
  controller::ControllerConfig controller;
  config::TrajectoryConfig trajectory;
  stack::StackSettings stack;
  std::string name = "controller";  ///< also the param_request target it answers
  /// Answer no state before this many joint_command / controller_status readers matched
  /// (plant + recorder; recorder + supervisor), so a recording starts at step 0. The plant
  /// re-sends its first state until answered, so waiting costs nothing.
  int wait_for_command_readers = 1;
  int wait_for_status_readers = 0;
  /// Realtime: from this long before the next joint_state is due (one control period after the
  /// last one arrived) until as long after it, the loop thread polls for it instead of sleeping,
  /// so its arrival wakes no thread (the hand-over from the middleware thread costs a wake-up:
  /// 20-40 µs on a VM, docs/performance.md). Costs about that share of a core; 0 = sleep.
  double spin_s = 0.0;
};

struct ControllerNodeStats {
  std::uint64_t commands = 0;
  std::uint64_t invalid_states = 0;   ///< NaN / wrong size: no command sent
  std::uint64_t resent = 0;           ///< duplicate state (plant retry): cached command re-sent
  std::uint64_t resent_on_silence = 0;  ///< lockstep: no new state after the answer for a while: sent again
  std::uint64_t stale_states = 0;     ///< lockstep: a late copy of a state already answered — ignored
  std::uint64_t deadline_misses = 0;  ///< joint_state silent past its deadline
  std::uint64_t params_accepted = 0, params_refused = 0;
};

class ControllerNode {
 public:
  ControllerNode(ControllerNodeConfig config, transport::Participant& participant);
  ~ControllerNode();
  /// Runs until run_end or `stop`; returns the exit code. After run_end its joint_command
  /// writer is withdrawn (the arm node's sign that its run_end arrived): a node runs once.
  int run(const std::atomic<bool>& stop);
  const ControllerNodeStats& stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace adaptarm::nodes
