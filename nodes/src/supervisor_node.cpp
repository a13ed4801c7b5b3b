#include "adaptarm/nodes/supervisor_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "adaptarm/stack/schedule_codec.hpp"
#include "adaptarm/transport/queued_subscriber.hpp"

namespace adaptarm::nodes {
namespace {

using Clock = std::chrono::steady_clock;

// A received joint vector as the monitor reads it: in place, no copy.
Eigen::Map<const Eigen::VectorXd> joints(const std::vector<double>& v) {
  return {v.data(), static_cast<Eigen::Index>(v.size())};
}

// A queue's refusals not yet reported to the logic; the first is logged (the run's end line has the total).
class Refusals {
 public:
  Refusals(const char* topic, supervisor::SafetyBreach::Limit limit) : topic_(topic), limit_(limit) {}
  template <class T>
  void report(const transport::QueuedSubscriber<T>& queue, std::uint64_t newest_seq, supervisor::Supervisor& logic,
              spdlog::logger& log) {
    const std::uint64_t refused = queue.overflow_count();
    if (refused == 0) return;
    // Also with none new: the newest refused seq may land after its count (the middleware thread
    // counts, then decodes), and it must still reach the run's end.
    if (reported_ == 0) {
      log.error("{} queue full ({} samples): {} not checked, the safety monitor failed", topic_, queue.capacity(),
                refused);
    }
    logic.on_unchecked(limit_, refused - reported_, newest_seq, queue.capacity());
    reported_ = refused;
  }

 private:
  const char* topic_;
  supervisor::SafetyBreach::Limit limit_;
  std::uint64_t reported_ = 0;
};

}  // namespace

// The wiring: the schedule out, states and controller statuses in, parameter requests answered,
// the logic's transitions published as events. What they mean is supervisor::Supervisor's.
struct SupervisorNode::Impl {
  SupervisorNodeConfig cfg;
  std::shared_ptr<spdlog::logger> log;
  // Events out and parameter requests; no event reader of its own, so every event reader
  // matched is another process (the start waits for them).
  NodeChannels channels;
  std::unique_ptr<transport::Publisher<msg::Disturbance>> schedule_pub;
  supervisor::Supervisor logic;
  // The middleware threads only decode into these queues' preallocated samples (SPEC §11); run()'s
  // loop thread checks them in place, in arrival order.
  std::atomic<std::uint64_t> newest_refused_seq{0};  // middleware thread's, read by the loop
  std::atomic<std::uint64_t> states_checked{0};
  Refusals refused_states{"joint_state", supervisor::SafetyBreach::Limit::UncheckedStates};
  Refusals refused_statuses{"controller_status", supervisor::SafetyBreach::Limit::UncheckedTracking};
  std::unique_ptr<transport::QueuedSubscriber<msg::JointState>> state_sub;
  std::unique_ptr<transport::QueuedSubscriber<msg::ControllerStatus>> status_sub;

  Impl(SupervisorNodeConfig c, transport::Participant& p)
      : cfg(std::move(c)),
        log(spdlog::default_logger()->clone(cfg.name)),
        channels(p, cfg.name, cfg.stack, NodeChannels::EventInput::kNone),
        logic(cfg.limits, static_cast<std::uint64_t>(std::llround(cfg.scenario.duration / cfg.stack.control_period)),
              cfg.name, [this](const supervisor::Transition& t) { publish(t); }) {
    using namespace transport::topics;
    schedule_pub = p.create_publisher<msg::Disturbance>(stack::stack_qos(kDisturbance, cfg.stack));
    // Every state matters to the monitor: reliable even in realtime would add latency to the
    // plant's writer; best-effort (the default there) may skip one, never block the loop. A state
    // the full queue refuses still counts toward the run's end (its seq), and trips the e-stop.
    state_sub = transport::make_queued_subscriber<msg::JointState>(
        p, stack::stack_qos(kJointState, cfg.stack), kSupervisorQueueCapacity, {}, [this](const msg::JointState& st) {
          if (st.seq > newest_refused_seq.load(std::memory_order_relaxed)) newest_refused_seq.store(st.seq);
        });
    status_sub = transport::make_queued_subscriber<msg::ControllerStatus>(
        p, stack::stack_qos(kControllerStatus, cfg.stack), kSupervisorQueueCapacity);
    channels.params().announce(logic.parameters().values());
  }

