#include "adaptarm/nodes/controller_node.hpp"

#include <spdlog/spdlog.h>

#include <sched.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <stdexcept>

#include "adaptarm/sim/controller_runner.hpp"
#include "adaptarm/stack/flush.hpp"
#include "adaptarm/transport/queued_subscriber.hpp"

namespace adaptarm::nodes {
namespace {

using transport::topics::kControllerStatus;
using transport::topics::kJointCommand;
using transport::topics::kJointState;

// States the middleware can deposit before the loop thread takes them (the plant waits for each
// answer, so one is normal; its re-sends add a few).
constexpr std::size_t kStateQueue = 16;
// Without states the loop thread still wakes this often: run_end, stop, parameter requests.
constexpr auto kIdleWake = std::chrono::milliseconds(20);
// Lockstep: a plant that sent no new state this long after our answer may have lost it, so the
// answer goes again, at doubling intervals up to kResendCap. The plant re-sends its unanswered
// state too (ResendTimer, capped at 50 ms); this is the other side's half of the repair, slower
// so that a healthy loop never sees it: neither side's silence depends on the other's timer.
constexpr auto kResendFirst = std::chrono::milliseconds(50);
constexpr auto kResendCap = std::chrono::milliseconds(800);

std::string describe_invalid(const msg::JointState& s, int dof) {
  if (s.q.size() != static_cast<std::size_t>(dof) || s.qd.size() != static_cast<std::size_t>(dof)) {
    return "joint_state " + std::to_string(s.seq) + ": expected " + std::to_string(dof) + " joints, got q " +
           std::to_string(s.q.size()) + ", qd " + std::to_string(s.qd.size());
  }
  for (std::size_t i = 0; i < s.q.size(); ++i) {
    if (!std::isfinite(s.q[i])) return "joint_state " + std::to_string(s.seq) + ": q[" + std::to_string(i) + "] = " + std::to_string(s.q[i]);
    if (!std::isfinite(s.qd[i])) return "joint_state " + std::to_string(s.seq) + ": qd[" + std::to_string(i) + "] = " + std::to_string(s.qd[i]);
  }
  return "";
}

}  // namespace

struct ControllerNode::Impl {
  ControllerNodeConfig cfg;
  transport::Participant& participant;
  sim::ControllerRunner runner;
  std::shared_ptr<spdlog::logger> log;
  ControllerNodeStats stats;

  std::unique_ptr<transport::Publisher<msg::JointCommand>> command_pub;
  std::unique_ptr<transport::Publisher<msg::ControllerStatus>> status_pub;
  NodeChannels channels;  // events out and in (run_end, e-stop latch), parameter requests
  std::unique_ptr<transport::QueuedSubscriber<msg::JointState>> state_sub;
  std::atomic<std::uint64_t> deadline_misses{0};  // bumped by the deadline watchdog's thread
  std::uint64_t states_seen = 0;

  bool have_last = false;
  std::uint64_t last_state_seq = 0;
  std::uint64_t command_seq = 0;
  std::uint64_t invalid_streak = 0;
  bool readers_matched = false;
  std::chrono::steady_clock::time_point answered_at;  // the last answer went out (lockstep re-send)
  std::chrono::steady_clock::duration resend_wait = kResendFirst;
  std::int64_t last_state_ns = 0;  // steady ns when the newest state answered was deposited
  std::deque<msg::ParamRequest> pending;  // accepted by validation, applied at the next step
  Eigen::VectorXd q, qd, tau;
  msg::JointCommand command;
  msg::ControllerStatus status;

  Impl(ControllerNodeConfig c, transport::Participant& p)
      : cfg(std::move(c)),
        participant(p),
        runner(cfg.robot, cfg.controller, cfg.trajectory, cfg.stack.control_period),
        log(spdlog::default_logger()->clone(cfg.name)),
        channels(p, cfg.name, cfg.stack, NodeChannels::EventInput::kRead) {
    const auto& st = cfg.stack;
    command_pub = p.create_publisher<msg::JointCommand>(stack::recorded_qos(kJointCommand, st));
    status_pub = p.create_publisher<msg::ControllerStatus>(stack::recorded_qos(kControllerStatus, st));
    transport::ReaderStatusCallbacks state_callbacks;
    state_callbacks.on_deadline_missed = [this](std::uint64_t) { deadline_misses.fetch_add(1); };
    // The middleware thread only deposits the state; run()'s loop thread answers it (SPEC §11).
    state_sub = transport::make_queued_subscriber<msg::JointState>(p, stack::loop_reader_qos(kJointState, st), kStateQueue,
                                                                  std::move(state_callbacks));
    if (st.mode == transport::ClockMode::kLockstep) state_sub->set_spin_limit(kLockstepPollLimit);
    q.setZero(runner.dof());
    qd.setZero(runner.dof());
    tau.setZero(runner.dof());
    transport::reserve_to_bounds(command);
    transport::reserve_to_bounds(status);
    status.controller = cfg.controller.type;
    channels.params().announce(runner.controller().parameters().values());
  }

