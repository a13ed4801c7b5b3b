#include "adaptarm/nodes/plant_node.hpp"

#include "adaptarm/nodes/ros2_joint_states.hpp"

#include <spdlog/spdlog.h>
#include <sys/prctl.h>

#include <algorithm>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "adaptarm/controller/parameters.hpp"
#include "adaptarm/nodes/schedule_codec.hpp"

namespace adaptarm::nodes {
namespace {

using Clock = std::chrono::steady_clock;
using transport::topics::kDisturbance;
using transport::topics::kEvent;
using transport::topics::kJointCommand;
using transport::topics::kJointState;
using transport::topics::kParamEvent;
using transport::topics::kParamRequest;
using transport::topics::kPlantTruth;

// While no command has ever arrived (discovery still settling), re-send the state this often:
// a state written before the controller's reader matched is gone (volatile durability).
constexpr auto kStartupResend = std::chrono::milliseconds(50);

const std::vector<control::ParameterSpec> kPlantParameters = {
    {"damping", control::Constraint::Positive, false},
    {"safe_mode", control::Constraint::Boolean, false},  // 0 = hold (brakes), 1 = damping
};

}  // namespace

SafeMode safe_mode_from_string(std::string_view name) {
  if (name == "hold") return SafeMode::Hold;
  if (name == "damping") return SafeMode::Damping;
  throw std::invalid_argument("safe mode: expected 'hold' or 'damping', got '" + std::string(name) + "'");
}

struct PlantNode::Impl {
  PlantNodeConfig cfg;
  transport::Participant& participant;
  sim::PlantRunner runner;
  std::shared_ptr<spdlog::logger> log;

  std::unique_ptr<transport::Publisher<msg::JointState>> state_pub;
  std::unique_ptr<transport::Publisher<msg::PlantTruth>> truth_pub;
  std::unique_ptr<Ros2JointStatePublisher> ros2_pub;  // --ros2-joint-states
  std::unique_ptr<transport::Publisher<msg::ParamEvent>> param_pub;
  EventPublisher events;
  std::unique_ptr<transport::Subscriber<msg::JointCommand>> command_sub;
  std::unique_ptr<transport::Subscriber<msg::Disturbance>> disturbance_sub;
  std::unique_ptr<transport::Subscriber<msg::Event>> event_sub;
  std::unique_ptr<transport::Subscriber<msg::ParamRequest>> param_sub;

  // Lockstep: the loop state below is stepped by on_lockstep_command (middleware thread) and by
  // the loop thread on deadline misses, frozen states and e-stop; loop_mutex serialises them.
  std::mutex loop_mutex;
  std::condition_variable loop_wake;  // the loop thread must take over (see on_lockstep_command)
  Clock::time_point last_period_end;  // when the newest state went out
  bool loop_active = false;
  bool any_command = false;
  std::optional<msg::JointCommand> pending_command;  // an answer not applied yet
  std::atomic<std::thread::id> loop_owner{};          // the thread holding loop_mutex, if any
  PlantNodeStats* loop_stats = nullptr;  // the run's stats while loop_active

  // Realtime: written by the middleware callback, read by the loop.
  std::mutex mutex;
  std::optional<msg::JointCommand> rt_command;  // realtime: newest command
  std::int64_t rt_command_arrival_ns = 0;
  std::atomic<std::uint64_t> rt_deadline_misses{0};

  // Loop state.
  RequestDeduper dedupe;
  bool run_started = false;
  bool run_ended = false;
  bool estop = false;
  bool safe = false;
  std::size_t schedule_expected = 0, schedule_received = 0;
  std::optional<std::uint64_t> end_seq;
  std::vector<ScheduledFault> faults;
  // The last kCommandHistory applied commands, for delay faults (a ring: no allocation per step).
  static constexpr std::size_t kCommandHistory = 4096;
  std::vector<Eigen::VectorXd> command_ring;
  std::size_t commands_stored = 0;
  Eigen::VectorXd command_tau;  // the command being applied, decoded
  Eigen::VectorXd tau, safe_tau;
  msg::JointState state_msg;
  msg::PlantTruth truth_msg;
  std::vector<std::int64_t> publish_ns_ring = std::vector<std::int64_t>(4096, 0);

