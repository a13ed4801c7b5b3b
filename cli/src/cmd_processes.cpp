// The four processes of a stack as `adaptarm <verb>` (also built as adaptarm-<verb>): each only
// parses flags, loads config, builds its node on a participant and runs it.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sched.h>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <string>
#include <thread>

#include "adaptarm/nodes/controller_node.hpp"
#include "adaptarm/nodes/arm_node.hpp"
#include "adaptarm/frames/robot_frames.hpp"
#include "adaptarm/nodes/recorder_node.hpp"
#include "adaptarm/recorder/recording_metadata.hpp"
#include "adaptarm/nodes/sim_arm.hpp"
#include "adaptarm/nodes/supervisor_node.hpp"
#include "adaptarm/launch/process_group.hpp"
#include "adaptarm/sim/safety.hpp"
#include "commands.hpp"
#include "latency_report.hpp"
#include "stack_options.hpp"

namespace adaptarm::cli {
namespace {

// Destroys the node, then its participant, within a bound: a middleware teardown that hangs
// (seen with Fast DDS 2.9 writers whose Cyclone readers left first) must not turn a finished run
// into a process the launcher has to kill. Past the bound the process exits with the run's code.
template <class Node>
int bounded_teardown(int rc, std::unique_ptr<Node>& node, std::unique_ptr<transport::Participant>& participant) {
  std::mutex m;
  std::condition_variable cv;
  bool done = false;
  std::thread watchdog([&] {
    std::unique_lock<std::mutex> lock(m);
    if (!cv.wait_for(lock, std::chrono::seconds(3), [&] { return done; })) {
      spdlog::warn("DDS teardown still running after 3 s: exiting without waiting for it");
      spdlog::default_logger()->flush();
      std::_Exit(rc);
    }
  });
  node.reset();
  participant.reset();
  {
    std::lock_guard<std::mutex> lock(m);
    done = true;
  }
  cv.notify_all();
  watchdog.join();
  return rc;
}

// Secure discovery that did not match the stack's peers is recovered with a new participant: a
// new GUID, so every peer begins a fresh handshake with it. At most this many times per process.
// The last line of defence: the stall it was written for (Fast DDS 2.9.1 matching two peers
// discovered at once on two receive threads) is avoided by the secure profile's single discovery
// port (docs/security.md); a user's own profile with multicast can still meet it.
constexpr int kParticipantRecreations = 3;

/// Builds the participant and the node (`make(stack, participant)`), runs it, and while the node
/// asks for it (stack::kRecreateParticipant) and recreations remain, tears both down and starts
/// over; `finish(node, rc)` gives the exit code. --start-timeout stays the process's: each
/// attempt gets what is left of it.
template <class Make, class Finish>
int run_node(const StackOptions& options, bool bulk_receiver, Make make, Finish finish) {
  using Clock = std::chrono::steady_clock;
  const auto started = Clock::now();
  for (int attempt = 0;; ++attempt) {
    auto participant = options.participant(bulk_receiver);
    stack::StackSettings stack = options.stack();
    if (participant->secure() && attempt < kParticipantRecreations) stack.rediscover_after_s = options.rediscover_after;
    stack.start_spent_s = std::chrono::duration<double>(Clock::now() - started).count();
    if (attempt > 0) spdlog::info("new participant {} (attempt {})", participant->guid(), attempt + 1);
    auto node = make(stack, *participant);
    const int rc = node->run(stack::ShutdownFlag::flag());
    if (rc != stack::kRecreateParticipant) return bounded_teardown(finish(*node, rc), node, participant);
    const std::string old_guid = participant->guid();
    (void)bounded_teardown(stack::kStartTimeoutExitCode, node, participant);
    spdlog::warn("secure discovery did not match the stack's peers within {} s: recreating participant {} "
                 "(new GUID, fresh handshakes; {} of {})",
                 options.rediscover_after, old_guid, attempt + 1, kParticipantRecreations);
  }
}

/// --loop-cpu of the plant and the controller: the thread that runs the node's steps.
void add_loop_cpu_option(CLI::App& cmd, int& cpu) {
  cmd.add_option("--loop-cpu", cpu,
                 "Pin the node's loop thread (every step runs on it) to this CPU, apart from the middleware "
                 "threads (see --cpus)")
      ->check(CLI::Range(0, CPU_SETSIZE - 1));
}

/// A wait's reader count (`--wait-for-*`): as given on the command line, else the stack roster's
/// readers of `topic`, else (no roster) the node config's default, which the help names.
class ReaderCount {
 public:
  ReaderCount(std::string_view topic, int fallback) : topic_(topic), count_(fallback) {}
  void add_to(CLI::App& cmd, const std::string& flag, const std::string& help,
              const CLI::Validator& check = CLI::NonNegativeNumber) {
    option_ = cmd.add_option(flag, count_, help + " (default: the roster's, else " + std::to_string(count_) + ")")
                  ->check(check);
  }
  int resolve(const stack::StackSettings& stack) const {
    return option_->count() > 0 || stack.roster.empty() ? count_ : stack.roster.readers_of(topic_);
  }

