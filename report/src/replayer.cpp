#include "adaptarm/report/replayer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <thread>

#include "adaptarm/recorder/recording_metadata.hpp"
#include "recorded_layouts.hpp"

namespace adaptarm::report {
namespace {

/// Longest single sleep, so a set stop flag is seen within this much wall time.
constexpr std::int64_t kMaxSleepSliceNs = 100'000'000;

/// Thrown from inside read_messages() to end a pass when stop is set.
struct ReplayStopped {};

/// The SPEC §4 suffix `topic` ends with ("adaptarm/joint_state" → "joint_state"), or "".
std::string suffix_of(const std::string& topic) {
  for (const auto& [suffix, type] : stack::recordable_topics()) {
    if (topic == suffix) return suffix;
    if (topic.size() > suffix.size() && topic.compare(topic.size() - suffix.size(), suffix.size(), suffix) == 0 &&
        topic[topic.size() - suffix.size() - 1] == '/') {
      return suffix;
    }
  }
  return "";
}

std::string idl_type_of(const std::string& suffix) {
  for (const auto& [s, type] : stack::recordable_topics()) {
    if (s == suffix) return "adaptarm::msg::" + type;
  }
  return "";
}

bool selected(const ReplayOptions& options, const std::string& recorded_topic, const std::string& suffix) {
  if (options.topics.empty()) return true;
  return std::any_of(options.topics.begin(), options.topics.end(),
                     [&](const std::string& t) { return t == recorded_topic || t == suffix; });
}

}  // namespace

transport::QosProfile replay_qos(const recorder::Channel& channel, const std::string& suffix,
                                 const stack::StackSettings& stack, bool* recorded) {
  std::optional<transport::QosProfile> offered;
  try {
    offered = recorder::offered_qos_of(channel.metadata);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("channel '" + channel.topic + "': " + e.what());
  }
  if (recorded != nullptr) *recorded = offered.has_value();
  transport::QosProfile qos = offered ? *offered : stack::stack_qos(suffix, stack);
  qos.reliability = transport::QosProfile::Reliability::kReliable;
  qos.durability = transport::QosProfile::Durability::kTransientLocal;
  qos.depth = std::max(qos.depth, kReplayMinDepth);
  return qos;
}

std::int64_t SteadyReplayClock::now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void SteadyReplayClock::sleep_until_ns(std::int64_t deadline_ns) {
  std::this_thread::sleep_until(std::chrono::steady_clock::time_point(std::chrono::nanoseconds(deadline_ns)));
}

Replayer::Replayer(const recorder::McapReader& reader, transport::Participant& participant,
                   const stack::StackSettings& stack, ReplayOptions options, ReplayClock& clock)
    : reader_(reader), options_(std::move(options)), clock_(clock) {
  if (!(options_.rate > 0) || !std::isfinite(options_.rate)) {
    throw std::invalid_argument("replay rate must be a finite number > 0, got " + std::to_string(options_.rate));
  }
  if (!(options_.start_offset_s >= 0) || !std::isfinite(options_.start_offset_s)) {
    throw std::invalid_argument("replay start offset must be >= 0 s, got " + std::to_string(options_.start_offset_s));
  }
  // Which channels, and the log-time span of the whole recording.
  std::uint16_t max_id = 0;
  for (const auto& [id, channel] : reader_.channels()) max_id = std::max(max_id, id);
  publisher_of_channel_.assign(static_cast<std::size_t>(max_id) + 1, -1);
  std::vector<bool> filter_used(options_.topics.size(), false);
  RecordedLayouts layouts;
  for (const auto& [id, channel] : reader_.channels()) {
    const std::string suffix = suffix_of(channel.topic);
    const auto schema = reader_.schemas().find(channel.schema_id);
    const std::string type = schema != reader_.schemas().end() ? schema->second.name : "";
    if (suffix.empty()) {
      skipped_.push_back(channel.topic + ": not an adaptarm topic");
      continue;
    }
    if (type != idl_type_of(suffix)) {
      skipped_.push_back(channel.topic + ": schema '" + type + "' is not " + idl_type_of(suffix));
      continue;
    }
    for (std::size_t i = 0; i < options_.topics.size(); ++i) {
      if (options_.topics[i] == channel.topic || options_.topics[i] == suffix) filter_used[i] = true;
    }
    if (!selected(options_, channel.topic, suffix)) continue;
    publisher_of_channel_[id] = static_cast<int>(topics_.size());
    ReplayTopic topic{channel.topic, suffix, type, 0, {}, false, {}};
    topic.qos = replay_qos(channel, suffix, stack, &topic.qos_recorded);
    topic.absent_fields = layouts.absent_in(schema->second);
    publishers_.push_back(participant.create_raw_publisher(suffix, type, topic.qos));
    topics_.push_back(std::move(topic));
  }
  for (std::size_t i = 0; i < options_.topics.size(); ++i) {
    if (filter_used[i]) continue;
    std::string recorded;
    for (const auto& [id, channel] : reader_.channels()) recorded += (recorded.empty() ? "" : ", ") + channel.topic;
    throw std::invalid_argument("--topics: '" + options_.topics[i] + "' matches no replayable recorded topic (recorded: " +
                                (recorded.empty() ? "none" : recorded) + ")");
  }

  std::uint64_t first = std::numeric_limits<std::uint64_t>::max(), last = 0;
  reader_.read_messages({}, [&](const recorder::MessageView& m) {
    first = std::min(first, m.log_time);
    last = std::max(last, m.log_time);
  });
  if (first > last) return;  // an empty recording: run() publishes nothing
  const auto offset_ns = static_cast<std::uint64_t>(std::llround(options_.start_offset_s * 1e9));
  if (offset_ns > last - first) {
    throw std::invalid_argument("replay start offset " + std::to_string(options_.start_offset_s) +
                                " s is past the end of the recording (" + std::to_string((last - first) / 1e9) + " s)");
  }
  window_start_ = first + offset_ns;
  window_end_ = last;
  duration_s_ = static_cast<double>(last - first) / 1e9;
  recorder::MessageFilter filter;
  filter.start_time = window_start_;
  for (const ReplayTopic& t : topics_) filter.topics.push_back(t.recorded_topic);
  if (topics_.empty()) return;
  reader_.read_messages(filter, [&](const recorder::MessageView& m) {
    ++topics_[static_cast<std::size_t>(publisher_of_channel_[m.channel.id])].messages;
    ++per_loop_;
  });
}

Replayer::~Replayer() = default;

std::vector<std::string> Replayer::wait_for_readers(std::chrono::milliseconds timeout, const std::atomic<bool>& stop) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::vector<std::string> unmatched;
  for (const auto& publisher : publishers_) {
    bool matched = false;
    while (!matched && !stop.load()) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) break;
      matched = publisher->wait_for_matched(1, std::min(left, std::chrono::milliseconds(100)));
    }
    if (!matched) unmatched.push_back(publisher->topic_name());
  }
  return unmatched;
}