  Impl(PlantNodeConfig c, transport::Participant& p)
      : cfg(std::move(c)),
        participant(p),
        runner(cfg.robot, cfg.stack.control_period, cfg.substep, initial(cfg.initial_q), initial(cfg.initial_qd)),
        log(spdlog::default_logger()->clone(cfg.name)),
        events(p, cfg.name, cfg.stack) {
    const auto& st = cfg.stack;
    state_pub = p.create_publisher<msg::JointState>(recorded_qos(kJointState, st));
    truth_pub = p.create_publisher<msg::PlantTruth>(recorded_qos(kPlantTruth, st));
    if (cfg.ros2_joint_states) ros2_pub = std::make_unique<Ros2JointStatePublisher>(p, runner.model().joint_names());
    param_pub = p.create_publisher<msg::ParamEvent>(stack_qos(kParamEvent, st));
    transport::SubscriberCallbacks<msg::JointCommand> command_callbacks;
    if (st.mode == transport::ClockMode::kLockstep) {
      // The step runs in the middleware thread that delivers the answer: handing it to the loop
      // thread cost a wake-up per step, ~40 % of the round-trip rate (docs/performance.md).
      command_callbacks.on_data = [this](const msg::JointCommand& cmd) { on_lockstep_command(cmd); };
    } else {
      command_callbacks.on_data = [this](const msg::JointCommand& cmd) {
        std::lock_guard<std::mutex> lock(mutex);
        rt_command = cmd;
        rt_command_arrival_ns = static_cast<std::int64_t>(monotonic_ns());
      };
      command_callbacks.on_deadline_missed = [this](std::uint64_t) { rt_deadline_misses.fetch_add(1); };
    }
    command_sub = p.create_subscriber<msg::JointCommand>(stack_qos(kJointCommand, st), std::move(command_callbacks));
    disturbance_sub = p.create_subscriber<msg::Disturbance>(stack_qos(kDisturbance, st));
    event_sub = p.create_subscriber<msg::Event>(stack_qos(kEvent, st));
    param_sub = p.create_subscriber<msg::ParamRequest>(stack_qos(kParamRequest, st));
    tau.setZero(runner.dof());
    safe_tau.setZero(runner.dof());
    command_tau.setZero(runner.dof());
    command_ring.assign(kCommandHistory, Eigen::VectorXd::Zero(runner.dof()));
    if (cfg.duration) end_seq = seq_of(*cfg.duration);
    if (cfg.scenario) {
      const config::ScenarioConfig sc = config::bind_scenario(*cfg.scenario, runner.dof());
      runner.add_scenario(sc);
      for (const auto& f : sc.faults) faults.push_back(ScheduledFault{f.kind, f.at, f.at + f.duration, f.delay_s});
      if (!cfg.duration) end_seq = seq_of(sc.duration);
    }
    publish_parameters(0, "", true, "");
  }

  static Eigen::VectorXd initial(const std::vector<double>& v) { return to_eigen(v); }

  std::uint64_t seq_of(double t) const {
    return static_cast<std::uint64_t>(std::llround(t / cfg.stack.control_period));
  }

  bool lockstep() const { return cfg.stack.mode == transport::ClockMode::kLockstep; }

  std::uint64_t stamp(std::uint64_t seq) const {
    return lockstep() ? step_stamp_ns(seq, cfg.stack.control_period) : monotonic_ns();
  }

  // --- incoming non-loop topics -------------------------------------------------------------

  void handle_inputs(PlantNodeStats& stats) {
    for (const msg::Disturbance& d : disturbance_sub->take_all()) apply_disturbance(d);
    for (const msg::Event& e : event_sub->take_all()) handle_event(e);
    for (const msg::ParamRequest& r : param_sub->take_all()) handle_param(r);
    (void)stats;
  }

