#include "stack_options.hpp"

#include <sched.h>
#include <spdlog/spdlog.h>
#include <sys/mman.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "adaptarm/config/config_error.hpp"
#include "adaptarm/transport/builtin_backends.hpp"

namespace adaptarm::cli {
namespace {

/// "0,2-3" -> {0, 2, 3}; empty on a malformed list or a CPU outside the cpu_set_t.
std::vector<int> parse_cpu_list(const std::string& text) {
  std::vector<int> cpus;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t comma = std::min(text.find(',', pos), text.size());
    const std::string item = text.substr(pos, comma - pos);
    int first = -1, last = -1;
    char tail = 0;
    if (std::sscanf(item.c_str(), "%d-%d%c", &first, &last, &tail) == 2 ||
        (std::sscanf(item.c_str(), "%d%c", &first, &tail) == 1 && (last = first, true))) {
      if (first < 0 || last < first || last >= CPU_SETSIZE) return {};
      for (int c = first; c <= last; ++c) cpus.push_back(c);
    } else {
      return {};
    }
    pos = comma + 1;
  }
  return cpus;
}

void set_affinity(pid_t tid, const std::vector<int>& cpus, const std::string& what) {
  cpu_set_t set;
  CPU_ZERO(&set);
  for (int c : cpus) CPU_SET(c, &set);
  if (sched_setaffinity(tid, sizeof set, &set) != 0) {
    throw std::runtime_error(what + ": sched_setaffinity: " + std::strerror(errno) + " (no such CPU here?)");
  }
}

}  // namespace

void pin_this_thread(int cpu, const std::string& flag) {
  set_affinity(0, {cpu}, flag + " " + std::to_string(cpu));
}

void StackOptions::add_to(CLI::App& cmd, const std::string& need, Verb verb) {
  logger_name_ = cmd.get_name() == "record" ? "recorder" : cmd.get_name();  // as the nodes name theirs
  cmd.add_option("--run", run_file, "Run file giving robot, controller and scenario (config/runs/*.yaml)")
      ->check(CLI::ExistingFile);
  if (need.find('r') != std::string::npos) cmd.add_option("--robot", robot_file, "Robot file (overrides --run)")->check(CLI::ExistingFile);
  if (need.find('c') != std::string::npos) {
    cmd.add_option("--controller", controller_file, "Controller file (overrides --run)")->check(CLI::ExistingFile);
  }
  if (need.find('s') != std::string::npos) {
    cmd.add_option("--scenario", scenario_file, "Scenario file (overrides --run)")->check(CLI::ExistingFile);
  }
  // Every verb takes it, so `launch --set plant=mujoco` reaches the plant process; only it steps the arm.
  cmd.add_option("--plant", plant, "Plant backend instead of the robot file's plant.backend (the plant process)")
      ->check(CLI::IsMember({"rk4", "mujoco"}));
  cmd.add_option("--dds", dds,
                 "DDS vendor: fastdds | cyclonedds | inmemory (default: $ADAPTARM_DDS, else fastdds; cyclonedds in a "
                 "build without Fast DDS)");
  domain_option_ = cmd.add_option("--domain", domain, "DDS domain id (default: $ADAPTARM_DOMAIN_ID, else 0)")
                       ->check(CLI::Range(0, 232));
  cmd.add_option("--prefix", prefix, "Topic prefix")->capture_default_str();
  cmd.add_option("--partition", partition, "DDS partition (several stacks on one domain)");
  cmd.add_option("--vendor-config", vendor_config, "Fast DDS XML profile or Cyclone config passed to the vendor");
  cmd.add_option("--mode", mode, "Clock mode")->check(CLI::IsMember({"lockstep", "realtime"}))->capture_default_str();
  period_option_ = cmd.add_option("--period", period, "Control period [s] (default: the run file's)")
                       ->check(CLI::PositiveNumber)
                       ->capture_default_str();
  cmd.add_option("--log-level", log_level, "trace | debug | info | warn | error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}))
      ->capture_default_str();
  if (verb == Verb::kTool) return;
  cmd.add_option("--lockstep-deadline", lockstep_deadline, "Lockstep: a controller answering none of the plant's re-sends for this long is gone (deadline miss, safe mode) [s]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd.add_option("--roster", roster,
                 "The stack's processes by role, e.g. recorder,supervisor,plant,controller: the readers to wait for "
                 "derive from it (default: $ADAPTARM_ROSTER, which `launch` sets; explicit --wait-for-*/--expect win)")
      ->check([](const std::string& v) {
        try {
          (void)stack::Roster::parse(v);
          return std::string();
        } catch (const std::invalid_argument& e) {
          return std::string(e.what());
        }
      });
  cmd.add_option("--start-timeout", start_timeout,
                 "Give up (exit 4) when the stack has not assembled after this long, naming who is missing [s]; 0 = wait forever")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd.add_option("--rediscover-after", rediscover_after,
                 "Secure mode: when the stack's peers have not all matched after this long, recreate the DDS "
                 "participant (new GUID, fresh authentication handshakes), at most 3 times [s]; 0 = never")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd.add_option("--rt-priority", rt_priority,
                 "SCHED_FIFO priority 1-99 and mlockall for a realtime loop (needs root or CAP_SYS_NICE); 0 = off")
      ->check(CLI::Range(0, 99))
      ->capture_default_str();
  cmd.add_option("--cpus", cpus,
                 "CPUs the process runs on, e.g. 2,3 or 2-3 (isolated cores on a realtime host); default: all")
      ->check([](const std::string& v) { return parse_cpu_list(v).empty() ? "expected a list like 2,3 or 2-3, got '" + v + "'" : std::string(); });
}

bool StackOptions::loop_on_the_only_middleware_cpu(int loop_cpu) const {
  const std::vector<int> middleware = parse_cpu_list(cpus);
  return middleware.size() == 1 && (loop_cpu < 0 || loop_cpu == middleware.front());
}

void StackOptions::start_process() const {
  spdlog::set_level(spdlog::level::from_str(log_level));
  // The verb's own lines (not a node's) under its name, not an empty "[]".
  spdlog::set_default_logger(spdlog::default_logger()->clone(logger_name_));
  spdlog::set_pattern("[%H:%M:%S.%e] [%n] [%^%l%$] %v");
  stack::ShutdownFlag::install();
  if (rt_priority > 0) {
    // Like ros2_control's thread_priority + lock_memory: the loop must not wait for the
    // scheduler or a page fault. Threads created later (the middleware's) inherit the policy,
    // one below the loop thread's (raise_loop_thread): a FIFO thread never yields to an equal
    // one, and a woken loop thread must not wait behind them.
    sched_param param{};
    param.sched_priority = std::max(1, rt_priority - 1);
    if (sched_setscheduler(0, SCHED_FIFO, &param) != 0) {
      throw std::runtime_error("--rt-priority " + std::to_string(rt_priority) + ": sched_setscheduler(SCHED_FIFO): " +
                               std::strerror(errno) + " (needs root or CAP_SYS_NICE)");
    }
    if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
      spdlog::warn("--rt-priority: mlockall failed ({}): page faults may add latency", std::strerror(errno));
    }
  }
  if (!cpus.empty()) set_affinity(0, parse_cpu_list(cpus), "--cpus " + cpus);
}

