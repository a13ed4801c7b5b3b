#include "adaptarm/nodes/supervisor_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "adaptarm/controller/parameters.hpp"
#include "adaptarm/nodes/schedule_codec.hpp"

namespace adaptarm::nodes {
namespace {

using Clock = std::chrono::steady_clock;

const std::vector<control::ParameterSpec> kSupervisorParameters = {
    {"torque_limit", control::Constraint::Positive, true},
    {"velocity_limit", control::Constraint::Positive, true},
    {"tracking_error_limit", control::Constraint::Positive, true},
    {"estop", control::Constraint::Boolean, false},  // 1 = e-stop now, 0 = clear
};

}  // namespace

struct SupervisorNode::Impl {
  SupervisorNodeConfig cfg;
  transport::Participant& participant;
  supervisor::SafetyMonitor monitor;
  std::shared_ptr<spdlog::logger> log;
  SupervisorNodeStats stats;

  EventPublisher events;
  std::unique_ptr<transport::Publisher<msg::Disturbance>> schedule_pub;
  std::unique_ptr<transport::Publisher<msg::ParamEvent>> param_pub;
  std::unique_ptr<transport::Subscriber<msg::JointState>> state_sub;
  std::unique_ptr<transport::Subscriber<msg::ControllerStatus>> status_sub;
  std::unique_ptr<transport::Subscriber<msg::ParamRequest>> param_sub;
  RequestDeduper dedupe;
  bool estop = false;
  std::uint64_t end_seq;

  Impl(SupervisorNodeConfig c, transport::Participant& p)
      : cfg(std::move(c)),
        participant(p),
        monitor(cfg.limits),
        log(spdlog::default_logger()->clone(cfg.name)),
        events(p, cfg.name, cfg.stack),
        end_seq(static_cast<std::uint64_t>(std::llround(cfg.scenario.duration / cfg.stack.control_period))) {
    using namespace transport::topics;
    schedule_pub = p.create_publisher<msg::Disturbance>(stack_qos(kDisturbance, cfg.stack));
    param_pub = p.create_publisher<msg::ParamEvent>(stack_qos(kParamEvent, cfg.stack));
    // Every state matters to the monitor: reliable even in realtime would add latency to the
    // plant's writer; best-effort (the default there) may skip one, never block the loop.
    state_sub = p.create_subscriber<msg::JointState>(stack_qos(kJointState, cfg.stack));
    transport::QosProfile status_qos = stack_qos(kControllerStatus, cfg.stack);
    status_sub = p.create_subscriber<msg::ControllerStatus>(status_qos);
    param_sub = p.create_subscriber<msg::ParamRequest>(stack_qos(kParamRequest, cfg.stack));
    publish_parameters(0, "", true, "", 0);
  }

  std::uint64_t stamp(std::uint64_t seq) const {
    return cfg.stack.mode == transport::ClockMode::kLockstep ? step_stamp_ns(seq, cfg.stack.control_period)
                                                             : monotonic_ns();
  }

  void publish_parameters(std::uint64_t id, const std::string& name, bool ok, const std::string& reason,
                          std::uint64_t at) {
    const auto& l = monitor.limits();
    msg::ParamEvent ev;
    ev.request_id = id;
    ev.target = cfg.name;
    ev.name = name;
    ev.accepted = ok;
    ev.reason = reason.substr(0, msg::kLongStringBound);
    ev.applied_at_seq = at;
    ev.parameters = {{"torque_limit", to_std(l.torque)},
                     {"velocity_limit", to_std(l.velocity)},
                     {"tracking_error_limit", to_std(l.tracking_error)},
                     {"estop", {estop ? 1.0 : 0.0}}};
    (void)param_pub->publish(ev);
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

  void handle_params() {
    for (const msg::ParamRequest& r : param_sub->take_all()) {
      if (r.target != cfg.name) continue;
      if (!dedupe.first_time(r.request_id)) continue;
      const int n = monitor.dof();
      const auto spec = std::find_if(kSupervisorParameters.begin(), kSupervisorParameters.end(),
                                     [&](const auto& s) { return s.name == r.name; });
      control::ParameterResult res =
          spec == kSupervisorParameters.end()
              ? control::ParameterResult::refused("unknown parameter '" + r.name + "'")
              : control::check_parameter(*spec, r.values, n);
      if (res) {
        supervisor::SafetyLimits l = monitor.limits();
        const Eigen::VectorXd v = r.values.size() == 1 ? Eigen::VectorXd::Constant(n, r.values[0]) : to_eigen(r.values);
        if (r.name == "torque_limit") l.torque = v;
        if (r.name == "velocity_limit") l.velocity = v;
        if (r.name == "tracking_error_limit") l.tracking_error = v;
        monitor = supervisor::SafetyMonitor(l);
        if (r.name == "estop") {
          if (r.values[0] != 0) {
            trip({supervisor::SafetyBreach::Limit::NonFinite, -1, 0, 0}, stats.last_seq);
          } else if (estop) {
            estop = false;
            log->info("e-stop cleared by request {}", r.request_id);
            events.publish(msg::EventKind::kEstopClear, stamp(stats.last_seq), "cleared by parameter request");
          }
        }
      }
      publish_parameters(r.request_id, r.name, res.ok, res.reason, stats.last_seq);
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
  while (!stop && !s.events.wait_for_matched(s.cfg.expect_event_readers, std::chrono::milliseconds(100))) {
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
    s.events.publish(msg::EventKind::kRunEnd, s.stamp(s.stats.last_seq), s.cfg.scenario.name);
    if (!s.events.flush(std::chrono::seconds(2))) s.log->warn("run_end not acknowledged by every reader within 2 s");
  }
  return 0;
}

}  // namespace adaptarm::nodes
