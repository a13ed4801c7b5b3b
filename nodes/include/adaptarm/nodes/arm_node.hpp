#pragma once
// The arm process (`adaptarm plant`, SPEC §3.2): an ArmInterface (the simulator, or a real arm's
// driver) on DDS. Publishes joint_state (and plant_truth when the arm has a ground truth),
// applies the joint_command answering each state, takes scheduled disturbances, payload changes
// and faults from the supervisor, and falls into safe mode when commands stop.
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "adaptarm/config/arm_parameters.hpp"
#include "adaptarm/config/scenario_config.hpp"
#include "adaptarm/nodes/arm_interface.hpp"
#include "adaptarm/nodes/arm_safety.hpp"
#include "adaptarm/nodes/node_support.hpp"

namespace adaptarm::nodes {

struct ArmNodeConfig {
  stack::StackSettings stack;
  /// Run end in stack time [s]; the supervisor's run_start overrides it. Unset: run until stopped.
  std::optional<double> duration;
  /// Scenario events applied directly (a stack without supervisor); the supervisor sends them otherwise.
  std::optional<config::ScenarioConfig> scenario;
  /// Lockstep: do not start before the supervisor's run_start and its schedule arrived.
  bool wait_for_supervisor = false;
  /// Do not start before this many joint_state readers matched (controller, supervisor, recorder).
  int wait_for_readers = 1;
  /// …and this many plant_truth readers (the recorder).
  int wait_for_truth_readers = 0;
  /// Also publish ROS 2's rt/joint_states (Ros2JointStatePublisher), and wait for this many of
  /// its readers before starting.
  bool ros2_joint_states = false;
  int wait_for_ros2_readers = 0;
  /// Safe mode (damping, safe_mode) and the realtime deadline_grace: the arm node's table,
  /// validated at construction and live (`adaptarm param`).
  config::ArmParameters parameters;
  /// Realtime: sleep until spin_s before each period's start, then busy-wait to it. A timer
  /// wake-up on a stock kernel (or a VM) comes tens of µs to ms late; spinning does not.
  double spin_s = 0;
  std::string name = "plant";
};

struct ArmNodeStats {
  std::uint64_t steps = 0;
  std::uint64_t deadline_misses = 0;  ///< lockstep: periods without a command; realtime: deadline signals
  std::uint64_t held_periods = 0;     ///< realtime: periods the last command was held over a miss
  std::uint64_t safe_mode_entries = 0;
  std::uint64_t commands_applied = 0;
  std::uint64_t commands_dropped = 0;  ///< by fault injection
  std::uint64_t commands_stale = 0;    ///< answered an older state (lockstep) — ignored
  std::uint64_t states_resent = 0;     ///< lockstep: an unanswered state sent again
  std::uint64_t ack_waits = 0;         ///< lockstep: flow-control waits for the state readers
  std::uint64_t ack_waits_timed_out = 0;  ///< ... after which a reader was still behind
  std::uint64_t periods_skipped = 0;  ///< realtime: periods a stall overran, not run back to back after it
  std::uint64_t periods_before_first_command = 0;  ///< realtime: braked periods before any joint_command came
  // Realtime only: state publish → command arrival, and period jitter, in ns.
  std::vector<std::int64_t> latency_ns;
  std::vector<std::int64_t> period_error_ns;
};

class ArmNode {
 public:
  /// Throws std::invalid_argument if `arm` is null or the config is invalid (names the field).
  /// Also when the config's scenario schedules disturbances, payload changes or faults for an arm
  /// that is not simulated (arm->simulation() is null), naming them; calls arm->configure().
  ArmNode(ArmNodeConfig config, std::unique_ptr<ArmInterface> arm, transport::Participant& participant);
  ~ArmNode();

  /// Runs until the run ends (supervisor run_end, or duration without supervisor) or `stop`.
  /// Returns the process exit code.
  int run(const std::atomic<bool>& stop);
  const ArmNodeStats& stats() const { return stats_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  ArmNodeStats stats_;
};

}  // namespace adaptarm::nodes