  // Writer-side matched counts: only the writer knows when its samples will be delivered
  // (across vendors a reader can report a match the writer has not made yet).
  bool readers_ready() {
    if (!readers_matched) {
      readers_matched = command_pub->matched_count() >= cfg.wait_for_command_readers &&
                        status_pub->matched_count() >= cfg.wait_for_status_readers;
    }
    return readers_matched;
  }

  void handle_inputs() {
    channels.take_events(*log);  // an e-stop stops the commands until it is cleared
    for (msg::ParamRequest& r : channels.params().take_requests()) {
      // Refuse at once what can never apply; the rest waits for the next step boundary.
      const common::ParameterResult check = runner.controller().parameters().check(r.name, r.values);
      if (!check) {
        ++stats.params_refused;
        log->warn("parameter request {} refused: {}", r.request_id, check.reason);
        channels.params().answer(r.request_id, r.name, check, 0, runner.controller().parameters().values());
      } else {
        pending.push_back(std::move(r));
      }
    }
  }

  void apply_pending(std::uint64_t seq) {
    while (!pending.empty()) {
      const msg::ParamRequest r = std::move(pending.front());
      pending.pop_front();
      const common::ParameterResult result = runner.controller().parameters().set(r.name, r.values);
      if (result) {
        ++stats.params_accepted;
        log->info("parameter {} = {} applied from step {}", r.name, common::format_values(r.values), seq);
        channels.events().publish(msg::EventKind::kParamChanged, channels.stamp(seq),
                                  r.name + " = " + common::format_values(r.values));
      } else {
        ++stats.params_refused;
        log->warn("parameter request {} refused: {}", r.request_id, result.reason);
      }
      channels.params().answer(r.request_id, r.name, result, result ? seq : 0, runner.controller().parameters().values());
    }
  }

  void process(const msg::JointState& s) {
    if (channels.estop()) return;
    if (have_last && s.seq == last_state_seq) {
      (void)command_pub->publish(command);  // the plant re-sent a state: re-send its answer
      ++stats.resent;
      answered(true);
      return;
    }
    // Lockstep: the plant re-sends an unanswered state, so a late copy of one already answered
    // can arrive after its successor. Stepping the controller on it again would break the
    // one-step-per-seq equality with `sim`.
    if (have_last && s.seq < last_state_seq && cfg.stack.mode == transport::ClockMode::kLockstep) {
      ++stats.stale_states;
      return;
    }
    const std::string invalid = describe_invalid(s, runner.dof());
    if (!invalid.empty()) {
      ++stats.invalid_states;
      if (invalid_streak++ == 0) {
        log->error("no command: {}", invalid);
        channels.events().publish(msg::EventKind::kInvalidState, s.stamp_ns, invalid);
      }
      return;
    }
    apply_pending(s.seq);
    assign(q, s.q);
    assign(qd, s.qd);
    const controller::StepStatus st = runner.step(s.seq, q, qd, tau);
    if (st != controller::StepStatus::Ok) {
      ++stats.invalid_states;
      if (invalid_streak++ == 0) {
        const std::string why = "joint_state " + std::to_string(s.seq) + ": controller refused: " +
                                std::string(controller::to_string(st));
        log->error("no command: {}", why);
        channels.events().publish(msg::EventKind::kInvalidState, s.stamp_ns, why);
      }
      return;
    }
    invalid_streak = 0;
    command.stamp_ns = s.stamp_ns;
    command.seq = ++command_seq;
    command.state_seq = s.seq;
    assign(command.tau, tau);
    if (auto r = command_pub->publish(command); !r) {
      log->error("joint_command not sent: {}", r.message());
      return;
    }
    have_last = true;
    last_state_seq = s.seq;
    ++stats.commands;
    answered(true);
    publish_status(s);
  }

