#pragma once
// The plant process: a simulated arm on DDS (SPEC §3.2). Publishes joint_state and plant_truth,
// applies the latest joint_command (zero-order hold), takes scheduled disturbances, payload
// changes and faults from the supervisor, and falls into safe mode when commands stop.
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "adaptarm/config/robot_config.hpp"
#include "adaptarm/config/scenario_config.hpp"
#include "adaptarm/nodes/node_support.hpp"
#include "adaptarm/sim/plant_runner.hpp"

namespace adaptarm::nodes {

enum class SafeMode {
  Hold,     ///< brakes: q held, q̇ = 0 (what an arm's holding brakes do)
  Damping,  ///< τ = −D q̇: the arm comes to rest but sinks under gravity
};
SafeMode safe_mode_from_string(std::string_view name);

struct PlantNodeConfig {
  config::RobotConfig robot;
  std::vector<double> initial_q, initial_qd;  ///< empty: zeros
  double substep = 1e-4;                      ///< RK4 step [s]
  StackSettings stack;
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
  SafeMode safe_mode = SafeMode::Hold;
  double damping = 10.0;  ///< N·m·s/rad, SafeMode::Damping
  /// Realtime: sleep until spin_s before each period's start, then busy-wait to it. A timer
  /// wake-up on a stock kernel (or a VM) comes tens of µs to ms late; spinning does not.
  double spin_s = 0;
  std::string name = "plant";
};

struct PlantNodeStats {
  std::uint64_t steps = 0;
  std::uint64_t deadline_misses = 0;   ///< periods without a fresh command
  std::uint64_t safe_mode_entries = 0;
  std::uint64_t commands_applied = 0;
  std::uint64_t commands_dropped = 0;  ///< by fault injection
  std::uint64_t commands_stale = 0;    ///< answered an older state (lockstep) — ignored
  // Realtime only: state publish → command arrival, and period jitter, in ns.
  std::vector<std::int64_t> latency_ns;
  std::vector<std::int64_t> period_error_ns;
};

class PlantNode {
 public:
  PlantNode(PlantNodeConfig config, transport::Participant& participant);
  ~PlantNode();

  /// Runs until the run ends (supervisor run_end, or duration without supervisor) or `stop`.
  /// Returns the process exit code.
  int run(const std::atomic<bool>& stop);
  const PlantNodeStats& stats() const { return stats_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  PlantNodeStats stats_;
};

}  // namespace adaptarm::nodes