  void apply_disturbance(const msg::Disturbance& d) {
    ++schedule_received;
    try {
      const ScheduleItem item = decode_schedule_item(d, runner.dof());
      std::visit(
          [this](const auto& x) {
            using T = std::decay_t<decltype(x)>;
            if constexpr (std::is_same_v<T, plant::DisturbanceProfile>) {
              runner.add_disturbance(x);
            } else if constexpr (std::is_same_v<T, config::PayloadEvent>) {
              runner.add_payload_event(x);
            } else if constexpr (std::is_same_v<T, ScheduledFault>) {
              faults.push_back(x);
            } else {
              runner.remove_disturbance(x.id);
            }
          },
          item);
      log->debug("schedule item '{}' accepted", d.id);
    } catch (const std::exception& e) {
      log->error("refused disturbance '{}': {}", d.id, e.what());
      events.publish(msg::EventKind::kError, stamp(runner.seq()), "disturbance '" + d.id + "' refused: " + e.what());
    }
  }

  void handle_event(const msg::Event& e) {
    if (e.source == cfg.name) return;
    switch (e.kind) {
      case msg::EventKind::kRunStart:
        if (run_started) break;  // the supervisor repeats it until the run is under way
        run_started = true;
        if (e.value > 0) end_seq = seq_of(e.value);
        schedule_expected = e.limit > 0 ? static_cast<std::size_t>(e.limit) : 0;
        log->info("run '{}' started by {}: {} s, {} scheduled items", e.detail, e.source, e.value, schedule_expected);
        break;
      case msg::EventKind::kRunEnd:
        run_ended = true;
        break;
      case msg::EventKind::kEstop:
        if (!estop) log->warn("e-stop from {}: {}", e.source, e.detail);
        estop = true;
        break;
      case msg::EventKind::kEstopClear:
        if (estop) log->info("e-stop cleared by {}", e.source);
        estop = false;
        break;
      default:
        break;
    }
  }

  std::vector<msg::Parameter> parameter_set() const {
    return {{"damping", {cfg.damping}}, {"safe_mode", {cfg.safe_mode == SafeMode::Damping ? 1.0 : 0.0}}};
  }

  void publish_parameters(std::uint64_t request_id, const std::string& name, bool accepted, const std::string& reason) {
    msg::ParamEvent ev;
    ev.request_id = request_id;
    ev.target = cfg.name;
    ev.name = name;
    ev.accepted = accepted;
    ev.reason = reason.substr(0, msg::kLongStringBound);
    ev.applied_at_seq = runner.seq();
    ev.parameters = parameter_set();
    (void)param_pub->publish(ev);
  }

  void handle_param(const msg::ParamRequest& r) {
    if (r.target != cfg.name || !dedupe.first_time(r.request_id)) return;
    const auto spec = std::find_if(kPlantParameters.begin(), kPlantParameters.end(),
                                   [&](const auto& s) { return s.name == r.name; });
    control::ParameterResult result =
        spec == kPlantParameters.end()
            ? control::ParameterResult::refused("unknown parameter '" + r.name + "' (plant has damping, safe_mode)")
            : control::check_parameter(*spec, r.values, runner.dof());
    if (result) {
      if (r.name == "damping") cfg.damping = r.values[0];
      if (r.name == "safe_mode") cfg.safe_mode = r.values[0] != 0 ? SafeMode::Damping : SafeMode::Hold;
      log->info("parameter {} = {} applied at step {}", r.name, control::format_values(r.values), runner.seq());
    } else {
      log->warn("parameter request refused: {}", result.reason);
    }
    publish_parameters(r.request_id, r.name, result.ok, result.reason);
  }

  // --- loop helpers ---------------------------------------------------------------------------

