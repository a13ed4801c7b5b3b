#include "adaptarm/nodes/node_support.hpp"

#include <spdlog/spdlog.h>

#include <optional>


namespace adaptarm::nodes {
namespace {
// Events a node can have queued while the writer thread is blocked: far more than a run makes in
// the seconds a dead reader takes to be noticed.
constexpr std::size_t kEventQueue = 256;
}  // namespace

EventPublisher::EventPublisher(transport::Participant& participant, std::string source, const StackSettings& stack)
    : source_(std::move(source)),
      pub_(participant.create_publisher<msg::Event>(stack_qos(transport::topics::kEvent, stack))),
      queue_(kEventQueue, [](msg::Event& e) { transport::reserve_to_bounds(e); }),
      writer_([this] { write_queued(); }) {}

EventPublisher::~EventPublisher() {
  stop_.store(true);
  queue_.wake();
  writer_.join();
}

void EventPublisher::publish(msg::EventKind kind, std::uint64_t stamp_ns, const std::string& detail, int joint,
                             double value, double limit) {
  msg::Event* e = queue_.producer_slot();
  ++seq_;  // a dropped event leaves its gap in the sequence
  if (!e) {
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  e->stamp_ns = stamp_ns;
  e->seq = seq_;
  e->source.assign(source_, 0, msg::kShortStringBound);
  e->kind = kind;
  e->joint = joint;
  e->value = value;
  e->limit = limit;
  e->detail.assign(detail, 0, msg::kLongStringBound);
  queue_.commit();
}

void EventPublisher::write_queued() {
  std::uint64_t reported_drops = 0;
  std::optional<std::chrono::steady_clock::time_point> give_up;  // set at stop
  for (;;) {
    // Woken by each commit and by the destructor's wake(): no periodic wake-up (with
    // --rt-priority this thread is SCHED_FIFO beside the middleware's).
    queue_.wait_for(std::chrono::hours(1));
    if (stop_.load() && !give_up) give_up = std::chrono::steady_clock::now() + kStopFlush;
    while (msg::Event* e = queue_.front()) {
      // A node that stops writes what it queued, unless a blocked writer would hold it for long.
      if (!give_up || std::chrono::steady_clock::now() < *give_up) {
        (void)pub_->publish(*e);  // an event that cannot be sent is not worth stopping for
      }
      queue_.pop();  // after the write: flush() waits for an empty queue
    }
    const std::uint64_t drops = dropped_.load(std::memory_order_relaxed);
    if (drops != reported_drops) {
      spdlog::warn("{}: {} events dropped: the event writer was blocked (a reader that stopped acknowledging)",
                   source_, drops - reported_drops);
      reported_drops = drops;
    }
    if (stop_.load()) return;  // after writing what was queued
  }
}

bool EventPublisher::flush(std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (!queue_.empty()) {
    if (std::chrono::steady_clock::now() >= until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - std::chrono::steady_clock::now());
  return pub_->wait_for_acknowledgments(std::max(left, std::chrono::milliseconds(0)));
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

}  // namespace adaptarm::nodes
