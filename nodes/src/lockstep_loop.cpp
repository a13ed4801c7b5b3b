// Lockstep (SPEC §3.2): one period per command answering the current state. Everything runs on
// the node's loop thread (SPEC §11): the middleware thread only decodes each joint_command into a
// preallocated slot of the subscriber's queue; the loop thread sleeps on that queue until the
// answer, a re-send or the deadline is due, and steps, re-sends and publishes itself.
#include <chrono>
#include <optional>

#include "loop_drivers.hpp"
#include "resend_timer.hpp"

namespace adaptarm::nodes {
namespace {

using Clock = std::chrono::steady_clock;

// While no command has ever arrived (discovery still settling), re-send the state this often:
// a state written before the controller's reader matched is gone (volatile durability).
constexpr auto kStartupResend = std::chrono::milliseconds(50);
// After it, an unanswered state is re-sent after the ResendTimer's wait (from the measured round
// trip), doubling while it stays unanswered up to its cap: a lost state or command (lossy link)
// costs about one round-trip timeout — the controller answers a repeated state with its cached
// command — not a reliability repair cycle; and the answers to re-sends are the liveliness
// heartbeat the lockstep deadline watches.
// Flow control: every kAckWindow steps the loop waits (up to kAckWait) until every reliable
// reader of joint_state and plant_truth (recorder, supervisor) acknowledged all of them. Nothing
// else throttles a lockstep loop: a Fast DDS keep-last writer never waits for a slow reader, so
// a recorder starved of CPU (a secure one decrypts every sample twice) fell behind, overflowed
// its socket, and drowned in repairs it could no longer catch up with (docs/dds-interop.md,
// "Flow control"). The window bounds how far behind a reader can fall; the wait is one
// heartbeat round trip when it keeps up, and a reader that left costs kAckWait per window.
constexpr std::uint64_t kAckWindow = 1024;
constexpr auto kAckWait = std::chrono::milliseconds(1000);
// The longest the loop thread sleeps without looking at `stop` (not ours to notify).
constexpr auto kStopPoll = std::chrono::milliseconds(50);

class LockstepLoop final : public LoopDriver {
 public:
  LockstepLoop(ArmCore& core, transport::Participant& p)
      : core_(core), pace_to_readers_(!core.state_writers_pace_to_readers()) {
    commands_ = transport::make_queued_subscriber<msg::JointCommand>(
        p, stack::loop_reader_qos(transport::topics::kJointCommand, core.config().stack), kCommandQueueCapacity);
    commands_->set_spin_limit(kLockstepPollLimit);
    core_.command_sub = commands_.get();
    command_tau_.setZero(core_.arm().dof());
  }

  void run(const std::atomic<bool>& stop, ArmNodeStats& stats) override {
    deadline_ = std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(core_.config().stack.lockstep_deadline_s));
    any_command_ = false;
    const auto started = Clock::now();
    core_.publish_state();
    state_sent(Clock::now());
    while (!stop && !core_.run_over()) {
      core_.handle_inputs();  // requests, events and schedule items take effect at the step boundary
      if (free_running()) {
        discard_commands();
        finish_period(nullptr, stats);
        continue;
      }
      if (apply_answer(stats)) continue;
      const auto now = Clock::now();
      const auto due = std::min(resend_due(), miss_due());
      if (now < due) {
        commands_->wait_for_data(std::min<Clock::duration>(due - now, kStopPoll));
        continue;
      }
      if (any_command_ && now < miss_due()) {
        // Unanswered for now: the state or its command was lost, or the controller is slow.
        // Twice: Cyclone DDS 0.10 does not deliver the first sample after a lost one from a
        // reliable writer to a best-effort reader (traced: two re-sends per loss); the
        // controller answers each copy, so its command stream gets the same second chance.
        core_.resend_state();
        core_.resend_state();
        ++stats.states_resent;
        ++resends_of_state_;
        resent_ = true;
        timer_.on_resend();
        last_send_ = now;
        resend_wait_ = ResendTimer::backoff(resend_wait_);
        continue;
      }
      if (!any_command_) {
        core_.publish_state();
        state_sent(Clock::now());
      } else {
        // What the two directions looked like, for a run that stalls (a lost sample alone never
        // gets here: the re-sends repair it long before the deadline).
        core_.log().warn("state {} unanswered for {:.3f} s after {} re-sends: {} joint_command writers, {} joint_state "
                         "readers matched",
                         core_.arm().seq(), std::chrono::duration<double>(now - last_period_end_).count(),
                         resends_of_state_, commands_->matched_count(), core_.state_reader_count());
        finish_period(nullptr, stats);
        check_controller_gone(now);
      }
    }
    core_.log().info("run over at step {} after {:.3f} s of stepping ({} states re-sent, {} reader waits, {} timed out)",
                     core_.arm().seq(), std::chrono::duration<double>(Clock::now() - started).count(),
                     stats.states_resent, stats.ack_waits, stats.ack_waits_timed_out);
  }