  const ScheduledFault* active_fault(FaultKind kind) const {
    const double t = runner.time();
    for (const auto& f : faults) {
      if (f.kind == kind && t >= f.start - 1e-12 && t < f.end - 1e-12) return &f;
    }
    return nullptr;
  }

  void publish_state(PlantNodeStats& stats) {
    const std::uint64_t seq = runner.seq();
    if (active_fault(FaultKind::FreezeState)) return;  // the state stream stops for the fault window
    state_msg.stamp_ns = stamp(seq);
    state_msg.seq = seq;
    assign(state_msg.q, runner.q());  // into the message's own buffers: no allocation per step
    assign(state_msg.qd, runner.qd());
    assign(state_msg.tau, runner.applied_torque());
    publish_ns_ring[seq % publish_ns_ring.size()] = static_cast<std::int64_t>(monotonic_ns());
    if (auto s = state_pub->publish(state_msg); !s) log->error("joint_state not sent: {}", s.message());
    if (ros2_pub) {
      if (auto s = ros2_pub->publish(state_msg.stamp_ns, runner.q(), runner.qd(), runner.applied_torque()); !s) {
        log->error("rt/joint_states not sent: {}", s.message());
      }
    }
    // The truth costs M, C, G evaluations (finite differences for a URDF arm): only for a reader.
    if (truth_pub->matched_count() == 0) return;
    const plant::PlantTruth truth = runner.truth();
    truth_msg.stamp_ns = state_msg.stamp_ns;
    truth_msg.seq = seq;
    truth_msg.m_norm = truth.mass_norm;
    truth_msg.c_norm = truth.coriolis_norm;
    truth_msg.g_norm = truth.gravity_norm;
    truth_msg.energy = truth.energy;
    truth_msg.disturbance = to_std(truth.disturbance);
    truth_msg.friction = to_std(truth.friction);
    truth_msg.payload = runner.payloads();
    truth_msg.safe_mode = safe;
    (void)truth_pub->publish(truth_msg);
    (void)stats;
  }

  static void assign(std::vector<double>& to, const Eigen::VectorXd& from) {
    to.assign(from.data(), from.data() + from.size());
  }

  void set_safe(bool on, const char* why, PlantNodeStats& stats) {
    if (on == safe) return;
    safe = on;
    if (on) {
      ++stats.safe_mode_entries;
      log->warn("safe mode ({}) at t = {:.3f} s: {}", cfg.safe_mode == SafeMode::Hold ? "hold" : "damping",
                runner.time(), why);
      events.publish(msg::EventKind::kSafeModeEnter, stamp(runner.seq()), why);
    } else {
      log->info("safe mode left at t = {:.3f} s: {}", runner.time(), why);
      events.publish(msg::EventKind::kSafeModeExit, stamp(runner.seq()), why);
    }
  }

  // Applies `command` (or safe mode when absent) for one period.
  void advance(const Eigen::VectorXd* command, const char* missing_reason, PlantNodeStats& stats) {
    if (estop) {
      set_safe(true, "e-stop", stats);
    } else if (command) {
      set_safe(false, "commands resumed", stats);
    } else {
      set_safe(true, missing_reason, stats);
    }
    if (!safe) {
      command_ring[commands_stored++ % kCommandHistory] = *command;
      tau = *command;
      if (const ScheduledFault* delay = active_fault(FaultKind::DelayCommands)) {
        // Apply the command that answered the state `lag` periods ago: a transport delay of
        // delay_s (lag 0 is the current command; none that old yet: zero torque).
        const auto lag = static_cast<std::size_t>(std::llround(delay->delay_s / cfg.stack.control_period));
        if (lag < std::min(commands_stored, kCommandHistory)) {
          tau = command_ring[(commands_stored - 1 - lag) % kCommandHistory];
        } else {
          tau.setZero();
        }
      }
      runner.clamp_to_effort(tau);
      runner.step(tau);
      ++stats.commands_applied;
    } else if (cfg.safe_mode == SafeMode::Hold) {
      runner.step_held();
    } else {
      safe_tau = -cfg.damping * runner.qd();
      runner.step(safe_tau);
    }
    ++stats.steps;
  }

