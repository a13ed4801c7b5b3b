#include "adaptarm/nodes/node_support.hpp"

namespace adaptarm::nodes {

StartWait::StartWait(const stack::StackSettings& stack, spdlog::logger& log, Clock::time_point started)
    : start_timeout_s_(stack.start_timeout_s),
      left_s_(stack.start_timeout_s - stack.start_spent_s),
      rediscover_after_s_(stack.rediscover_after_s),
      log_(log),
      started_(started),
      reported_(started_) {}

StartWait::Due StartWait::next_due(bool peers_missing, Clock::time_point now) const {
  const auto waited = now - started_;
  if (start_timeout_s_ > 0 && waited > std::chrono::duration<double>(left_s_)) return Due::kTimedOut;
  if (peers_missing && rediscover_after_s_ > 0 && waited > std::chrono::duration<double>(rediscover_after_s_)) {
    return Due::kRediscover;
  }
  return now - reported_ > kReportPeriod ? Due::kReport : Due::kNothing;
}

std::optional<int> StartWait::report(Due due, const std::string& missing, Clock::time_point now) {
  switch (due) {
    case Due::kTimedOut:
      log_.error("the stack did not assemble within {} s (--start-timeout): {}", start_timeout_s_, missing);
      return stack::kStartTimeoutExitCode;
    case Due::kRediscover:
      log_.warn("secure discovery incomplete after {} s: {}", rediscover_after_s_, missing);
      return stack::kRecreateParticipant;
    case Due::kReport:
      log_.info("waiting: {}", missing);
      reported_ = now;
      break;
    case Due::kNothing:
      break;
  }
  return std::nullopt;
}

EventPublisher::EventPublisher(transport::Participant& participant, std::string source, const stack::StackSettings& stack)
    : source_(std::move(source)),
      pub_(participant.create_publisher<msg::Event>(stack::stack_qos(transport::topics::kEvent, stack)), kQueueCapacity) {}

void EventPublisher::publish(msg::EventKind kind, std::uint64_t stamp_ns, const std::string& detail, int joint,
                             double value, double limit) {
  // A full queue drops the event (counted, and its gap in the sequence shows): the loop is not
  // stopped for one.
  const std::uint64_t seq = seq_.fetch_add(1) + 1;
  (void)pub_.publish_with([&](msg::Event& e) {
    e.stamp_ns = stamp_ns;
    e.seq = seq;
    e.source.assign(source_, 0, msg::kShortStringBound);
    e.kind = kind;
    e.joint = joint;
    e.value = value;
    e.limit = limit;
    e.detail.assign(detail, 0, msg::kLongStringBound);
  });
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

ParameterChannel::ParameterChannel(transport::Participant& participant, std::string target, const stack::StackSettings& stack)
    : target_(std::move(target)),
      pub_(participant.create_publisher<msg::ParamEvent>(stack::stack_qos(transport::topics::kParamEvent, stack))),
      sub_(participant.create_subscriber<msg::ParamRequest>(stack::stack_qos(transport::topics::kParamRequest, stack))) {}

std::vector<msg::ParamRequest> ParameterChannel::take_requests() {
  std::vector<msg::ParamRequest> mine;
  for (msg::ParamRequest& r : sub_->take_all()) {
    if (r.target == target_ && dedupe_.first_time(r.request_id)) mine.push_back(std::move(r));
  }
  return mine;
}

void ParameterChannel::answer(std::uint64_t request_id, const std::string& name, const common::ParameterResult& result,
                              std::uint64_t applied_at_seq, const std::vector<common::ParameterValue>& current) {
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

void ParameterChannel::apply_requests(common::ParameterRegistry& registry, std::uint64_t seq, spdlog::logger& log) {
  for (const msg::ParamRequest& r : take_requests()) {
    const common::ParameterResult result = registry.set(r.name, r.values);
    if (result) {
      log.info("parameter {} = {} applied at step {}", r.name, common::format_values(r.values), seq);
    } else {
      log.warn("parameter request {} refused: {}", r.request_id, result.reason);
    }
    answer(r.request_id, r.name, result, seq, registry.values());
  }
}

NodeChannels::NodeChannels(transport::Participant& participant, std::string name, const stack::StackSettings& stack,
                           EventInput input)
    : name_(std::move(name)),
      mode_(stack.mode),
      period_(stack.control_period),
      events_(participant, name_, stack),
      params_(participant, name_, stack) {
  if (input == EventInput::kRead) {
    event_sub_ = participant.create_subscriber<msg::Event>(stack::stack_qos(transport::topics::kEvent, stack));
  }
}

std::uint64_t NodeChannels::stamp(std::uint64_t seq) const {
  return mode_ == transport::ClockMode::kLockstep ? stack::step_stamp_ns(seq, period_) : stack::monotonic_ns();
}

bool NodeChannels::wait_for_events(std::chrono::milliseconds timeout) {
  return event_sub_ && event_sub_->wait_for_data(timeout);
}

void NodeChannels::keep(const msg::Event& e, spdlog::logger& log) {
  switch (e.kind) {
    case msg::EventKind::kRunEnd:
      run_ended_ = true;
      break;
    case msg::EventKind::kEstop:
      if (!estop_) log.warn("e-stop from {}: {}", e.source, e.detail);
      estop_ = true;
      break;
    case msg::EventKind::kEstopClear:
      if (estop_) log.info("e-stop cleared by {}", e.source);
      estop_ = false;
      break;
    default:
      break;
  }
}

}  // namespace adaptarm::nodes
