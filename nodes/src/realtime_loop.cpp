// Realtime: a wall-clock period, zero-order hold on the newest command, and the grace window of
// SPEC §11 — after a missed command deadline the last command is held for up to deadline_grace,
// only then the arm goes into safe mode.
#include <sys/prctl.h>

#include <chrono>
#include <mutex>
#include <optional>
#include <thread>

#include "loop_drivers.hpp"

namespace adaptarm::nodes {
namespace {

using Clock = std::chrono::steady_clock;

class RealtimeLoop final : public LoopDriver {
 public:
  RealtimeLoop(ArmCore& core, transport::Participant& p) : core_(core) {
    transport::SubscriberCallbacks<msg::JointCommand> callbacks;
    callbacks.on_data = [this](const msg::JointCommand& cmd) {
      std::lock_guard<std::mutex> lock(mutex_);
      command_ = cmd;
      arrival_ns_ = static_cast<std::int64_t>(monotonic_ns());
    };
    callbacks.on_deadline_missed = [this](std::uint64_t) { deadline_signals_.fetch_add(1); };
    command_sub_ = p.create_subscriber<msg::JointCommand>(
        stack_qos(transport::topics::kJointCommand, core.config().stack), std::move(callbacks));
    core_.command_sub = command_sub_.get();
  }
  ~RealtimeLoop() override { command_sub_.reset(); }

  void run(const std::atomic<bool>& stop, ArmNodeStats& stats) override {
    const auto period = std::chrono::nanoseconds(std::llround(core_.config().stack.control_period * 1e9));
    const auto spin = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(core_.config().spin_s));
    std::uint64_t last_command_seq = 0;
    bool have_command = false;
    std::uint64_t seen_signals = deadline_signals_.load();
    Eigen::VectorXd held = Eigen::VectorXd::Zero(core_.arm().dof());
    stats.latency_ns.reserve(1 << 17);
    stats.period_error_ns.reserve(1 << 17);
    // The default 50 µs timer slack of a normal thread would add to every wake-up.
    (void)prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
    auto next = Clock::now();
    core_.publish_state();
    while (!stop && !core_.run_over()) {
      next += period;
      std::this_thread::sleep_until(next - spin);
      while (Clock::now() < next) {
      }
      stats.period_error_ns.push_back(std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - next).count());
      core_.handle_inputs();
      std::optional<msg::JointCommand> cmd;
      std::int64_t arrival = 0;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        cmd = command_;
        arrival = arrival_ns_;
      }
      const bool fresh = cmd && (!have_command || cmd->seq != last_command_seq);
      if (fresh) {
        last_command_seq = cmd->seq;
        have_command = true;
        const std::int64_t published = core_.published_ns(cmd->state_seq);
        if (published > 0 && arrival >= published) stats.latency_ns.push_back(arrival - published);
        if (cmd->tau.size() == static_cast<std::size_t>(held.size())) held = Eigen::Map<const Eigen::VectorXd>(cmd->tau.data(), held.size());
      }
      const std::uint64_t signals = deadline_signals_.load();
      const bool missed = signals != seen_signals;
      seen_signals = signals;
      if (!have_command && !missed) {
        core_.idle_period(stats);  // before the first command
        continue;
      }
      core_.advance(core_.realtime_command(have_command ? &held : nullptr, fresh, missed), stats);
    }
  }

 private:
  ArmCore& core_;
  std::unique_ptr<transport::Subscriber<msg::JointCommand>> command_sub_;
  // Written by the middleware callback, read by the loop.
  std::mutex mutex_;
  std::optional<msg::JointCommand> command_;  // the newest command
  std::int64_t arrival_ns_ = 0;
  std::atomic<std::uint64_t> deadline_signals_{0};
};

}  // namespace

std::unique_ptr<LoopDriver> make_realtime_loop(ArmCore& core, transport::Participant& participant) {
  return std::make_unique<RealtimeLoop>(core, participant);
}

}  // namespace adaptarm::nodes
