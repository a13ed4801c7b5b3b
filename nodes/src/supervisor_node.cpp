#include "adaptarm/nodes/supervisor_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "adaptarm/controller/parameters.hpp"
#include "adaptarm/stack/schedule_codec.hpp"

namespace adaptarm::nodes {
namespace {

using Clock = std::chrono::steady_clock;

}  // namespace

struct SupervisorNode::Impl {
  SupervisorNodeConfig cfg;
  transport::Participant& participant;
  supervisor::SafetyMonitor monitor;
  std::shared_ptr<spdlog::logger> log;
  SupervisorNodeStats stats;

  EventPublisher events;
  std::unique_ptr<transport::Publisher<msg::Disturbance>> schedule_pub;
  std::unique_ptr<transport::Subscriber<msg::JointState>> state_sub;
  std::unique_ptr<transport::Subscriber<msg::ControllerStatus>> status_sub;
  ParameterChannel params;
  controller::ParameterRegistry registry;  // the limits and the e-stop latch: live
  bool estop = false;
  std::uint64_t end_seq;

  Impl(SupervisorNodeConfig c, transport::Participant& p)
      : cfg(std::move(c)),
        participant(p),
        monitor(cfg.limits),
        log(spdlog::default_logger()->clone(cfg.name)),
        events(p, cfg.name, cfg.stack),
        params(p, cfg.name, cfg.stack),
        registry(cfg.name, monitor.dof()),
        end_seq(static_cast<std::uint64_t>(std::llround(cfg.scenario.duration / cfg.stack.control_period))) {
    using namespace transport::topics;
    schedule_pub = p.create_publisher<msg::Disturbance>(stack_qos(kDisturbance, cfg.stack));
    // Every state matters to the monitor: reliable even in realtime would add latency to the
    // plant's writer; best-effort (the default there) may skip one, never block the loop.
    state_sub = p.create_subscriber<msg::JointState>(stack_qos(kJointState, cfg.stack));
    transport::QosProfile status_qos = stack_qos(kControllerStatus, cfg.stack);
    status_sub = p.create_subscriber<msg::ControllerStatus>(status_qos);
    using Limits = supervisor::SafetyLimits;
    const auto limit = [this](const char* name, const char* units, Eigen::VectorXd Limits::*which) {
      registry.add_per_joint(name, controller::Constraint::Positive, units, [this, which] { return monitor.limits().*which; },
                             [this, which](const Eigen::VectorXd& v) {
                               Limits l = monitor.limits();
                               l.*which = v;
                               monitor = supervisor::SafetyMonitor(l);
                             });
    };
    limit("torque_limit", "N·m", &Limits::torque);
    limit("velocity_limit", "rad/s", &Limits::velocity);
    limit("tracking_error_limit", "rad", &Limits::tracking_error);
    registry.add_flag("estop", [this] { return estop; }, [this](bool on) { set_estop(on); });  // 1 = e-stop now, 0 = clear
    params.announce(registry.values());
  }

  std::uint64_t stamp(std::uint64_t seq) const {
    return cfg.stack.mode == transport::ClockMode::kLockstep ? step_stamp_ns(seq, cfg.stack.control_period)
                                                             : monotonic_ns();
  }

  void trip(const supervisor::SafetyBreach& b, std::uint64_t seq) {
    if (estop) return;
    estop = true;
    ++stats.estops;
    const std::string what = b.joint < 0 ? "requested (parameter estop = 1)" : b.describe();
    log->error("E-STOP at step {}: {}", seq, what);
    if (stats.first_estop.empty()) stats.first_estop = "e-stop at step " + std::to_string(seq) + ": " + what;
    events.publish(msg::EventKind::kEstop, stamp(seq), what, b.joint, b.value, b.bound);
  }

  void set_estop(bool on) {
    if (on) {
      trip(supervisor::SafetyBreach::operator_request(), stats.last_seq);
    } else if (estop) {
      estop = false;
      log->info("e-stop cleared by parameter request");
      events.publish(msg::EventKind::kEstopClear, stamp(stats.last_seq), "cleared by parameter request");
    }
  }

