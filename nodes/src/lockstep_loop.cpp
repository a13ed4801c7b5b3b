// Lockstep (SPEC §3.2): one period per command answering the current state. The step runs in the
// middleware thread that delivers the answer: handing it to the loop thread cost a wake-up per
// step, ~40 % of the round-trip rate (docs/performance.md). The loop thread only takes over when
// no answer can come (frozen state stream, e-stop) or none came within the deadline.
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <thread>

#include "loop_drivers.hpp"
#include "resend_timer.hpp"

namespace adaptarm::nodes {
namespace {

using Clock = std::chrono::steady_clock;

// While no command has ever arrived (discovery still settling), re-send the state this often:
// a state written before the controller's reader matched is gone (volatile durability).
constexpr auto kStartupResend = std::chrono::milliseconds(50);
// After it, an unanswered state is re-sent after the ResendTimer's wait (from the measured round
// trip), doubling while it stays unanswered: a lost state or command (lossy link) costs about one
// round-trip timeout — the controller answers a repeated state with its cached command — not a
// reliability repair cycle; and the answers to re-sends are the liveliness heartbeat the
// lockstep deadline watches.
// Flow control: every kAckWindow steps the loop waits (up to kAckWait) until every reliable
// reader of joint_state and plant_truth (recorder, supervisor) acknowledged all of them. Nothing
// else throttles a lockstep loop: a Fast DDS keep-last writer never waits for a slow reader, so
// a recorder starved of CPU (a secure one decrypts every sample twice) fell behind, overflowed
// its socket, and drowned in repairs it could no longer catch up with (docs/dds-interop.md,
// "Flow control"). The window bounds how far behind a reader can fall; the wait is one
// heartbeat round trip when it keeps up, and a reader that left costs kAckWait per window.
constexpr std::uint64_t kAckWindow = 1024;
constexpr auto kAckWait = std::chrono::milliseconds(1000);

/// Marks the thread holding the loop mutex, so a synchronous delivery on it is recognised.
class LoopOwner {
 public:
  explicit LoopOwner(std::atomic<std::thread::id>& id) : id_(id) { id_.store(std::this_thread::get_id()); }
  ~LoopOwner() { id_.store(std::thread::id()); }
  LoopOwner(const LoopOwner&) = delete;
  LoopOwner& operator=(const LoopOwner&) = delete;

 private:
  std::atomic<std::thread::id>& id_;
};

class LockstepLoop final : public LoopDriver {
 public:
  LockstepLoop(ArmCore& core, transport::Participant& p)
      : core_(core), pace_to_readers_(!core.state_writers_pace_to_readers()) {
    transport::SubscriberCallbacks<msg::JointCommand> callbacks;
    callbacks.on_data = [this](const msg::JointCommand& c) { on_command(c); };
    command_sub_ = p.create_subscriber<msg::JointCommand>(
        loop_reader_qos(transport::topics::kJointCommand, core.config().stack), std::move(callbacks));
    core_.command_sub = command_sub_.get();
    command_tau_.setZero(core_.arm().dof());
  }
  ~LockstepLoop() override { command_sub_.reset(); }  // no callback into a half-destroyed loop

  void run(const std::atomic<bool>& stop, ArmNodeStats& stats) override {
    deadline_ = std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(core_.config().stack.lockstep_deadline_s));
    std::unique_lock<std::mutex> lock(mutex_);
    std::optional<LoopOwner> owner(std::in_place, owner_);
    loop_thread_ = std::this_thread::get_id();
    stats_ = &stats;
    active_ = true;
    any_command_ = false;
    core_.publish_state();
    state_sent(Clock::now());
    const auto started = Clock::now();
    drain_commands(stats);
    while (!stop && !core_.run_over()) {
      core_.handle_inputs();
      if (free_running()) {
        finish_period(nullptr, stats);
        drain_commands(stats);
        continue;
      }
      // Steps made meanwhile by the middleware thread move the due time on; the wait follows it
      // without taking mutex_, so these wake-ups do not hold up a healthy loop.
      owner.reset();
      lock.unlock();
      wait_until_due(stop);
      lock.lock();
      owner.emplace(owner_);
      {
        const std::lock_guard<std::mutex> wake_lock(wake_mutex_);
        handover_ = false;  // what it announced is read below, under mutex_
      }
      if (ack_checkpoint_) {
        wait_for_state_readers(lock, owner, stats);
        drain_commands(stats);
        continue;
      }
      if (stop || core_.run_over() || free_running()) continue;
      const auto now = Clock::now();
      if (now < resend_due() && now < miss_due()) continue;
      core_.handle_inputs();  // an e-stop that came while waiting is not a deadline miss
      if (free_running()) continue;
      if (any_command_ && now < miss_due()) {
        // Unanswered for now: the state or its command was lost, or the controller is slow.
        // Twice: Cyclone DDS 0.10 does not deliver the first sample after a lost one from a
        // reliable writer to a best-effort reader (traced: two re-sends per loss); the
        // controller answers each copy, so its command stream gets the same second chance.
        core_.resend_state();
        core_.resend_state();
        ++stats.states_resent;
        resent_ = true;
        timer_.on_resend();
        last_send_ = now;
        resend_wait_ = ResendTimer::backoff(resend_wait_);
        publish_due();
        continue;
      }
      if (!any_command_) {
        core_.publish_state();
        state_sent(Clock::now());
      } else {
        finish_period(nullptr, stats);
        check_controller_gone(now);
      }
      drain_commands(stats);
    }
    active_ = false;  // no step after this, whatever arrives
    stats_ = nullptr;
    core_.log().info("run over at step {} after {:.3f} s of stepping ({} states re-sent, {} reader waits, {} timed out)",
                     core_.arm().seq(), std::chrono::duration<double>(Clock::now() - started).count(),
                     stats.states_resent, stats.ack_waits, stats.ack_waits_timed_out);
  }