  bool lockstep() const { return cfg.stack.mode == transport::ClockMode::kLockstep; }

  // Realtime with spin_s: sleeps until spin_s before the next state is due, then polls for it
  // until spin_s after (SCHED_FIFO: the yield lets only threads of our priority in). False when
  // it did not wait (no state answered yet, spin_s = 0, or the state is later than the poll): the
  // caller sleeps on the queue.
  bool poll_for_next_state() {
    if (lockstep() || cfg.spin_s <= 0 || last_state_ns == 0) return false;
    const std::int64_t spin_ns = std::llround(cfg.spin_s * 1e9);
    const std::int64_t due = last_state_ns + std::llround(cfg.stack.control_period * 1e9);
    const std::int64_t now = transport::steady_ns();
    if (now > due + spin_ns) return false;
    if (now < due - spin_ns && state_sub->wait_for_data(std::chrono::nanoseconds(due - spin_ns - now))) return true;
    while (!state_sub->front() && transport::steady_ns() < due + spin_ns) sched_yield();
    return true;
  }
  // The answer to last_state_seq went out now; `fresh`: prompted by a state (the wait restarts).
  void answered(bool fresh) {
    answered_at = std::chrono::steady_clock::now();
    resend_wait = fresh ? kResendFirst : std::min<std::chrono::steady_clock::duration>(2 * resend_wait, kResendCap);
  }
  // Lockstep, no new state since the answer for resend_wait: the answer again.
  std::chrono::steady_clock::time_point resend_due() const { return answered_at + resend_wait; }
  void resend_if_silent(std::chrono::steady_clock::time_point now) {
    if (!lockstep() || !have_last || channels.estop() || channels.run_ended() || now < resend_due()) return;
    (void)command_pub->publish(command);
    ++stats.resent_on_silence;
    answered(false);
  }