 private:
  // Frozen state stream: no state was sent, so no answer can come. E-stop: the controller stopped
  // commanding and the arm would ignore a command anyway. Neither waits for a command.
  bool free_running() const { return core_.state_frozen() || core_.estop(); }

  // Takes the queued commands; steps the arm on the one answering the current state (the others
  // answer older states: stale). True if it stepped.
  bool apply_answer(ArmNodeStats& stats) {
    const auto dof = static_cast<std::size_t>(core_.arm().dof());
    while (transport::Queued<msg::JointCommand>* queued = commands_->front()) {
      const msg::JointCommand& c = queued->sample;
      if (c.state_seq != core_.arm().seq() || c.tau.size() != dof) {
        ++stats.commands_stale;
        commands_->pop();
        continue;
      }
      command_tau_ = Eigen::Map<const Eigen::VectorXd>(c.tau.data(), core_.arm().dof());
      commands_->pop();
      finish_period(&command_tau_, stats);
      return true;
    }
    return false;
  }
  void discard_commands() {
    while (commands_->front()) commands_->pop();
  }

  // At a missed deadline: a controller whose joint_command writer has been gone (unmatched: it
  // exited, or its lease expired) for a whole lockstep deadline cannot answer any more. The run
  // already deviated; stepping braked once per deadline to its end would take hours, so it ends
  // here (a controller that returns while its writer is still matched, or within the deadline,
  // resumes the run: SPEC §11).
  void check_controller_gone(Clock::time_point now) {
    if (commands_->matched_count() > 0) {
      controller_gone_since_.reset();
      return;
    }
    if (!controller_gone_since_) {
      controller_gone_since_ = now;
    } else if (now - *controller_gone_since_ >= deadline_) {
      core_.abandon("no joint_command writer (controller) for the lockstep deadline: the controller is gone");
    }
  }

  // One period once the wait for the current state's command is over: with the command, or
  // without it (a deadline miss, unless e-stopped); then the next state goes out.
  void finish_period(const Eigen::VectorXd* command, ArmNodeStats& stats) {
    if (command) {
      if (any_command_ && !resent_) timer_.on_round_trip(Clock::now() - last_period_end_);
      any_command_ = true;
    }
    PeriodCommand period;
    period.tau = command;
    period.deadline_missed = command == nullptr;
    core_.advance(period, stats);
    state_sent(Clock::now());
    if (at_ack_checkpoint()) wait_for_state_readers(stats);
  }

  // The state just sent closes a flow-control window (see kAckWindow); the last state of the run
  // is answered by nobody, so it waits for nothing.
  bool at_ack_checkpoint() const {
    const std::uint64_t seq = core_.arm().seq();
    return pace_to_readers_ && seq % kAckWindow == 0 && !core_.run_over();
  }

  void wait_for_state_readers(ArmNodeStats& stats) {
    const auto started = Clock::now();
    const bool acknowledged = core_.wait_for_state_readers(kAckWait);
    ++stats.ack_waits;
    if (!acknowledged) {
      ++stats.ack_waits_timed_out;
      core_.log().warn("step {}: a reliable reader of joint_state/plant_truth is still behind after {} ms",
                       core_.arm().seq(), kAckWait.count());
    }
    // The answer (queued meanwhile) waited too: it does not count against the command deadline.
    last_period_end_ += Clock::now() - started;
    last_send_ = Clock::now();
  }

  // A new state went out at `now`.
  void state_sent(Clock::time_point now) {
    last_period_end_ = last_send_ = now;
    resend_wait_ = timer_.first_wait();
    resent_ = false;
    resends_of_state_ = 0;
  }
  // Before the first command, state 0 is re-sent every kStartupResend (discovery may have eaten
  // it); after it, a period without an answer within the deadline is a miss.
  Clock::time_point miss_due() const {
    return last_period_end_ + (any_command_ ? deadline_ : Clock::duration(kStartupResend));
  }
  Clock::time_point resend_due() const { return any_command_ ? last_send_ + resend_wait_ : miss_due(); }

  ArmCore& core_;
  const bool pace_to_readers_;  // the middleware does not (see kAckWindow)
  std::unique_ptr<transport::QueuedSubscriber<msg::JointCommand>> commands_;
  Clock::time_point last_period_end_;   // when the newest state went out
  Clock::time_point last_send_;         // when it was last (re-)sent
  Clock::duration resend_wait_{};       // from last_send_ to its next re-send
  Clock::duration deadline_{};          // lockstep deadline: no answer within it is a miss
  ResendTimer timer_;
  bool resent_ = false;                 // the newest state was re-sent (its round trip is ambiguous)
  std::uint64_t resends_of_state_ = 0;  // ... this many times
  bool any_command_ = false;
  std::optional<Clock::time_point> controller_gone_since_;  // first miss without a joint_command writer
  Eigen::VectorXd command_tau_;                // the command being applied, decoded
};

}  // namespace

std::unique_ptr<LoopDriver> make_lockstep_loop(ArmCore& core, transport::Participant& participant) {
  return std::make_unique<LockstepLoop>(core, participant);
}

}  // namespace adaptarm::nodes