 private:
  // Frozen state stream: no state was sent, so no answer can come. E-stop: the controller stopped
  // commanding and the arm would ignore a command anyway. Neither waits for a command.
  bool free_running() const { return core_.state_frozen() || core_.estop(); }

  // At a missed deadline: a controller whose joint_command writer has been gone (unmatched: it
  // exited, or its lease expired) for a whole lockstep deadline cannot answer any more. The run
  // already deviated; stepping braked once per deadline to its end would take hours, so it ends
  // here (a controller that returns while its writer is still matched, or within the deadline,
  // resumes the run: SPEC §11).
  void check_controller_gone(Clock::time_point now) {
    if (core_.command_sub->matched_count() > 0) {
      controller_gone_since_.reset();
      return;
    }
    if (!controller_gone_since_) {
      controller_gone_since_ = now;
    } else if (now - *controller_gone_since_ >= deadline_) {
      core_.abandon("no joint_command writer (controller) for the lockstep deadline: the controller is gone");
    }
  }

  // The current state closes a flow-control window (see kAckWindow) not waited for yet.
  bool at_ack_checkpoint() const {
    const std::uint64_t seq = core_.arm().seq();
    return pace_to_readers_ && seq > 0 && seq % kAckWindow == 0 && seq != acked_checkpoint_;
  }

  // Loop thread, at a checkpoint: waits without the mutex (the middleware thread that processes
  // the acknowledgements must not block on it: on_command only parks its command meanwhile).
  void wait_for_state_readers(std::unique_lock<std::mutex>& lock, std::optional<LoopOwner>& owner,
                              ArmNodeStats& stats) {
    const auto started = Clock::now();
    owner.reset();
    lock.unlock();
    const bool acknowledged = core_.wait_for_state_readers(kAckWait);
    lock.lock();
    owner.emplace(owner_);
    ack_checkpoint_ = false;
    acked_checkpoint_ = core_.arm().seq();
    ++stats.ack_waits;
    if (!acknowledged) {
      ++stats.ack_waits_timed_out;
      core_.log().warn("step {}: a reliable reader of joint_state/plant_truth is still behind after {} ms",
                       acked_checkpoint_, kAckWait.count());
    }
    // The answer waited too: it does not count against the command deadline.
    last_period_end_ += Clock::now() - started;
    last_send_ = Clock::now();
    publish_due();
  }

  // One period once the wait for the current state's command is over (mutex held): with the
  // command, or without it (a deadline miss, unless e-stopped); then the next state goes out.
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
  }

  // A new state went out at `now` (mutex held).
  void state_sent(Clock::time_point now) {
    last_period_end_ = last_send_ = now;
    resend_wait_ = timer_.first_wait();
    resent_ = false;
    publish_due();
  }
  // Before the first command, state 0 is re-sent every kStartupResend (discovery may have eaten
  // it); after it, a period without an answer within the deadline is a miss.
  Clock::time_point miss_due() const {
    return last_period_end_ + (any_command_ ? deadline_ : Clock::duration(kStartupResend));
  }
  Clock::time_point resend_due() const { return any_command_ ? last_send_ + resend_wait_ : miss_due(); }
  void publish_due() {
    due_.store(std::min(resend_due(), miss_due()).time_since_epoch().count(), std::memory_order_relaxed);
  }