void StackOptions::raise_loop_thread() const {
  if (rt_priority <= 1) return;
  sched_param param{};
  param.sched_priority = rt_priority;
  if (sched_setscheduler(0, SCHED_FIFO, &param) != 0) {  // Linux: the calling thread only
    throw std::runtime_error("--rt-priority " + std::to_string(rt_priority) + ": the loop thread's sched_setscheduler: " +
                             std::strerror(errno));
  }
}

stack::StackSettings StackOptions::stack() const {
  stack::StackSettings s;
  s.mode = transport::clock_mode_from_string(mode);
  s.control_period = period;
  if (period_option_ && period_option_->count() == 0 && !run_file.empty()) {
    s.control_period = config::load_run_config(run_file).control_period;
  }
  s.lockstep_deadline_s = lockstep_deadline;
  s.start_timeout_s = start_timeout;
  std::string list = roster;
  if (list.empty()) {
    if (const char* env = std::getenv(stack::kRosterEnv)) list = env;
  }
  try {
    s.roster = stack::Roster::parse(list);
  } catch (const std::invalid_argument& e) {
    throw config::ConfigError(std::string("$") + stack::kRosterEnv + ": " + e.what());
  }
  return s;
}

std::unique_ptr<transport::Participant> StackOptions::participant(bool bulk_receiver) const {
  transport::register_builtin_backends();
  transport::TransportConfig t;
  t.vendor = dds.empty() ? transport::default_vendor() : transport::vendor_from_string(dds);
  t.domain_id = domain_id();
  if (const auto range = transport::ephemeral_ports())
    if (const auto warning = transport::ephemeral_port_warning(t.domain_id, *range)) spdlog::warn("{}", *warning);
  t.topic_prefix = prefix;
  t.partition = partition;
  t.vendor_config_file = vendor_config;
  t.bulk_receiver = bulk_receiver;
  return transport::make_participant(t);
}

int StackOptions::domain_id() const {
  return domain_option_ && domain_option_->count() > 0 ? domain : transport::environment_domain_id().value_or(0);
}

std::string StackOptions::pick(const std::string& flag, const std::string& run_key) const {
  if (!flag.empty()) return flag;
  if (run_file.empty()) throw config::ConfigError("no --" + run_key + " given (and no --run file)");
  // The run file names the three parts; reading it is cheap and keeps one source of truth.
  const config::RunConfig run = config::load_run_config(run_file);
  if (run_key == "robot") return run.robot.source_file;
  if (run_key == "controller") return run.controller_file;
  return run.scenario.source_file;
}

config::ArmParameters StackOptions::plant_parameters() const {
  return run_file.empty() ? config::ArmParameters{} : config::load_run_config(run_file).plant;
}

config::RobotConfig StackOptions::robot() const {
  // Through the run file when there is one: its plant_friction is the plant process's (the
  // controller's nominal stays the robot file's friction), as in `adaptarm sim`.
  config::RobotConfig robot = run_file.empty() ? config::load_robot_config(pick(robot_file, "robot"))
                                               : config::load_run_config(run_file, {robot_file, controller_file, scenario_file}).robot;
  if (!plant.empty()) config::select_plant_backend(robot, plant);
  return robot;
}

controller::ControllerConfig StackOptions::controller(int dof) const {
  // Through the run file when there is one: its controller_overrides apply to any controller.
  if (!run_file.empty()) return config::load_run_config(run_file, {robot_file, controller_file, scenario_file}).controller;
  return config::load_controller_config(pick(controller_file, "controller"), dof);
}

config::PlantSubstep StackOptions::plant_substep(double control_period) const {
  if (!run_file.empty()) {
    const config::RunConfig run = config::load_run_config(run_file, {robot_file, controller_file, scenario_file});
    // --plant swaps the backend the run's sub-step was derived for.
    if (plant.empty() || !run.plant_substep_origin.derived) return run.plant_substep_origin;
    return config::derive_plant_substep(robot(), &run.controller, control_period);
  }
  return config::derive_plant_substep(robot(), nullptr, control_period);
}

config::ScenarioConfig StackOptions::scenario(int dof) const {
  return config::bind_scenario(config::load_scenario_config(pick(scenario_file, "scenario")), dof);
}

}  // namespace adaptarm::cli
