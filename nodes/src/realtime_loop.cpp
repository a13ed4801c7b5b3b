// Realtime: a wall-clock period, zero-order hold on the newest command, and the grace window of
// SPEC §11 — after a missed command deadline the last command is held for up to deadline_grace,
// only then the arm goes into safe mode. The loop thread does everything: the middleware thread
// only decodes each joint_command into a preallocated slot of the subscriber's queue.
#include <sys/prctl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include "loop_drivers.hpp"

namespace adaptarm::nodes {
namespace {

using Clock = std::chrono::steady_clock;

class RealtimeLoop final : public LoopDriver {
 public:
  RealtimeLoop(ArmCore& core, transport::Participant& p) : core_(core) {
    transport::ReaderStatusCallbacks callbacks;
    callbacks.on_deadline_missed = [this](std::uint64_t) { deadline_signals_.fetch_add(1); };
    commands_ = transport::make_queued_subscriber<msg::JointCommand>(
        p, stack::stack_qos(transport::topics::kJointCommand, core.config().stack), kCommandQueueCapacity,
        std::move(callbacks));
    core_.command_sub = commands_.get();
  }

  void run(const std::atomic<bool>& stop, ArmNodeStats& stats) override {
    const auto period = std::chrono::nanoseconds(std::llround(core_.config().stack.control_period * 1e9));
    const auto spin = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(core_.config().spin_s));
    std::uint64_t last_command_seq = 0;
    bool have_command = false;
    std::uint64_t seen_signals = deadline_signals_.load();
    Eigen::VectorXd held = Eigen::VectorXd::Zero(core_.arm().dof());
    CommandDeadline deadline(deadline_periods());
    stats.latency_ns.reserve(1 << 17);
    stats.period_error_ns.reserve(1 << 17);
    // The default 50 µs timer slack of a normal thread would add to every wake-up.
    (void)prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
    auto next = Clock::now();
    core_.publish_state();
    while (!stop && !core_.run_over()) {
      next += period;
      // Overrun by a whole period or more (a stall of the process or the host): go on from now,
      // as ros2_control's loop does. Running the missed periods back to back would hand the
      // controller a burst of states faster than it answers, and each unanswered one is a
      // deadline miss: one stall became a storm of safe-mode entries.
      if (const auto late = Clock::now() - next; late >= period) {
        const auto skipped = late / period;
        next += skipped * period;
        stats.periods_skipped += static_cast<std::uint64_t>(skipped);
      }
      std::this_thread::sleep_until(next - spin);
      while (Clock::now() < next) {
      }
      stats.period_error_ns.push_back(std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - next).count());
      core_.handle_inputs();
      // Zero-order hold on the newest command; each one's latency counts.
      bool fresh = false;
      while (transport::Queued<msg::JointCommand>* queued = commands_->front()) {
        const msg::JointCommand& cmd = queued->sample;
        if (!have_command || cmd.seq != last_command_seq) {
          fresh = true;
          last_command_seq = cmd.seq;
          if (!have_command) {
            // Until now the arm was braked: a discovery gap (a reader reported matched before
            // it receives, longer under loss) shows here, not as deadline misses.
            core_.log().info("first joint_command at step {} (t = {:.3f} s); braked until then", core_.arm().seq(),
                             core_.arm().time_s());
          }
          have_command = true;
          const std::int64_t published = core_.published_ns(cmd.state_seq);
          if (published > 0 && queued->received_ns >= published) stats.latency_ns.push_back(queued->received_ns - published);
          if (cmd.tau.size() == static_cast<std::size_t>(held.size())) held = Eigen::Map<const Eigen::VectorXd>(cmd.tau.data(), held.size());
        }
        commands_->pop();
      }
      const std::uint64_t signals = deadline_signals_.load();
      const bool signalled = signals != seen_signals;
      seen_signals = signals;
      const bool missed = have_command ? deadline.next(fresh, signalled) : signalled;
      if (!have_command) ++stats.periods_before_first_command;
      if (!have_command && !missed) {
        core_.idle_period(stats);  // before the first command
        continue;
      }
      core_.advance(core_.realtime_command(have_command ? &held : nullptr, fresh, missed), stats);
    }
  }

 private:
  // joint_command's deadline (SPEC §4: 3 periods) in whole periods, for the loop's own count.
  std::uint64_t deadline_periods() const {
    const stack::StackSettings& stack = core_.config().stack;
    const auto qos = stack_qos(transport::topics::kJointCommand, stack);
    if (!qos.deadline_s) return 0;
    return static_cast<std::uint64_t>(std::max(1.0, std::round(*qos.deadline_s / stack.control_period)));
  }

  ArmCore& core_;
  std::atomic<std::uint64_t> deadline_signals_{0};  // bumped by the deadline watchdog's thread
  std::unique_ptr<transport::QueuedSubscriber<msg::JointCommand>> commands_;  // last: no callback outlives the rest
};

}  // namespace

std::unique_ptr<LoopDriver> make_realtime_loop(ArmCore& core, transport::Participant& participant) {
  return std::make_unique<RealtimeLoop>(core, participant);
}

}  // namespace adaptarm::nodes