  void publish_status(const msg::JointState& s) {
    if (status_pub->matched_count() == 0) return;  // telemetry nobody listens to is not built
    const auto& tel = runner.controller().telemetry();
    status.stamp_ns = s.stamp_ns;
    status.seq = command.seq;
    status.state_seq = s.seq;
    assign(status.q_desired, runner.reference().q);
    assign(status.qd_desired, runner.reference().qd);
    assign(status.error, tel.e);
    assign(status.s, tel.s);
    assign(status.robust, tel.robust);
    status.weight_norms.assign(tel.weight_norms.begin(),
                               tel.weight_norms.begin() + static_cast<std::ptrdiff_t>(std::min(tel.weight_norms.size(), msg::kMaxJoints)));
    status.lyapunov = tel.lyapunov;
    // NaN means "this method has no such estimate"; the wire carries it as is.
    status.m_hat_norm = tel.model_norms.mass;
    status.c_hat_norm = tel.model_norms.coriolis;
    status.g_hat_norm = tel.model_norms.gravity;
    status.f_hat_norm = tel.model_norms.friction;
    status.compute_ns = static_cast<std::uint64_t>(std::max<std::int64_t>(tel.compute_time_ns, 0));
    status.adaptation_frozen = runner.controller().adaptation_frozen();
    (void)status_pub->publish(status);
  }
};

ControllerNode::ControllerNode(ControllerNodeConfig config, transport::Participant& participant)
    : impl_(std::make_unique<Impl>(std::move(config), participant)) {}

ControllerNode::~ControllerNode() = default;

const ControllerNodeStats& ControllerNode::stats() const { return impl_->stats; }

int ControllerNode::run(const std::atomic<bool>& stop) {
  Impl& s = *impl_;
  if (!s.command_pub) throw std::logic_error("ControllerNode::run: this node's run has ended (a node runs once)");
  s.log->info("{} on {} joints, {} mode, period {} ms, vendor {}", s.cfg.controller.type, s.runner.dof(),
              s.cfg.stack.mode == transport::ClockMode::kLockstep ? "lockstep" : "realtime",
              s.cfg.stack.control_period * 1e3, transport::to_string(s.participant.vendor()));
  std::uint64_t reported_misses = 0, last_seen = 0;
  bool silent = false;
  // Silences logged at most once per kSilenceLogPeriod; those in between are summarised.
  constexpr auto kSilenceLogPeriod = std::chrono::seconds(5);
  std::uint64_t silences = 0, silences_unlogged = 0;
  auto silence_logged = std::chrono::steady_clock::time_point{};
  StartWait start_wait(s.cfg.stack, *s.log);  // until the readers matched
  for (;;) {
    // The node's loop thread: sleeps on the state queue, answers each state in arrival order.
    std::chrono::steady_clock::duration wake = kIdleWake;
    if (s.lockstep() && s.have_last) {
      wake = std::clamp(s.resend_due() - std::chrono::steady_clock::now(), std::chrono::steady_clock::duration::zero(), wake);
    }
    if (!s.poll_for_next_state()) s.state_sub->wait_for_data(wake);
    s.handle_inputs();
    // What arrived before a stop is answered first: the last state before it gets its command.
    while (transport::Queued<msg::JointState>* queued = s.state_sub->front()) {
      if (s.readers_ready() && !s.channels.run_ended()) {  // until the readers matched, the plant re-sends
        s.process(queued->sample);
        s.last_state_ns = queued->received_ns;
        ++s.states_seen;
      }
      s.state_sub->pop();
    }
    if (stop || s.channels.run_ended()) break;
    s.resend_if_silent(std::chrono::steady_clock::now());
    if (!s.readers_ready()) {
      auto missing = [&] {
        return stack::readers_missing(kJointCommand, s.command_pub->matched_count(), s.cfg.wait_for_command_readers,
                                      s.cfg.stack) +
               "; " +
               stack::readers_missing(kControllerStatus, s.status_pub->matched_count(), s.cfg.wait_for_status_readers,
                                      s.cfg.stack);
      };
      if (const std::optional<int> rc = start_wait.check(missing)) return *rc;
    }
    const std::uint64_t seen = s.states_seen;
    if (seen != last_seen) silent = false;
    last_seen = seen;
    // A silent plant is the plant's problem (its own deadline puts it in safe mode); here it
    // only means no state to answer, so nothing is sent. A realtime run's jitter makes short
    // silences common: the first is logged, later ones at most once per kSilenceLogPeriod.
    const std::uint64_t misses = s.deadline_misses.load();
    if (misses != reported_misses) {
      if (s.have_last && !silent) {
        ++silences;
        ++silences_unlogged;
      }
      silent = true;
      s.stats.deadline_misses = misses;
      reported_misses = misses;
    }
    const auto now = std::chrono::steady_clock::now();
    if (silences_unlogged > 0 && now - silence_logged >= kSilenceLogPeriod) {
      if (silences == silences_unlogged) {
        s.log->warn("joint_state deadline missed: plant silent, nothing to answer ({} joint_state writers matched)",
                    s.state_sub->matched_count());
      } else {
        s.log->warn("joint_state deadline missed {} more times in the last {} s: plant silent, nothing to answer ({} "
                    "joint_state writers matched)",
                    silences_unlogged, std::chrono::duration_cast<std::chrono::seconds>(kSilenceLogPeriod).count(),
                    s.state_sub->matched_count());
      }
      silences_unlogged = 0;
      silence_logged = now;
    }
  }
  // As the plant: what a recorder has not acknowledged yet would die with the writers.
  if (!stack::flush_writers(stop, s.command_pub.get(), s.status_pub.get())) {
    s.log->warn("joint_command/controller_status not acknowledged by every reader within {} s",
                (stop ? stack::kStopFlush : stack::kEndOfRunFlush).count() / 1000.0);
  }
  // The arm node repeats its run_end until it sees the controller leave: withdrawing the
  // command writer is that sign, for a controller in the plant's process as for one elsewhere.
  if (s.channels.run_ended()) s.command_pub.reset();
  s.log->info("stopped: {} commands, {} invalid states, {} re-sent ({} on silence), {} stale states, {} params accepted, "
              "{} refused, {} plant silences ({} joint_state deadline misses)",
              s.stats.commands, s.stats.invalid_states, s.stats.resent, s.stats.resent_on_silence, s.stats.stale_states,
              s.stats.params_accepted, s.stats.params_refused, silences, s.stats.deadline_misses);
  return 0;
}

}  // namespace adaptarm::nodes