  bool finished() const { return end_seq && runner.seq() >= *end_seq; }

  // Blocks until the stack is ready to start (readers matched, supervisor's run_start).
  bool wait_for_start(const std::atomic<bool>& stop, PlantNodeStats& stats) {
    auto last_log = Clock::now();
    while (!stop) {
      handle_inputs(stats);
      const bool readers = state_pub->matched_count() >= cfg.wait_for_readers &&
                           truth_pub->matched_count() >= cfg.wait_for_truth_readers &&
                           (!ros2_pub || ros2_pub->matched_count() >= cfg.wait_for_ros2_readers) &&
                           command_sub->matched_count() >= 1;
      const bool supervisor = !cfg.wait_for_supervisor ||
                              (run_started && schedule_received >= schedule_expected);
      if (readers && supervisor) return true;
      if (Clock::now() - last_log > std::chrono::seconds(5)) {
        log->info("waiting: joint_state readers {}/{}, controller {}, supervisor {}", state_pub->matched_count(),
                  cfg.wait_for_readers, command_sub->matched_count() >= 1 ? "matched" : "not matched",
                  supervisor ? "ready" : "waiting for run_start/schedule");
        last_log = Clock::now();
      }
      state_pub->wait_for_matched(cfg.wait_for_readers, std::chrono::milliseconds(20));
    }
    return false;
  }

  // --- lockstep: one period per command answering the current state (SPEC §3.2) ----------

  // Frozen state stream: no state was sent, so no answer can come. E-stop: the controller stopped
  // commanding and the plant would ignore a command anyway. Neither waits for a command.
  bool free_running() const { return active_fault(FaultKind::FreezeState) != nullptr || estop; }

  bool loop_done() const { return finished() || run_ended; }

  // One period once the wait for the current state's command is over (loop_mutex held): with the
  // command, or without it (a deadline miss, unless e-stopped); then the next state goes out.
  void finish_period(const Eigen::VectorXd* command, PlantNodeStats& stats) {
    const char* reason = "no joint_command within the deadline";
    if (command) {
      any_command = true;
      if (active_fault(FaultKind::DropCommands)) {
        command = nullptr;
        ++stats.commands_dropped;
        reason = "fault injection: commands dropped";
      }
    }
    if (!command && !estop) {
      ++stats.deadline_misses;
      if (!safe) events.publish(msg::EventKind::kDeadlineMissed, stamp(runner.seq()), reason, -1, stats.deadline_misses);
    }
    advance(command, reason, stats);
    publish_state(stats);
    last_period_end = Clock::now();
  }

  // The middleware thread steps the plant on the answer to the current state. The loop thread
  // is woken only when it has to take over (run over, frozen state, e-stop), not every step.
  void on_lockstep_command(const msg::JointCommand& c) {
    if (loop_owner.load() == std::this_thread::get_id()) {
      // Delivered from inside our own publish (in-process delivery is synchronous in the
      // in-memory backend and in Cyclone): keep it for the drain loop instead of recursing.
      pending_command = c;
      return;
    }
    std::lock_guard<std::mutex> lock(loop_mutex);
    const LoopOwner owner(loop_owner);
    if (!loop_active) return;
    pending_command = c;
    drain_commands(*loop_stats);
    if (free_running() || loop_done()) loop_wake.notify_all();
  }

  // Applies commands one period each, iteratively: publishing a state can deliver its answer
  // synchronously, which lands in pending_command again (loop_mutex held by this thread).
  void drain_commands(PlantNodeStats& stats) {
    while (pending_command && !loop_done()) {
      const msg::JointCommand c = std::move(*pending_command);
      pending_command.reset();
      if (c.state_seq != runner.seq() || c.tau.size() != static_cast<std::size_t>(runner.dof())) {
        ++stats.commands_stale;
        continue;
      }
      handle_inputs(stats);  // requests, events and schedule items take effect at the step boundary
      if (free_running() || loop_done()) break;  // the loop thread steps without a command
      command_tau = Eigen::Map<const Eigen::VectorXd>(c.tau.data(), runner.dof());
      finish_period(&command_tau, stats);
    }
    pending_command.reset();
  }

