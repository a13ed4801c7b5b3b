#include "arm_core.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <type_traits>

#include "adaptarm/stack/flush.hpp"


namespace adaptarm::nodes {
namespace {

using Clock = std::chrono::steady_clock;
using transport::topics::kDisturbance;
using transport::topics::kJointState;
using transport::topics::kPlantTruth;

// run_end is a controller's one cue to stop, and an event on a volatile topic reaches only the
// readers matched, in both directions, when it is written. Over a lossy link a reader's match can
// complete late (a lost discovery sample waits for its repair): a run without an event before its
// end then ends unseen, and the controller waits forever (seen once in netns_two_hosts at 5 %
// loss). So the arm node repeats its run_end until the controller is seen to leave (it withdraws
// its joint_command writer at run_end), within a bound; readers act on the first and ignore
// repeats.
constexpr auto kRunEndRepeatPeriod = std::chrono::milliseconds(200);
constexpr auto kRunEndRepeatBound = std::chrono::seconds(3);

// configure() first: the arm's dof, limits and first state are valid after it.
ArmInterface& configured(const std::unique_ptr<ArmInterface>& arm) {
  if (!arm) throw std::invalid_argument("arm node: no arm given");
  arm->configure();
  return *arm;
}

// The parameters, checked before the safe mode and the grace window are made from them.
const config::ArmParameters& validated(const config::ArmParameters& parameters) {
  config::validate(parameters);
  return parameters;
}

// Clamped to the arm's effort limits: what write_torque() may be given.
void clamp_to(const ArmLimits& limits, Eigen::VectorXd& tau) {
  if (limits.effort.size() == tau.size()) tau = tau.cwiseMax(-limits.effort).cwiseMin(limits.effort);
}

}  // namespace

ArmCore::ArmCore(ArmNodeConfig c, std::unique_ptr<ArmInterface> arm, transport::Participant& p)
    : cfg_(std::move(c)),
      participant_(p),
      arm_(std::move(arm)),
      log_(spdlog::default_logger()->clone(cfg_.name)),
      channels_(p, cfg_.name, cfg_.stack, NodeChannels::EventInput::kRead),
      safe_(validated(cfg_.parameters).safe_mode, cfg_.parameters.damping),
      grace_(cfg_.parameters.deadline_grace, cfg_.stack.control_period),
      faults_(configured(arm_).dof(), cfg_.stack.control_period),
      registry_(cfg_.name, arm_->dof()) {
  // The live half of the table: each entry reads and sets cfg_.parameters, which then goes to
  // the safe mode and the grace window.
  config::visit_arm_parameters([this](const common::ParameterSpec& spec, auto member) {
    config::ArmParameters& parameters = cfg_.parameters;
    if constexpr (std::is_same_v<decltype(member), SafeMode config::ArmParameters::*>) {
      registry_.add_flag(
          spec.name, [&parameters, member] { return parameters.*member == SafeMode::Damping; },
          [this, &parameters, member](bool damping) {
            parameters.*member = damping ? SafeMode::Damping : SafeMode::Hold;
            apply_parameters();
          });
    } else {
      registry_.add_number(
          spec.name, spec.constraint, spec.units, [&parameters, member] { return parameters.*member; },
          [this, &parameters, member](double value) {
            parameters.*member = value;
            apply_parameters();
          });
    }
  });
  const auto& st = cfg_.stack;
  state_pub_ = p.create_publisher<msg::JointState>(stack::recorded_qos(kJointState, st));
  truth_pub_ = p.create_publisher<msg::PlantTruth>(stack::recorded_qos(kPlantTruth, st));
  disturbance_sub_ = p.create_subscriber<msg::Disturbance>(stack::stack_qos(kDisturbance, st));
  if (cfg_.ros2_joint_states) ros2_pub_ = std::make_unique<Ros2JointStatePublisher>(p, arm_->joint_names(), st);
  tau_.setZero(arm_->dof());
  if (cfg_.duration) end_seq_ = seq_of(*cfg_.duration);
  transport::reserve_to_bounds(state_msg_);
  transport::reserve_to_bounds(truth_msg_);
  if (cfg_.scenario) {
    const config::ScenarioConfig sc = config::bind_scenario(*cfg_.scenario, arm_->dof());
    SimulatedArm* sim = arm_->simulation();
    if (!sim && !(sc.disturbances.empty() && sc.payloads.empty() && sc.faults.empty())) {
      throw std::invalid_argument("scenario '" + sc.name + "': " + std::to_string(sc.disturbances.size()) +
                                  " disturbances, " + std::to_string(sc.payloads.size()) + " payload changes and " +
                                  std::to_string(sc.faults.size()) + " faults scheduled for " + arm_->describe() +
                                  ", which is not a simulated arm: they need one");
    }
    for (const auto& d : sc.disturbances) sim->add_disturbance(d);
    for (const auto& e : sc.payloads) sim->add_payload_event(e);
    for (const auto& f : sc.faults) faults_.add(stack::ScheduledFault{f.kind, f.at, f.at + f.duration, f.delay_s});
    if (!cfg_.duration) end_seq_ = seq_of(sc.duration);
  }
  channels_.params().announce(registry_.values());
}

std::uint64_t ArmCore::seq_of(double t) const {
  return static_cast<std::uint64_t>(std::llround(t / cfg_.stack.control_period));
}

// --- inputs at a step boundary ------------------------------------------------------------------

void ArmCore::handle_inputs() {
  for (const msg::Disturbance& d : disturbance_sub_->take_all()) apply_schedule_item(d);
  channels_.take_events(*log_, [this](const msg::Event& e) { handle_run_start(e); });
  channels_.params().apply_requests(registry_, arm_->seq(), *log_);
}

void ArmCore::apply_schedule_item(const msg::Disturbance& d) {
  ++schedule_received_;
  SimulatedArm* sim = arm_->simulation();
  if (!sim) {
    // Decided by the arm's kind before the run starts, not by what a method throws mid-run.
    const std::string why = arm_->describe() + " is not a simulated arm: scheduled disturbances, payload changes and "
                                               "faults need one";
    log_->error("refused schedule item '{}': {}", d.id, why);
    channels_.events().publish(msg::EventKind::kError, stamp(arm_->seq()), "schedule item '" + d.id + "' refused: " + why);
    return;
  }
  try {
    const stack::ScheduleItem item = stack::decode_schedule_item(d, arm_->dof());
    std::visit(
        [this, sim](const auto& x) {
          using T = std::decay_t<decltype(x)>;
          if constexpr (std::is_same_v<T, plant::DisturbanceProfile>) {
            sim->add_disturbance(x);
          } else if constexpr (std::is_same_v<T, config::PayloadEvent>) {
            sim->add_payload_event(x);
          } else if constexpr (std::is_same_v<T, stack::ScheduledFault>) {
            faults_.add(x);
          } else {
            sim->remove_disturbance(x.id);
          }
        },
        item);
    log_->debug("schedule item '{}' accepted", d.id);
  } catch (const std::exception& e) {
    log_->error("refused disturbance '{}': {}", d.id, e.what());
    channels_.events().publish(msg::EventKind::kError, stamp(arm_->seq()), "disturbance '" + d.id + "' refused: " + e.what());
  }
}

void ArmCore::handle_run_start(const msg::Event& e) {
  // The supervisor repeats it until the run is under way.
  if (e.kind != msg::EventKind::kRunStart || run_started_) return;
  run_started_ = true;
  if (e.value > 0) end_seq_ = seq_of(e.value);
  schedule_expected_ = e.limit > 0 ? static_cast<std::size_t>(e.limit) : 0;
  log_->info("run '{}' started by {}: {} s, {} scheduled items", e.detail, e.source, e.value, schedule_expected_);
}

void ArmCore::apply_parameters() {
  const config::ArmParameters& p = cfg_.parameters;
  safe_.set_behaviour(p.safe_mode);
  safe_.set_damping(p.damping);
  grace_.set_grace(p.deadline_grace);
}

StartWaitOn start_wait_on(const StartMatches& m) {
  if (m.state_readers < m.wanted_state_readers) return StartWaitOn::kStateReaders;
  if (m.command_writers < 1) return StartWaitOn::kCommandWriter;
  if (m.truth_readers < m.wanted_truth_readers) return StartWaitOn::kTruthReaders;
  return StartWaitOn::kTick;
}

void ArmCore::wait_for_start_progress() const {
  constexpr auto kStartPoll = std::chrono::milliseconds(20);
  constexpr auto kStartTick = std::chrono::milliseconds(1);
  const StartMatches m{state_pub_->matched_count(), cfg_.wait_for_readers, command_sub->matched_count(),
                       truth_pub_->matched_count(), cfg_.wait_for_truth_readers};
  switch (start_wait_on(m)) {
    case StartWaitOn::kStateReaders:
      state_pub_->wait_for_matched(cfg_.wait_for_readers, kStartPoll);
      break;
    case StartWaitOn::kCommandWriter:
      command_sub->wait_for_matched(1, kStartPoll);
      break;
    case StartWaitOn::kTruthReaders:
      truth_pub_->wait_for_matched(cfg_.wait_for_truth_readers, kStartPoll);
      break;
    case StartWaitOn::kTick:
      std::this_thread::sleep_for(kStartTick);
      break;
  }
}

ArmCore::Start ArmCore::wait_for_start(const std::atomic<bool>& stop) {
  StartWait wait(cfg_.stack, *log_);
  while (!stop) {
    handle_inputs();
    const bool readers = state_pub_->matched_count() >= cfg_.wait_for_readers &&
                         truth_pub_->matched_count() >= cfg_.wait_for_truth_readers &&
                         (!ros2_pub_ || ros2_pub_->matched_count() >= cfg_.wait_for_ros2_readers) &&
                         command_sub->matched_count() >= 1;
    const bool supervisor = !cfg_.wait_for_supervisor || (run_started_ && schedule_received_ >= schedule_expected_);
    if (readers && supervisor) return Start::kReady;
    auto missing = [&] {
      std::string what;
      auto lacks = [&](std::string_view topic, int matched, int wanted) {
        if (matched < wanted) what += (what.empty() ? "" : "; ") + stack::readers_missing(topic, matched, wanted, cfg_.stack);
      };
      lacks(transport::topics::kJointState, state_pub_->matched_count(), cfg_.wait_for_readers);
      lacks(transport::topics::kPlantTruth, truth_pub_->matched_count(), cfg_.wait_for_truth_readers);
      if (ros2_pub_) lacks("rt/joint_states", ros2_pub_->matched_count(), cfg_.wait_for_ros2_readers);
      if (command_sub->matched_count() < 1) what += std::string(what.empty() ? "" : "; ") + "no joint_command writer (controller)";
      if (!supervisor) what += std::string(what.empty() ? "" : "; ") + "no run_start and schedule yet (supervisor)";
      return what;
    };
    // Only unmatched peers are worth a new participant: run_start waits on the supervisor's own.
    if (const std::optional<int> rc = wait.check(missing, !readers)) {
      return *rc == stack::kRecreateParticipant ? Start::kRediscover : Start::kTimedOut;
    }
    wait_for_start_progress();
  }
  return Start::kStopped;
}

// --- one period ---------------------------------------------------------------------------------

void ArmCore::set_safe(bool on, std::string_view why, ArmNodeStats& stats) {
  if (!safe_.engage(on)) return;
  if (on) {
    ++stats.safe_mode_entries;
    log_->warn("safe mode ({}) at t = {:.3f} s: {}", to_string(safe_.behaviour()), arm_->time_s(), why);
    channels_.events().publish(msg::EventKind::kSafeModeEnter, stamp(arm_->seq()), std::string(why), -1,
                    static_cast<double>(stats.safe_mode_entries));
  } else {
    log_->info("safe mode left at t = {:.3f} s: {}", arm_->time_s(), why);
    channels_.events().publish(msg::EventKind::kSafeModeExit, stamp(arm_->seq()), std::string(why));
  }
}

void ArmCore::advance(PeriodCommand c, ArmNodeStats& stats) {
  const double t = arm_->time_s();
  const char* reason = c.reason;
  if (c.tau && faults_.active(stack::FaultKind::DropCommands, t)) {
    c.tau = nullptr;
    c.held = false;
    c.deadline_missed = true;  // a dropped command is one that never came
    ++stats.commands_dropped;
    reason = "fault injection: commands dropped";
  }
  if (c.deadline_missed && !channels_.estop()) {
    ++stats.deadline_misses;
    // Once per run of misses (value: the misses so far): under a loaded host commands come late
    // for seconds, and one event per period would flood the event queue.
    if (!safe_.active() && !miss_announced_) {
      channels_.events().publish(msg::EventKind::kDeadlineMissed, stamp(arm_->seq()), c.held ? "holding the last joint_command" : reason,
                      -1, static_cast<double>(stats.deadline_misses));
      miss_announced_ = true;
    }
  } else if (c.tau && !c.held) {
    miss_announced_ = false;
  }
  if (channels_.estop()) {
    set_safe(true, "e-stop", stats);
  } else if (c.tau) {
    set_safe(false, "commands resumed", stats);
  } else if (held_streak_ > 0) {
    set_safe(true, std::string(reason) + " (" + std::to_string(held_streak_) + " periods held)", stats);
  } else {
    set_safe(true, reason, stats);
  }
  if (!safe_.active() && !c.held && held_streak_ > 0) {
    // The controller came back within the grace window: the arm never braked.
    channels_.events().publish(msg::EventKind::kInfo, stamp(arm_->seq()),
                    "commands resumed after " + std::to_string(held_streak_) + " periods held (deadline_grace)", -1,
                    static_cast<double>(held_streak_), static_cast<double>(stats.held_periods));
  }
  held_streak_ = c.held && !safe_.active() ? held_streak_ + 1 : 0;
  if (!safe_.active()) {
    tau_ = faults_.delayed(*c.tau, t);
    clamp_to(arm_->limits(), tau_);
    arm_->write_torque(tau_);
    ++stats.commands_applied;
    if (c.held) ++stats.held_periods;
  } else {
    safe_.step(*arm_);
  }
  ++stats.steps;
  publish_state();
}

PeriodCommand ArmCore::realtime_command(const Eigen::VectorXd* last, bool fresh, bool missed) {
  PeriodCommand c;
  c.deadline_missed = missed;
  switch (grace_.next(fresh, missed, safe_.active())) {
    case GraceWindow::Action::kApply:
      c.tau = last;
      break;
    case GraceWindow::Action::kHold:
      c.tau = last;  // (a miss before any command can only brake: nothing to hold)
      c.held = last != nullptr;
      break;
    case GraceWindow::Action::kBrake:
      if (grace_.grace_periods() > 0) c.reason = "no joint_command within the deadline and deadline_grace";
      break;
  }
  return c;
}

void ArmCore::idle_period(ArmNodeStats& stats) {
  arm_->brake();
  ++stats.steps;
  publish_state();
}

void ArmCore::publish_state() {
  const std::uint64_t seq = arm_->seq();
  if (state_frozen()) return;  // the state stream stops for the fault window
  state_msg_.stamp_ns = stamp(seq);
  state_msg_.seq = seq;
  assign(state_msg_.q, arm_->q());
  assign(state_msg_.qd, arm_->qd());
  assign(state_msg_.tau, arm_->applied_torque());
  publish_ns_ring_[seq % publish_ns_ring_.size()] = static_cast<std::int64_t>(stack::monotonic_ns());
  if (auto s = state_pub_->publish(state_msg_); !s) log_->error("joint_state not sent: {}", s.message());
  if (ros2_pub_) {
    if (auto s = ros2_pub_->publish(state_msg_.stamp_ns, arm_->q(), arm_->qd(), arm_->applied_torque()); !s) {
      log_->error("rt/joint_states not sent: {}", s.message());
    }
  }
  // The truth costs M, C, G evaluations (finite differences for a URDF arm): only for a reader.
  const SimulatedArm* sim = arm_->simulation();
  if (!sim || truth_pub_->matched_count() == 0) return;
  sim->read_truth(truth_);
  truth_msg_.stamp_ns = state_msg_.stamp_ns;
  truth_msg_.seq = seq;
  truth_msg_.m_norm = truth_.mass_norm;
  truth_msg_.c_norm = truth_.coriolis_norm;
  truth_msg_.g_norm = truth_.gravity_norm;
  truth_msg_.energy = truth_.energy;
  assign(truth_msg_.disturbance, truth_.disturbance);
  assign(truth_msg_.friction, truth_.friction);
  sim->read_payloads(truth_msg_.payload);
  truth_msg_.safe_mode = safe_.active();
  (void)truth_pub_->publish(truth_msg_);
}

void ArmCore::resend_state() {
  if (state_frozen()) return;
  if (auto s = state_pub_->publish(state_msg_); !s) log_->error("joint_state not re-sent: {}", s.message());
}

bool ArmCore::wait_for_state_readers(std::chrono::milliseconds bound) {
  return stack::wait_for_writers(bound, state_pub_.get(), truth_pub_.get());
}

void ArmCore::abandon(std::string_view why) {
  if (abandoned_) return;
  abandoned_ = true;
  log_->error("run abandoned at step {}: {}", arm_->seq(), why);
  channels_.events().publish(msg::EventKind::kError, stamp(arm_->seq()), "run abandoned: " + std::string(why));
}

void ArmCore::end_run(const std::atomic<bool>& stop) {
  const auto until = Clock::now() + kRunEndRepeatBound;
  int sent = 0;
  for (;;) {
    channels_.events().publish(msg::EventKind::kRunEnd, stamp(arm_->seq()), "duration reached");
    ++sent;
    const auto next = std::min(Clock::now() + kRunEndRepeatPeriod, until);
    while (command_sub->matched_count() > 0 && !stop && Clock::now() < next) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));  // the run is over: polling is fine
    }
    if (command_sub->matched_count() == 0 || stop || Clock::now() >= until) break;
  }
  if (!channels_.events().flush(std::chrono::seconds(2))) log_->warn("run_end not acknowledged by every reader within 2 s");
  if (command_sub->matched_count() > 0) {
    log_->warn("run_end sent {} times; {} joint_command writer(s) still matched after {} s", sent,
               command_sub->matched_count(), std::chrono::duration<double>(kRunEndRepeatBound).count());
  } else if (sent > 1) {
    log_->info("run_end sent {} times before the last joint_command writer left", sent);
  }
}

