#pragma once
// Flags every process verb shares: which run (robot, controller, scenario), which DDS vendor and
// domain, which clock mode, and logging.
#include <CLI/CLI.hpp>
#include <memory>
#include <optional>
#include <string>

#include "adaptarm/config/run_config.hpp"
#include "adaptarm/nodes/node_support.hpp"
#include "adaptarm/transport/participant.hpp"

namespace adaptarm::cli {

/// Pins the calling thread to `cpu` (the realtime loop, apart from the middleware threads);
/// throws std::runtime_error naming the flag and the CPU.
void pin_this_thread(int cpu, const std::string& flag);

struct StackOptions {
  // run
  std::string run_file, robot_file, controller_file, scenario_file;
  std::string plant;  ///< --plant: the plant backend instead of the robot file's (rk4 | mujoco)
  // transport
  std::string dds;  ///< empty: $ADAPTARM_DDS or the first built vendor
  int domain = 0;  ///< the --domain flag; the domain used is domain_id()
  std::string prefix = "adaptarm/";
  std::string partition;
  std::string vendor_config;
  // clock
  std::string mode = "lockstep";
  double period = 1e-3;  ///< --period, else the run file's control_period, else 1 ms
  double lockstep_deadline = 2.0;
  std::string roster;  ///< --roster, else $ADAPTARM_ROSTER
  double start_timeout = static_cast<double>(stack::kDefaultStartTimeout.count());
  /// Secure participants: recreate the participant when the stack's peers have not all matched
  /// after this long [s] (StackSettings::rediscover_after_s); 0 = never.
  double rediscover_after = 10.0;
  std::string log_level = "info";
  int rt_priority = 0;  ///< > 0: SCHED_FIFO at this priority and locked memory (realtime loops)
  std::string cpus;     ///< --cpus "2,3" or "2-3": the process (and the middleware threads it starts) runs there

  /// A stack process (plant, controller, supervisor, recorder) or a tool that joins a stack's
  /// domain (param, replay, bridge): a tool gets none of the loop's flags (--lockstep-deadline,
  /// --roster, --start-timeout, --rt-priority, --cpus), so its --help lists what it takes.
  enum class Verb { kStackProcess, kTool };
  /// `need`: which of robot/controller/scenario this verb needs ("rcs").
  void add_to(CLI::App& cmd, const std::string& need, Verb verb = Verb::kStackProcess);

  /// Whether a loop thread pinned to `loop_cpu` (--loop-cpu; < 0: not pinned) runs on the one CPU
  /// that --cpus leaves its middleware threads (--cpus names a single CPU).
  bool loop_on_the_only_middleware_cpu(int loop_cpu) const;
  /// Installs the log level and the signal handler, --rt-priority and --cpus; call first in the
  /// verb's body (threads started later inherit the policy and the CPU set).
  void start_process() const;
  /// --rt-priority N: the calling thread (the node's loop thread, after the participant and the
  /// node made their threads at N − 1) to SCHED_FIFO N.
  void raise_loop_thread() const;
  stack::StackSettings stack() const;
  /// `bulk_receiver`: see TransportConfig::bulk_receiver (the recorder).
  std::unique_ptr<transport::Participant> participant(bool bulk_receiver = false) const;
  /// --domain if given, else $ADAPTARM_DOMAIN_ID (transport::environment_domain_id()), else 0.
  int domain_id() const;
  /// robot/controller/scenario from --run, each overridable by its own flag; the scenario is bound
  /// to the robot; the robot carries the run's plant_friction (robot.plant.friction), which only the
  /// plant steps. Throws config::ConfigError if a needed file is missing.
  config::RobotConfig robot() const;
  controller::ControllerConfig controller(int dof) const;
  /// The RK4 sub-step: the run file's (given or derived, as `sim` has it), else derived from
  /// the robot alone (config::derive_plant_substep without a controller).
  config::PlantSubstep plant_substep(double control_period) const;
  config::ScenarioConfig scenario(int dof) const;
  /// The run file's plant parameters (damping, safe_mode, deadline_grace), else their defaults.
  config::ArmParameters plant_parameters() const;
  bool has_scenario() const { return !scenario_file.empty() || !run_file.empty(); }

 private:
  std::string pick(const std::string& flag, const std::string& run_key) const;
  CLI::Option* period_option_ = nullptr;  // unset on the command line: the run file's period
  CLI::Option* domain_option_ = nullptr;  // unset on the command line: $ADAPTARM_DOMAIN_ID
  std::string logger_name_;               // the default logger's: the verb's
};

}  // namespace adaptarm::cli