 private:
  std::string_view topic_;
  int count_;
  CLI::Option* option_ = nullptr;
};

// The plant's parameter table (config::visit_arm_parameters) as flags: --damping, --safe-mode,
// --deadline-grace, each checked against its entry's constraint. A flag not given keeps the run
// file's value, else the table's default.
class PlantParameterFlags {
 public:
  void add_to(CLI::App& cmd) {
    const config::ArmParameters defaults;
    config::visit_arm_parameters([&](const common::ParameterSpec& spec, auto member) {
      std::string flag = "--" + spec.name;
      std::replace(flag.begin(), flag.end(), '_', '-');
      const std::string help = spec.description + (spec.units.empty() ? "" : " [" + spec.units + "]") +
                               " (default: the run file's " + spec.name + ", else " + default_text(defaults.*member) + ")";
      if constexpr (std::is_same_v<decltype(member), config::SafeMode config::ArmParameters::*>) {
        options_.push_back(cmd.add_option(flag, safe_mode_, help)->check(CLI::IsMember({"hold", "damping"})));
      } else {
        options_.push_back(cmd.add_option(flag, given_.*member, help)->check(satisfying(spec)));
      }
    });
  }
  /// `base` with the flags given on the command line in place of its values.
  config::ArmParameters over(config::ArmParameters base) const {
    std::size_t k = 0;
    config::visit_arm_parameters([&](const common::ParameterSpec&, auto member) {
      if (options_[k++]->count() == 0) return;
      if constexpr (std::is_same_v<decltype(member), config::SafeMode config::ArmParameters::*>) {
        base.*member = config::safe_mode_from_string(safe_mode_);
      } else {
        base.*member = given_.*member;
      }
    });
    return base;
  }

 private:
  static std::string default_text(double value) {
    std::ostringstream text;
    text << value;
    return text.str();
  }
  static std::string default_text(config::SafeMode mode) { return std::string(config::to_string(mode)); }
  // A CLI check from the table entry: its constraint's violation, named as the registry says it
  // ("--deadline-grace: -1: must be >= 0 (s)").
  static CLI::Validator satisfying(const common::ParameterSpec& spec) {
    const common::Constraint constraint = spec.constraint;
    const std::string in_units = spec.units.empty() ? "" : " (" + spec.units + ")";
    return CLI::Validator(
        [constraint, in_units](std::string& text) {
          char* end = nullptr;
          const double value = std::strtod(text.c_str(), &end);
          if (end == text.c_str() || *end != '\0') return std::string("not a number: " + text);
          const std::string why = common::violation(constraint, value);
          return why.empty() ? why : text + ": " + why + in_units;
        },
        "", "table constraint");
  }