void ArmCore::finish(const std::atomic<bool>& stop, const ArmNodeStats& stats) {
  // Without a supervisor the arm node ends the run itself; with one, it waits for its run_end.
  if (finished() && !cfg_.wait_for_supervisor) end_run(stop);
  const auto end_wait = Clock::now() + std::chrono::seconds(30);
  while (cfg_.wait_for_supervisor && !channels_.run_ended() && !abandoned_ && !stop && Clock::now() < end_wait) {
    channels_.wait_for_events(std::chrono::milliseconds(50));
    handle_inputs();
  }
  // Samples still unacknowledged (a recorder a few steps behind) die with the writer: flush
  // the per-step topics before going (bounded: a reader that left never acknowledges).
  if (!stack::flush_writers(stop, state_pub_.get(), truth_pub_.get(), ros2_pub_.get())) {
    log_->warn("joint_state/plant_truth/rt/joint_states not acknowledged by every reader within {} s",
               (stop ? stack::kStopFlush : stack::kEndOfRunFlush).count() / 1000.0);
  }
  log_->info(
      "stopped at step {}: {} commands applied, {} deadline misses, {} held, {} safe-mode entries, {} dropped, {} stale, "
      "{} periods skipped after overruns, {} events dropped, {} not taken by the middleware",
      arm_->seq(), stats.commands_applied, stats.deadline_misses, stats.held_periods, stats.safe_mode_entries,
      stats.commands_dropped, stats.commands_stale, stats.periods_skipped, channels_.events().dropped_count(),
      channels_.events().failed_count());
}

}  // namespace adaptarm::nodes
