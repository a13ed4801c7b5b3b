#include "adaptarm/nodes/node_support.hpp"

#include <csignal>
#include <cmath>
#include <ctime>

namespace adaptarm::nodes {
namespace {

std::atomic<bool> g_shutdown{false};

extern "C" void on_signal(int) { g_shutdown.store(true); }

}  // namespace

std::string readers_missing(std::string_view topic, int matched, int wanted, const StackSettings& stack) {
  std::string out = std::string(topic) + " " + std::to_string(matched) + " of " + std::to_string(wanted) + " readers";
  if (!stack.roster.empty()) out += " (roster: " + stack.roster.reader_roles(topic) + ")";
  return out;
}

transport::QosProfile stack_qos(std::string_view topic, const StackSettings& stack) {
  transport::QosProfile qos = transport::default_qos(topic, stack.mode, stack.control_period);
  const transport::TopicQosTraits& traits = transport::topic_qos_traits(topic);
  if (stack.mode == transport::ClockMode::kLockstep) {
    if (traits.role == transport::TopicRole::kLoop) qos.deadline_s = stack.lockstep_deadline_s;
    // One sample per step at lockstep speed: a reliable writer keeps only `depth` samples for
    // readers that have not acknowledged yet, so keep-last 1 would let a recorder that acks a
    // little late lose states the controller got. The loop itself pairs on seq, so depth does
    // not change what it uses; it never blocks on it (keep-last overwrites).
    if (traits.per_step()) {
      qos.reliability = transport::QosProfile::Reliability::kReliable;
      qos.depth = kLockstepHistoryDepth;
    }
  }
  return qos;
}

transport::QosProfile loop_reader_qos(std::string_view topic, const StackSettings& stack) {
  transport::QosProfile qos = stack_qos(topic, stack);
  if (stack.mode == transport::ClockMode::kLockstep &&
      (topic == transport::topics::kJointState || topic == transport::topics::kJointCommand)) {
    qos.reliability = transport::QosProfile::Reliability::kBestEffort;
  }
  return qos;
}

transport::QosProfile recorded_qos(std::string_view topic, const StackSettings& stack) {
  transport::QosProfile qos = stack_qos(topic, stack);
  if (stack.mode == transport::ClockMode::kLockstep && transport::topic_qos_traits(topic).per_step()) {
    qos.durability = transport::QosProfile::Durability::kTransientLocal;
  }
  return qos;
}

std::uint64_t step_stamp_ns(std::uint64_t seq, double period) {
  return static_cast<std::uint64_t>(std::llround(static_cast<double>(seq) * period * 1e9));
}

std::uint64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000000ull + static_cast<std::uint64_t>(ts.tv_nsec);
}

EventPublisher::EventPublisher(transport::Participant& participant, std::string source, const StackSettings& stack)
    : source_(std::move(source)),
      pub_(participant.create_publisher<msg::Event>(stack_qos(transport::topics::kEvent, stack))) {}

void EventPublisher::publish(msg::EventKind kind, std::uint64_t stamp_ns, const std::string& detail, int joint,
                             double value, double limit) {
  msg::Event e;
  e.stamp_ns = stamp_ns;
  e.seq = ++seq_;
  e.source = source_.substr(0, msg::kShortStringBound);
  e.kind = kind;
  e.joint = joint;
  e.value = value;
  e.limit = limit;
  e.detail = detail.substr(0, msg::kLongStringBound);
  (void)pub_->publish(e);  // an event that cannot be sent is not worth stopping the loop for
}

std::string_view to_string(msg::EventKind kind) {
  switch (kind) {
    case msg::EventKind::kRunStart: return "run_start";
    case msg::EventKind::kRunEnd: return "run_end";
    case msg::EventKind::kEstop: return "estop";
    case msg::EventKind::kEstopClear: return "estop_clear";
    case msg::EventKind::kSafeModeEnter: return "safe_mode_enter";
    case msg::EventKind::kSafeModeExit: return "safe_mode_exit";
    case msg::EventKind::kDeadlineMissed: return "deadline_missed";
    case msg::EventKind::kInvalidState: return "invalid_state";
    case msg::EventKind::kParamChanged: return "param_changed";
    case msg::EventKind::kError: return "error";
    case msg::EventKind::kInfo: return "info";
  }
  return "?";
}

bool RequestDeduper::first_time(std::uint64_t id) {
  if (id == 0) return true;
  for (std::uint64_t r : recent_) {
    if (r == id) return false;
  }
  if (recent_.size() < kCapacity) {
    recent_.push_back(id);
  } else {
    recent_[next_] = id;
    next_ = (next_ + 1) % kCapacity;
  }
  return true;
}

ParameterChannel::ParameterChannel(transport::Participant& participant, std::string target, const StackSettings& stack)
    : target_(std::move(target)),
      pub_(participant.create_publisher<msg::ParamEvent>(stack_qos(transport::topics::kParamEvent, stack))),
      sub_(participant.create_subscriber<msg::ParamRequest>(stack_qos(transport::topics::kParamRequest, stack))) {}

std::vector<msg::ParamRequest> ParameterChannel::take_requests() {
  std::vector<msg::ParamRequest> mine;
  for (msg::ParamRequest& r : sub_->take_all()) {
    if (r.target == target_ && dedupe_.first_time(r.request_id)) mine.push_back(std::move(r));
  }
  return mine;
}

void ParameterChannel::answer(std::uint64_t request_id, const std::string& name, const controller::ParameterResult& result,
                              std::uint64_t applied_at_seq, const std::vector<controller::ParameterValue>& current) {
  msg::ParamEvent ev;
  ev.request_id = request_id;
  ev.target = target_;
  ev.name = name.substr(0, msg::kNameStringBound);
  ev.accepted = result.ok;
  ev.reason = result.reason.substr(0, msg::kLongStringBound);
  ev.applied_at_seq = applied_at_seq;
  for (const auto& v : current) {
    if (ev.parameters.size() >= msg::kMaxParameters) break;
    std::vector<double> values = v.values;
    if (values.size() > msg::kMaxJoints) values.resize(msg::kMaxJoints);
    ev.parameters.push_back(
        {v.name.substr(0, msg::kNameStringBound), std::move(values), v.units.substr(0, msg::kShortStringBound)});
  }
  (void)pub_->publish(ev);  // an answer that cannot be sent is re-asked for by the client
}

void ShutdownFlag::install() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}
bool ShutdownFlag::requested() { return g_shutdown.load(); }
const std::atomic<bool>& ShutdownFlag::flag() { return g_shutdown; }
void ShutdownFlag::request() { g_shutdown.store(true); }

}  // namespace adaptarm::nodes