  /// Marks the thread holding loop_mutex, so a synchronous delivery on it is recognised.
  struct LoopOwner {
    explicit LoopOwner(std::atomic<std::thread::id>& id) : id_(id) { id_.store(std::this_thread::get_id()); }
    ~LoopOwner() { id_.store(std::thread::id()); }
    std::atomic<std::thread::id>& id_;
  };

  void run_lockstep(const std::atomic<bool>& stop, PlantNodeStats& stats) {
    const auto deadline = std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(cfg.stack.lockstep_deadline_s));
    std::unique_lock<std::mutex> lock(loop_mutex);
    std::optional<LoopOwner> owner(std::in_place, loop_owner);
    loop_stats = &stats;
    loop_active = true;
    any_command = false;
    publish_state(stats);
    last_period_end = Clock::now();
    drain_commands(stats);
    while (!stop && !loop_done()) {
      handle_inputs(stats);
      if (free_running()) {
        finish_period(nullptr, stats);
        drain_commands(stats);
        continue;
      }
      // Before the first command, re-send state 0 every kStartupResend (discovery may have eaten
      // it); after it, a period without an answer within the deadline is a miss.
      const auto due = last_period_end + (any_command ? deadline : std::chrono::duration_cast<Clock::duration>(kStartupResend));
      const std::uint64_t seq = runner.seq();
      // Wakes at `due`, on stop (polled each 50 ms: the flag is not ours to notify) or when the
      // middleware thread hands over; steps made meanwhile move `due` on.
      owner.reset();
      loop_wake.wait_until(lock, std::min(due, Clock::now() + std::chrono::milliseconds(50)),
                           [&] { return loop_done() || free_running() || stop; });
      owner.emplace(loop_owner);
      if (stop || loop_done() || runner.seq() != seq || Clock::now() < due) continue;
      handle_inputs(stats);  // an e-stop that came while waiting is not a deadline miss
      if (free_running()) continue;
      if (!any_command) {
        publish_state(stats);
        last_period_end = Clock::now();
      } else {
        finish_period(nullptr, stats);
      }
      drain_commands(stats);
    }
    loop_active = false;  // no step after this, whatever arrives
    loop_stats = nullptr;
  }

  // Realtime: wall-clock period, zero-order hold on the newest command.
  void run_realtime(const std::atomic<bool>& stop, PlantNodeStats& stats) {
    const auto period = std::chrono::nanoseconds(std::llround(cfg.stack.control_period * 1e9));
    std::uint64_t last_command_seq = 0;
    bool have_command = false;
    std::uint64_t seen_misses = rt_deadline_misses.load();
    Eigen::VectorXd held = Eigen::VectorXd::Zero(runner.dof());
    stats.latency_ns.reserve(1 << 17);
    stats.period_error_ns.reserve(1 << 17);
    const auto spin = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(cfg.spin_s));
    // The default 50 µs timer slack of a normal thread would add to every wake-up.
    (void)prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
    auto next = Clock::now();
    publish_state(stats);
    while (!stop && !finished() && !run_ended) {
      next += period;
      std::this_thread::sleep_until(next - spin);
      while (Clock::now() < next) {
      }
      stats.period_error_ns.push_back(std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - next).count());
      handle_inputs(stats);
      std::optional<msg::JointCommand> cmd;
      std::int64_t arrival = 0;
      {
        std::lock_guard<std::mutex> lock(mutex);
        cmd = rt_command;
        arrival = rt_command_arrival_ns;
      }
      const bool fresh = cmd && (!have_command || cmd->seq != last_command_seq);
      if (fresh) {
        last_command_seq = cmd->seq;
        have_command = true;
        const std::int64_t published = publish_ns_ring[cmd->state_seq % publish_ns_ring.size()];
        if (published > 0 && arrival >= published) stats.latency_ns.push_back(arrival - published);
        if (cmd->tau.size() == static_cast<std::size_t>(runner.dof())) held = to_eigen(cmd->tau);
      }
      const std::uint64_t misses = rt_deadline_misses.load();
      const bool missed = misses != seen_misses;
      seen_misses = misses;
      const Eigen::VectorXd* command = nullptr;
      const char* reason = "no joint_command within the deadline";
      if (have_command && (!missed || fresh) && !(safe && !fresh)) command = &held;
      if (missed) {
        stats.deadline_misses += 1;
        if (!safe) events.publish(msg::EventKind::kDeadlineMissed, stamp(runner.seq()), reason, -1, stats.deadline_misses);
      }
      if (command && active_fault(FaultKind::DropCommands)) {
        command = nullptr;
        ++stats.commands_dropped;
        reason = "fault injection: commands dropped";
      }
      if (!have_command && !missed) {
        // Before the first command: the arm waits on its brakes, not a fault.
        runner.step_held();
        ++stats.steps;
      } else {
        advance(command, reason, stats);
      }
      publish_state(stats);
    }
  }
};