  void publish(const supervisor::Transition& t) {
    if (t.kind == supervisor::Transition::Kind::Estop) {
      log->error("E-STOP at step {}: {}", t.seq, t.what);
      channels.events().publish(msg::EventKind::kEstop, channels.stamp(t.seq), t.what, t.breach.joint, t.breach.value,
                                t.breach.bound);
    } else {
      log->info("e-stop {}", t.what);
      channels.events().publish(msg::EventKind::kEstopClear, channels.stamp(t.seq), t.what);
    }
  }

  void handle_params() { channels.params().apply_requests(logic.parameters(), logic.stats().last_seq, *log); }

  // What the queues hold, oldest first; then what they refused. True if a state came.
  bool check_queued() {
    std::uint64_t states = 0;
    while (transport::Queued<msg::JointState>* queued = state_sub->front()) {
      const msg::JointState& st = queued->sample;
      logic.on_state(st.seq, joints(st.q), joints(st.qd), joints(st.tau));
      state_sub->pop();
      ++states;
    }
    while (transport::Queued<msg::ControllerStatus>* queued = status_sub->front()) {
      logic.on_tracking_error(queued->sample.state_seq, joints(queued->sample.error));
      status_sub->pop();
    }
    refused_states.report(*state_sub, newest_refused_seq.load(), logic, *log);
    refused_statuses.report(*status_sub, 0, logic, *log);
    states_checked.fetch_add(states, std::memory_order_release);
    return states > 0;
  }
};

SupervisorNode::SupervisorNode(SupervisorNodeConfig config, transport::Participant& participant)
    : impl_(std::make_unique<Impl>(std::move(config), participant)) {}
SupervisorNode::~SupervisorNode() = default;
const SupervisorNodeStats& SupervisorNode::stats() const { return impl_->logic.stats(); }
std::uint64_t SupervisorNode::states_checked() const { return impl_->states_checked.load(std::memory_order_acquire); }

int SupervisorNode::run(const std::atomic<bool>& stop) {
  Impl& s = *impl_;
  const auto schedule = stack::encode_schedule(s.cfg.scenario);
  for (const auto& d : schedule) {
    if (auto r = s.schedule_pub->publish(d); !r) throw std::runtime_error("schedule item '" + d.id + "': " + r.message());
  }
  s.log->info("scenario '{}': {} s, {} scheduled items; waiting for {} event readers", s.cfg.scenario.name,
              s.cfg.scenario.duration, schedule.size(), s.cfg.expect_event_readers);
  // The supervisor has no event reader of its own (EventInput::kNone): every matched one is another process.
  StartWait wait(s.cfg.stack, *s.log);
  while (!stop && !s.channels.events().wait_for_matched(s.cfg.expect_event_readers, std::chrono::milliseconds(100))) {
    auto missing = [&] {
      return stack::readers_missing(transport::topics::kEvent, s.channels.events().matched_count(),
                                    s.cfg.expect_event_readers, s.cfg.stack);
    };
    if (const std::optional<int> rc = wait.check(missing)) return *rc;
  }
  if (stop) return 0;
  auto announce = [&] {
    s.channels.events().publish(msg::EventKind::kRunStart, s.channels.stamp(0), s.cfg.scenario.name, -1,
                                s.cfg.scenario.duration, static_cast<double>(schedule.size()));
  };
  announce();
  auto last_announce = Clock::now();
  bool started = false;
  while (!stop && !s.logic.run_over()) {
    s.state_sub->wait_for_data(std::chrono::milliseconds(20));
    s.handle_params();
    if (!started && Clock::now() - last_announce > std::chrono::milliseconds(200)) {
      announce();  // a reader that matched late still gets it; the plant ignores repeats
      last_announce = Clock::now();
    }
    if (s.check_queued()) started = true;
  }
  if (s.logic.run_over()) {
    const supervisor::SupervisorStats& stats = s.logic.stats();
    s.log->info("run '{}' ended at step {} ({} states checked, {} e-stops; {} states and {} statuses never checked; "
                "{} states never arrived)",
                s.cfg.scenario.name, stats.last_seq, stats.states, stats.estops, stats.states_unchecked,
                stats.tracking_unchecked, stats.states_missed());
    // value: the last state's seq, so a recorder knows when it has the whole run.
    s.channels.events().publish(msg::EventKind::kRunEnd, s.channels.stamp(stats.last_seq), s.cfg.scenario.name, -1,
                                static_cast<double>(stats.last_seq));
    if (!s.channels.events().flush(std::chrono::seconds(2))) s.log->warn("run_end not acknowledged by every reader within 2 s");
  }
  return 0;
}

}  // namespace adaptarm::nodes