bool Replayer::flush(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  bool all = true;
  for (const auto& publisher : publishers_) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    all = publisher->wait_for_acknowledgments(std::max(left, std::chrono::milliseconds(0))) && all;
  }
  return all;
}

std::uint64_t Replayer::run(const std::atomic<bool>& stop, const std::function<void(const ReplayProgress&)>& on_progress) {
  if (per_loop_ == 0) return 0;  // nothing selected: also keeps --loop from spinning
  recorder::MessageFilter filter;
  filter.start_time = window_start_;
  filter.end_time = window_end_;
  for (const ReplayTopic& t : topics_) filter.topics.push_back(t.recorded_topic);
  ReplayProgress progress;
  progress.per_loop = per_loop_;
  progress.duration_s = duration_s_;
  const std::uint64_t first_log = window_start_ - static_cast<std::uint64_t>(std::llround(options_.start_offset_s * 1e9));
  std::vector<bool> first_sent(topics_.size(), false);
  std::vector<std::uint8_t> upgraded;  // a sample of an older layout in today's
  try {
    for (int pass = 0; pass == 0 || options_.loop; ++pass) {
      progress.loop = pass;
      const std::int64_t pass_start_ns = clock_.now_ns();
      reader_.read_messages(filter, [&](const recorder::MessageView& m) {
        const auto due_ns = pass_start_ns + static_cast<std::int64_t>(std::llround(
                                                static_cast<double>(m.log_time - window_start_) / options_.rate));
        for (std::int64_t now = clock_.now_ns(); now < due_ns; now = clock_.now_ns()) {
          if (stop.load()) throw ReplayStopped{};
          clock_.sleep_until_ns(std::min(due_ns, now + kMaxSleepSliceNs));
        }
        if (stop.load()) throw ReplayStopped{};
        const auto index = static_cast<std::size_t>(publisher_of_channel_[m.channel.id]);
        transport::RawPublisher& publisher = *publishers_[index];
        const transport::AbsentFields& absent = topics_[index].absent_fields;
        if (!absent.empty()) {
          if (auto s = transport::cdr_upgrade(topics_[index].type_name, absent, m.data, m.size, upgraded); !s) {
            throw std::runtime_error("replay: " + topics_[index].recorded_topic + ": recorded sample does not decode: " +
                                     s.message());
          }
        }
        const transport::Status status =
            absent.empty() ? publisher.publish(m.data, m.size) : publisher.publish(upgraded.data(), upgraded.size());
        if (!status) throw std::runtime_error("replay: " + publisher.topic_name() + ": sample refused: " + status.message());
        if (options_.first_ack_timeout_s > 0 && pass == 0 && !first_sent[index]) {
          first_sent[index] = true;
          publisher.wait_for_acknowledgments(
              std::chrono::milliseconds(std::llround(options_.first_ack_timeout_s * 1e3)));
        }
        ++progress.published;
        progress.log_time_s = static_cast<double>(m.log_time - first_log) / 1e9;
        if (on_progress) on_progress(progress);
      });
      if (stop.load()) break;
    }
  } catch (const ReplayStopped&) {
  }
  return progress.published;
}

}  // namespace adaptarm::report