  config::ArmParameters given_;
  std::string safe_mode_;              // as typed: "hold" or "damping"
  std::vector<CLI::Option*> options_;  // in table order
};

}  // namespace

void register_plant(CLI::App& app, std::function<int()>& run) {
  // Defaults: the node's own (ArmNodeConfig's initial values), never a copy of them.
  static const nodes::ArmNodeConfig kNode;
  struct Options {
    StackOptions stack;
    std::optional<double> substep;
    std::optional<double> duration = kNode.duration;
    bool wait_for_supervisor = kNode.wait_for_supervisor;
    ReaderCount state_readers{transport::topics::kJointState, kNode.wait_for_readers};
    ReaderCount truth_readers{transport::topics::kPlantTruth, kNode.wait_for_truth_readers};
    PlantParameterFlags parameters;
    double spin_us = kNode.spin_s * 1e6;
    int loop_cpu = -1;
    std::string stats_file;
    bool ros2_joint_states = kNode.ros2_joint_states;
    int wait_for_ros2_readers = kNode.wait_for_ros2_readers;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("plant", "The simulated arm on DDS: publishes joint_state, applies joint_command");
  o->stack.add_to(*cmd, "rs");
  cmd->add_option("--substep", o->substep,
                  "RK4 step [s] (default: the run file's plant_substep, else derived from the arm as `sim` does)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--duration", o->duration, "Run end [s] (default: scenario duration or the supervisor's run_start)");
  cmd->add_flag("--wait-for-supervisor", o->wait_for_supervisor, "Start only after the supervisor's run_start and schedule");
  o->state_readers.add_to(*cmd, "--wait-for-readers",
                          "joint_state readers to wait for before starting");
  o->truth_readers.add_to(*cmd, "--wait-for-truth-readers",
                          "plant_truth readers (recorder) to wait for");
  o->parameters.add_to(*cmd);
  cmd->add_option("--spin-us", o->spin_us,
                 "Realtime: busy-wait the last SPIN µs of each period instead of sleeping through it "
                 "(wake-up latency; costs that share of a core)")
      ->check(CLI::Range(0.0, 1e6))->capture_default_str();
  add_loop_cpu_option(*cmd, o->loop_cpu);
  cmd->add_option("--stats", o->stats_file, "Write loop statistics (misses, latency, jitter) as JSON here");
  cmd->add_flag("--ros2-joint-states", o->ros2_joint_states,
                "Also publish ROS 2's /joint_states (DDS rt/joint_states, sensor_msgs/JointState, URDF joint names)");
  cmd->add_option("--wait-for-ros2-readers", o->wait_for_ros2_readers, "rt/joint_states readers to wait for")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  cmd->callback([o, &run] {
    run = [o] {
      o->stack.start_process();
      nodes::SimArmConfig arm;
      arm.robot = o->stack.robot();
      for (const std::string& note : arm.robot.notes) spdlog::warn("{}", note);  // the arm's process says it once
      arm.control_period = o->stack.stack().control_period;
      arm.substep = o->substep ? *o->substep : o->stack.plant_substep(arm.control_period).substep;
      nodes::ArmNodeConfig c;
      c.stack = o->stack.stack();
      c.duration = o->duration;
      c.wait_for_supervisor = o->wait_for_supervisor;
      c.wait_for_readers = o->state_readers.resolve(c.stack);
      c.wait_for_truth_readers = o->truth_readers.resolve(c.stack);
      c.parameters = o->parameters.over(o->stack.plant_parameters());
      c.spin_s = o->spin_us * 1e-6;
      c.ros2_joint_states = o->ros2_joint_states;
      c.wait_for_ros2_readers = o->wait_for_ros2_readers;
      if (o->stack.has_scenario()) {
        const config::ScenarioConfig sc = o->stack.scenario(arm.robot.dof);
        arm.initial_q = sc.initial_q;
        arm.initial_qd = sc.initial_qd;
        // With a supervisor the schedule comes over DDS; without one the arm node applies it itself.
        if (!o->wait_for_supervisor) c.scenario = sc;
      }
      auto make = [&](const stack::StackSettings& stack, transport::Participant& participant) {
        nodes::ArmNodeConfig attempt = c;
        attempt.stack = stack;
        auto node = std::make_unique<nodes::ArmNode>(std::move(attempt), std::make_unique<nodes::SimArm>(arm), participant);
        // After the participant and the node exist: their middleware threads keep --cpus.
        if (o->loop_cpu >= 0) pin_this_thread(o->loop_cpu, "--loop-cpu");
        o->stack.raise_loop_thread();
        return node;
      };
      return run_node(o->stack, false, make, [&](const nodes::ArmNode& node, int rc) {
        if (!o->stats_file.empty()) write_plant_stats(o->stats_file, node.stats(), o->stack.period);
        return rc;
      });
    };
  });
}

void register_controller(CLI::App& app, std::function<int()>& run) {
  static const nodes::ControllerNodeConfig kNode;  // its defaults, never a copy of them
  struct Options {
    StackOptions stack;
    int loop_cpu = -1;
    double spin_us = kNode.spin_s * 1e6;
    ReaderCount command_readers{transport::topics::kJointCommand, kNode.wait_for_command_readers};
    ReaderCount status_readers{transport::topics::kControllerStatus, kNode.wait_for_status_readers};
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("controller", "The controller on DDS: answers each joint_state with a joint_command");
  o->stack.add_to(*cmd, "rcs");
  o->command_readers.add_to(*cmd, "--wait-for-readers",
                            "joint_command readers (plant, recorder) before answering");
  o->status_readers.add_to(*cmd, "--wait-for-status-readers",
                           "controller_status readers (recorder, supervisor)");
  add_loop_cpu_option(*cmd, o->loop_cpu);
  cmd->add_option("--spin-us", o->spin_us,
                  "Realtime: poll for each joint_state from SPIN µs before it is due (a period after the last) "
                  "until SPIN µs after, instead of sleeping until it comes (its arrival then wakes no thread; costs "
                  "about that share of a core)")
      ->check(CLI::Range(0.0, 1e6))->capture_default_str();
  cmd->callback([o, &run] {
    run = [o] {
      // The poll yields only to threads of its own priority: at --rt-priority its middleware
      // threads (one below) on the same and only CPU never run until it ends, and each state
      // waits for that (median state->command latency 297 µs against 97 µs with --loop-cpu
      // elsewhere, docs/performance.md).
      if (o->stack.mode == "realtime" && o->spin_us > 0 && o->stack.rt_priority > 0 &&
          o->stack.loop_on_the_only_middleware_cpu(o->loop_cpu)) {
        throw std::invalid_argument(
            fmt::format("--spin-us {} with --rt-priority {}: the loop thread would poll on CPU {}, the only CPU of its "
                        "middleware threads (--cpus {}), which would then not run until each poll ends; give "
                        "--loop-cpu another CPU, or drop --spin-us",
                        o->spin_us, o->stack.rt_priority, o->loop_cpu >= 0 ? std::to_string(o->loop_cpu) : o->stack.cpus,
                        o->stack.cpus));
      }
      o->stack.start_process();
      nodes::ControllerNodeConfig c;
      c.robot = o->stack.robot();
      c.controller = o->stack.controller(c.robot.dof);
      c.trajectory = o->stack.scenario(c.robot.dof).trajectory;
      c.stack = o->stack.stack();
      c.wait_for_command_readers = o->command_readers.resolve(c.stack);
      c.wait_for_status_readers = o->status_readers.resolve(c.stack);
      c.spin_s = o->spin_us * 1e-6;
      auto make = [&](const stack::StackSettings& stack, transport::Participant& participant) {
        nodes::ControllerNodeConfig attempt = c;
        attempt.stack = stack;
        auto node = std::make_unique<nodes::ControllerNode>(std::move(attempt), participant);
        if (o->loop_cpu >= 0) pin_this_thread(o->loop_cpu, "--loop-cpu");  // as the plant's
        o->stack.raise_loop_thread();
        return node;
      };
      return run_node(o->stack, false, make, [](const nodes::ControllerNode&, int rc) { return rc; });
    };
  });
}

void register_supervisor(CLI::App& app, std::function<int()>& run) {
  static const nodes::SupervisorNodeConfig kNode;  // its defaults, never a copy of them
  struct Options {
    StackOptions stack;
    ReaderCount event_readers{transport::topics::kEvent, kNode.expect_event_readers};
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("supervisor", "Runs the scenario timeline and the safety monitor; ends the run");
  o->stack.add_to(*cmd, "rs");
  o->event_readers.add_to(*cmd, "--expect",
                          "Event readers (plant, controller, recorder…) to wait for before run_start",
                          CLI::PositiveNumber);
  cmd->callback([o, &run] {
    run = [o] {
      o->stack.start_process();
      nodes::SupervisorNodeConfig c;
      const config::RobotConfig robot = o->stack.robot();
      c.scenario = o->stack.scenario(robot.dof);
      c.limits = sim::safety_limits_for(robot);
      c.stack = o->stack.stack();
      c.expect_event_readers = o->event_readers.resolve(c.stack);
      auto make = [&](const stack::StackSettings& stack, transport::Participant& participant) {
        nodes::SupervisorNodeConfig attempt = c;
        attempt.stack = stack;
        return std::make_unique<nodes::SupervisorNode>(std::move(attempt), participant);
      };
      return run_node(o->stack, false, make, [](const nodes::SupervisorNode& node, int rc) {
        // SPEC §11: a run that ended in an e-stop is a failed run.
        if (rc == 0 && node.stats().estops > 0) {
          spdlog::error("{}{}", launch::kRunFailedMarker, node.stats().first_estop);
          rc = launch::kRunFailedExitCode;
        }
        return rc;
      });
    };
  });
}

namespace {

/// The current time as strftime writes it with `format`, in local time or UTC.
std::string now_as(const char* format, bool local) {
  const std::time_t now = std::time(nullptr);
  std::tm time{};
  if (local) {
    localtime_r(&now, &time);
  } else {
    gmtime_r(&now, &time);
  }
  char text[64];
  std::strftime(text, sizeof text, format, &time);
  return text;
}

/// rosbag2's default name pattern, in the working directory, named after the run when there is
/// one: <run>_YYYY_MM_DD-HH_MM_SS.mcap (else adaptarm_…); "_2", "_3"… before ".mcap" when that
/// exists, so a re-launched stack never replaces an earlier recording.
std::string timestamped_recording_name(const std::string& run_file) {
  const std::string stem = run_file.empty() ? "adaptarm" : std::filesystem::path(run_file).stem().string();
  const std::string base = stem + now_as("_%Y_%m_%d-%H_%M_%S", true);
  std::string name = base + ".mcap";
  for (int k = 2; std::filesystem::exists(name); ++k) name = base + "_" + std::to_string(k) + ".mcap";
  return name;
}

std::string utc_now_iso() { return now_as("%Y-%m-%dT%H:%M:%SZ", false); }

std::string exact(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

/// The run files this recorder was given (directly or through --run) and the stack settings.
recorder::RunDescription describe_recorded_run(const StackOptions& o, const stack::StackSettings& stack,
                                            const transport::Participant& participant) {
  recorder::RunFiles files;
  files.run = o.run_file;
  if (!o.run_file.empty()) {
    const config::RunConfig run = config::load_run_config(o.run_file);
    files.robot = run.robot.source_file;
    files.controller = run.controller_file;
    files.scenario = run.scenario.source_file;
    files.run_extends.assign(run.run_chain.begin() + 1, run.run_chain.end());  // so it re-runs from itself alone
  }
  if (!o.robot_file.empty()) files.robot = o.robot_file;
  if (!o.controller_file.empty()) files.controller = o.controller_file;
  if (!o.scenario_file.empty()) files.scenario = o.scenario_file;
  recorder::KeyValueMap settings;
  settings["mode"] = o.mode;
  settings["control_period"] = exact(stack.control_period);
  settings["lockstep_deadline_s"] = exact(stack.lockstep_deadline_s);
  settings["domain"] = std::to_string(participant.config().domain_id);
  settings["prefix"] = participant.config().topic_prefix;
  settings["partition"] = participant.config().partition;
  settings["recorder_vendor"] = std::string(transport::to_string(participant.vendor()));
  // Set by `adaptarm launch` for every process of a stack: which vendor each one runs.
  if (const char* vendors = std::getenv("ADAPTARM_STACK_VENDORS")) settings["stack_vendors"] = vendors;
  settings["started_utc"] = utc_now_iso();
  // Which plant stepped the arm, and with which sub-step: the robot file's backend or --plant's
  // (`launch --set plant=…` gives every process of the stack the same flag), and the sub-step the
  // plant process derives for it (a plant's own --substep is not seen here).
  if (!files.robot.empty()) {
    settings[recorder::kPlantBackendKey] = o.robot().plant.backend;
    settings["plant_substep"] = exact(o.plant_substep(stack.control_period).substep);
  }
  return recorder::describe_run(files, settings);
}

}  // namespace

void register_recorder(CLI::App& app, std::function<int()>& run) {
  struct Options {
    StackOptions stack;
    std::string output;
    bool overwrite = false;
    std::string compression = "zstd";
    std::uint64_t chunk_size = 1024 * 1024;
    std::vector<std::string> topics;
    bool keep_running = false;
    double frames_period = 0;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("record", "Records the stack's topics to MCAP (the recorder process)");
  cmd->alias("recorder");
  o->stack.add_to(*cmd, "rcs");  // the run's files are attached to the recording
  cmd->add_option("-o,--output", o->output,
                  "MCAP file (default here: <run>_YYYY_MM_DD-HH_MM_SS.mcap, numbered if it exists; adaptarm_… "
                  "without --run)");
  cmd->add_flag("--overwrite", o->overwrite, "Replace the output file if it exists (default: refuse)");
  cmd->add_option("--compression", o->compression, "Chunk compression")->check(CLI::IsMember({"zstd", "lz4", "none"}))
      ->capture_default_str();
  cmd->add_option("--chunk-size", o->chunk_size, "Uncompressed chunk size [bytes]")->capture_default_str();
  cmd->add_option("--topics", o->topics, "Topic suffixes to record (default: all)");
  cmd->add_flag("--keep-running", o->keep_running, "Do not stop at run_end (stop with Ctrl-C)");
  cmd->add_option("--frames-period", o->frames_period,
                  "Record the arm's tf (3D viewers) at most this often in stack time [s] (0: every state)")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  cmd->callback([o, &run] {
    run = [o] {
      o->stack.start_process();
      nodes::RecorderNodeConfig c;
      c.path = o->output.empty() ? timestamped_recording_name(o->stack.run_file) : o->output;
      if (!o->overwrite && std::filesystem::exists(c.path)) {
        throw std::runtime_error("record: output '" + c.path + "' exists: pass --overwrite to replace it");
      }
      c.options.overwrite = o->overwrite;
      c.topics = o->topics;
      c.options.writer.compression = o->compression == "zstd"  ? recorder::Compression::Zstd
                                     : o->compression == "lz4" ? recorder::Compression::Lz4
                                                               : recorder::Compression::None;
      c.options.writer.chunk_size = o->chunk_size;
      c.stack = o->stack.stack();
      c.stop_on_run_end = !o->keep_running;
      auto participant = o->stack.participant(/*bulk_receiver=*/true);
      c.run = describe_recorded_run(o->stack, c.stack, *participant);
      if (!o->stack.run_file.empty() || !o->stack.robot_file.empty()) {  // the arm for 3D viewers
        c.frames = std::make_shared<const frames::ArmFrames>(frames::robot_frames(o->stack.robot()));
        c.frames_period_s = o->frames_period;
      }
      // Started alone it would otherwise sit silent until a stack appears: say what it waits for.
      const auto& t = participant->config();
      spdlog::info("waiting for a stack on domain {}{} ({} mode, topics {}*){}", t.domain_id,
                   t.partition.empty() ? std::string() : ", partition " + t.partition, o->stack.mode, t.topic_prefix,
                   c.stop_on_run_end ? "; stops after its run ends, or on Ctrl-C" : "; stops on Ctrl-C (--keep-running)");
      auto node = std::make_unique<nodes::RecorderNode>(std::move(c), *participant);
      return bounded_teardown(node->run(stack::ShutdownFlag::flag()), node, participant);
    };
  });
}

}  // namespace adaptarm::cli