  // Sleeps until the loop thread is due (re-read at each wake-up: steps move it on), a hand-over
  // or stop (polled each 50 ms: the flag is not ours to notify). mutex_ not held.
  void wait_until_due(const std::atomic<bool>& stop) {
    std::unique_lock<std::mutex> wake_lock(wake_mutex_);
    for (;;) {
      const Clock::time_point due{Clock::duration(due_.load(std::memory_order_relaxed))};
      const auto now = Clock::now();
      if (now >= due || handover_ || stop) return;
      wake_.wait_until(wake_lock, std::min(due, now + std::chrono::milliseconds(50)));
    }
  }
  // The loop thread must take over (run over, frozen state, e-stop, a flow-control checkpoint).
  void hand_over() {
    const std::lock_guard<std::mutex> wake_lock(wake_mutex_);
    handover_ = true;
    wake_.notify_all();
  }

  // The middleware thread steps the arm on the answer to the current state. The loop thread
  // is woken only when it has to take over (run over, frozen state, e-stop), not every step.
  void on_command(const msg::JointCommand& c) {
    if (owner_.load() == std::this_thread::get_id()) {
      // Delivered from inside our own publish (in-process delivery is synchronous in the
      // in-memory backend and in Cyclone): keep it for the drain loop instead of recursing.
      pending_ = c;
      return;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    const LoopOwner owner(owner_);
    if (!active_) return;
    pending_ = c;
    if (ack_checkpoint_) return;  // the loop thread applies it after its wait
    drain_commands(*stats_);
    if (free_running() || core_.run_over()) hand_over();
  }

  // Applies commands one period each, iteratively: publishing a state can deliver its answer
  // synchronously, which lands in pending_ again (mutex held by this thread).
  void drain_commands(ArmNodeStats& stats) {
    while (pending_ && !core_.run_over()) {
      const msg::JointCommand c = std::move(*pending_);
      pending_.reset();
      if (c.state_seq != core_.arm().seq() || c.tau.size() != static_cast<std::size_t>(core_.arm().dof())) {
        ++stats.commands_stale;
        continue;
      }
      if (at_ack_checkpoint() && std::this_thread::get_id() != loop_thread_) {
        pending_ = c;  // the loop thread waits for the readers, then applies it
        ack_checkpoint_ = true;
        hand_over();
        return;
      }
      if (at_ack_checkpoint()) acked_checkpoint_ = core_.arm().seq();  // loop thread: no answer is waited on here
      core_.handle_inputs();  // requests, events and schedule items take effect at the step boundary
      if (free_running() || core_.run_over()) break;  // the loop thread steps without a command
      command_tau_ = Eigen::Map<const Eigen::VectorXd>(c.tau.data(), core_.arm().dof());
      finish_period(&command_tau_, stats);
    }
    pending_.reset();
  }

  ArmCore& core_;
  const bool pace_to_readers_;  // the middleware does not (see kAckWindow)
  std::unique_ptr<transport::Subscriber<msg::JointCommand>> command_sub_;
  // The loop state is stepped by on_command (middleware thread) and by the loop thread on
  // deadline misses, frozen states and e-stop; mutex_ serialises them.
  std::mutex mutex_;
  Clock::time_point last_period_end_;   // when the newest state went out
  Clock::time_point last_send_;         // when it was last (re-)sent
  Clock::duration resend_wait_{};       // from last_send_ to its next re-send
  Clock::duration deadline_{};          // lockstep deadline: no answer within it is a miss
  ResendTimer timer_;
  bool resent_ = false;                 // the newest state was re-sent (its round trip is ambiguous)
  // The loop thread waits for the earlier of resend_due() and miss_due(): due_, written under
  // mutex_, read without it. wake_ (with wake_mutex_) signals a hand-over (see on_command).
  std::atomic<Clock::rep> due_{0};
  std::mutex wake_mutex_;
  std::condition_variable wake_;
  bool handover_ = false;               // guarded by wake_mutex_
  bool active_ = false;
  bool any_command_ = false;
  bool ack_checkpoint_ = false;               // the loop thread must wait for the state readers
  std::uint64_t acked_checkpoint_ = 0;        // the last checkpoint seq waited for
  std::thread::id loop_thread_;
  std::optional<msg::JointCommand> pending_;   // an answer not applied yet
  std::optional<Clock::time_point> controller_gone_since_;  // first miss without a joint_command writer
  std::atomic<std::thread::id> owner_{};       // the thread holding mutex_, if any
  ArmNodeStats* stats_ = nullptr;              // the run's stats while active_
  Eigen::VectorXd command_tau_;                // the command being applied, decoded
};

}  // namespace

std::unique_ptr<LoopDriver> make_lockstep_loop(ArmCore& core, transport::Participant& participant) {
  return std::make_unique<LockstepLoop>(core, participant);
}

}  // namespace adaptarm::nodes