  void handle_params() {
    for (const msg::ParamRequest& r : params.take_requests()) {
      const controller::ParameterResult result = registry.set(r.name, r.values);
      if (!result) log->warn("parameter request {} refused: {}", r.request_id, result.reason);
      params.answer(r.request_id, r.name, result, stats.last_seq, registry.values());
    }
  }
};

SupervisorNode::SupervisorNode(SupervisorNodeConfig config, transport::Participant& participant)
    : impl_(std::make_unique<Impl>(std::move(config), participant)) {}
SupervisorNode::~SupervisorNode() = default;
const SupervisorNodeStats& SupervisorNode::stats() const { return impl_->stats; }

int SupervisorNode::run(const std::atomic<bool>& stop) {
  Impl& s = *impl_;
  const auto schedule = encode_schedule(s.cfg.scenario);
  for (const auto& d : schedule) {
    if (auto r = s.schedule_pub->publish(d); !r) throw std::runtime_error("schedule item '" + d.id + "': " + r.message());
  }
  s.log->info("scenario '{}': {} s, {} scheduled items; waiting for {} event readers", s.cfg.scenario.name,
              s.cfg.scenario.duration, schedule.size(), s.cfg.expect_event_readers);
  // The supervisor has no event reader of its own, so every matched reader is another process.
  const auto waiting_since = Clock::now();
  auto last_log = waiting_since;
  while (!stop && !s.events.wait_for_matched(s.cfg.expect_event_readers, std::chrono::milliseconds(100))) {
    const std::string missing =
        readers_missing(transport::topics::kEvent, s.events.matched_count(), s.cfg.expect_event_readers, s.cfg.stack);
    if (s.cfg.stack.start_timeout_s > 0 &&
        Clock::now() - waiting_since > std::chrono::duration<double>(s.cfg.stack.start_timeout_s - s.cfg.stack.start_spent_s)) {
      s.log->error("the stack did not assemble within {} s (--start-timeout): {}", s.cfg.stack.start_timeout_s, missing);
      return kStartTimeoutExitCode;
    }
    if (s.cfg.stack.rediscover_after_s > 0 &&
        Clock::now() - waiting_since > std::chrono::duration<double>(s.cfg.stack.rediscover_after_s)) {
      s.log->warn("secure discovery incomplete after {} s: {}", s.cfg.stack.rediscover_after_s, missing);
      return kRecreateParticipant;
    }
    if (Clock::now() - last_log > std::chrono::seconds(5)) {
      s.log->info("waiting: {}", missing);
      last_log = Clock::now();
    }
  }
  if (stop) return 0;
  auto announce = [&] {
    s.events.publish(msg::EventKind::kRunStart, s.stamp(0), s.cfg.scenario.name, -1, s.cfg.scenario.duration,
                     static_cast<double>(schedule.size()));
  };
  announce();
  auto last_announce = Clock::now();
  bool started = false;
  bool ended = false;
  while (!stop && !ended) {
    const bool got = s.state_sub->wait_for_data(std::chrono::milliseconds(20));
    s.handle_params();
    if (!started && Clock::now() - last_announce > std::chrono::milliseconds(200)) {
      announce();  // a reader that matched late still gets it; the plant ignores repeats
      last_announce = Clock::now();
    }
    if (got) {
      for (const msg::JointState& st : s.state_sub->take_all()) {
        started = true;
        ++s.stats.states;
        s.stats.last_seq = std::max(s.stats.last_seq, st.seq);
        if (auto b = s.monitor.check_state(to_eigen(st.q), to_eigen(st.qd), to_eigen(st.tau))) s.trip(*b, st.seq);
        if (st.seq >= s.end_seq) ended = true;
      }
    }
    for (const msg::ControllerStatus& cs : s.status_sub->take_all()) {
      if (auto b = s.monitor.check_tracking(to_eigen(cs.error))) s.trip(*b, cs.state_seq);
    }
  }
  if (ended) {
    s.log->info("run '{}' ended at step {} ({} states checked, {} e-stops)", s.cfg.scenario.name, s.stats.last_seq,
                s.stats.states, s.stats.estops);
    // value: the last state's seq, so a recorder knows when it has the whole run.
    s.events.publish(msg::EventKind::kRunEnd, s.stamp(s.stats.last_seq), s.cfg.scenario.name, -1,
                     static_cast<double>(s.stats.last_seq));
    if (!s.events.flush(std::chrono::seconds(2))) s.log->warn("run_end not acknowledged by every reader within 2 s");
  }
  return 0;
}

}  // namespace adaptarm::nodes
