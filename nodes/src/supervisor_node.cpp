#include "adaptarm/nodes/supervisor_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "adaptarm/stack/schedule_codec.hpp"

namespace adaptarm::nodes {
namespace {

using Clock = std::chrono::steady_clock;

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
  std::unique_ptr<transport::Subscriber<msg::JointState>> state_sub;
  std::unique_ptr<transport::Subscriber<msg::ControllerStatus>> status_sub;
  supervisor::Supervisor logic;

  Impl(SupervisorNodeConfig c, transport::Participant& p)
      : cfg(std::move(c)),
        log(spdlog::default_logger()->clone(cfg.name)),
        channels(p, cfg.name, cfg.stack, NodeChannels::EventInput::kNone),
        logic(cfg.limits, static_cast<std::uint64_t>(std::llround(cfg.scenario.duration / cfg.stack.control_period)),
              cfg.name, [this](const supervisor::Transition& t) { publish(t); }) {
    using namespace transport::topics;
    schedule_pub = p.create_publisher<msg::Disturbance>(stack::stack_qos(kDisturbance, cfg.stack));
    // Every state matters to the monitor: reliable even in realtime would add latency to the
    // plant's writer; best-effort (the default there) may skip one, never block the loop.
    state_sub = p.create_subscriber<msg::JointState>(stack::stack_qos(kJointState, cfg.stack));
    status_sub = p.create_subscriber<msg::ControllerStatus>(stack::stack_qos(kControllerStatus, cfg.stack));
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
};

SupervisorNode::SupervisorNode(SupervisorNodeConfig config, transport::Participant& participant)
    : impl_(std::make_unique<Impl>(std::move(config), participant)) {}
SupervisorNode::~SupervisorNode() = default;
const SupervisorNodeStats& SupervisorNode::stats() const { return impl_->logic.stats(); }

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
    const bool got = s.state_sub->wait_for_data(std::chrono::milliseconds(20));
    s.handle_params();
    if (!started && Clock::now() - last_announce > std::chrono::milliseconds(200)) {
      announce();  // a reader that matched late still gets it; the plant ignores repeats
      last_announce = Clock::now();
    }
    if (got) {
      for (const msg::JointState& st : s.state_sub->take_all()) {
        started = true;
        s.logic.on_state(st.seq, to_eigen(st.q), to_eigen(st.qd), to_eigen(st.tau));
      }
    }
    for (const msg::ControllerStatus& cs : s.status_sub->take_all()) s.logic.on_tracking_error(cs.state_seq, to_eigen(cs.error));
  }
  if (s.logic.run_over()) {
    const supervisor::SupervisorStats& stats = s.logic.stats();
    s.log->info("run '{}' ended at step {} ({} states checked, {} e-stops)", s.cfg.scenario.name, stats.last_seq,
                stats.states, stats.estops);
    // value: the last state's seq, so a recorder knows when it has the whole run.
    s.channels.events().publish(msg::EventKind::kRunEnd, s.channels.stamp(stats.last_seq), s.cfg.scenario.name, -1,
                                static_cast<double>(stats.last_seq));
    if (!s.channels.events().flush(std::chrono::seconds(2))) s.log->warn("run_end not acknowledged by every reader within 2 s");
  }
  return 0;
}

}  // namespace adaptarm::nodes