PlantNode::PlantNode(PlantNodeConfig config, transport::Participant& participant)
    : impl_(std::make_unique<Impl>(std::move(config), participant)) {}

PlantNode::~PlantNode() = default;

int PlantNode::run(const std::atomic<bool>& stop) {
  Impl& s = *impl_;
  s.log->info("{} arm, {} joints, {} mode, period {} ms, vendor {}", s.cfg.robot.name, s.runner.dof(),
              s.lockstep() ? "lockstep" : "realtime", s.cfg.stack.control_period * 1e3,
              transport::to_string(s.participant.vendor()));
  if (!s.wait_for_start(stop, stats_)) return 0;
  s.log->info("starting at t = 0 (run end: {})",
              s.end_seq ? std::to_string(static_cast<double>(*s.end_seq) * s.cfg.stack.control_period) + " s" : "none");
  if (s.lockstep()) {
    s.run_lockstep(stop, stats_);
  } else {
    s.run_realtime(stop, stats_);
  }
  // Without a supervisor the plant ends the run itself; with one, it waits for its run_end.
  if (s.finished() && !s.cfg.wait_for_supervisor) {
    s.events.publish(msg::EventKind::kRunEnd, s.stamp(s.runner.seq()), "duration reached");
    if (!s.events.flush(std::chrono::seconds(2))) s.log->warn("run_end not acknowledged by every reader within 2 s");
  }
  const auto end_wait = Clock::now() + std::chrono::seconds(30);
  while (s.cfg.wait_for_supervisor && !s.run_ended && !stop && Clock::now() < end_wait) {
    s.event_sub->wait_for_data(std::chrono::milliseconds(50));
    s.handle_inputs(stats_);
  }
  // Samples still unacknowledged (a recorder a few steps behind) die with the writer: flush
  // the per-step topics before going (bounded: a reader that left never acknowledges).
  if (!s.state_pub->wait_for_acknowledgments(std::chrono::seconds(1)) ||
      !s.truth_pub->wait_for_acknowledgments(std::chrono::seconds(1)) ||
      (s.ros2_pub && !s.ros2_pub->wait_for_acknowledgments(std::chrono::seconds(1)))) {
    s.log->warn("joint_state/plant_truth/rt/joint_states not acknowledged by every reader within 1 s");
  }
  s.log->info("stopped at step {}: {} commands applied, {} deadline misses, {} safe-mode entries, {} dropped, {} stale",
              s.runner.seq(), stats_.commands_applied, stats_.deadline_misses, stats_.safe_mode_entries,
              stats_.commands_dropped, stats_.commands_stale);
  return 0;
}

}  // namespace adaptarm::nodes
