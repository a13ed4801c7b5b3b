#include "adaptarm/nodes/recorder_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstring>
#include <thread>
#include <mutex>
#include <unordered_map>

#include "adaptarm/recorder/topic_schemas.hpp"
#include "adaptarm/transport/cdr.hpp"

namespace adaptarm::nodes {
namespace {

using Clock = std::chrono::steady_clock;

// Types whose CDR body starts with stamp_ns (u64) then seq (u64): seq sits at bytes 12..20 of
// the sample (after the 4-byte encapsulation header and the 8-byte stamp).
bool has_leading_seq(const std::string& type) {
  return type == "JointState" || type == "JointCommand" || type == "ControllerStatus" || type == "PlantTruth" ||
         type == "Event";
}

std::uint64_t read_u64_le(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

}  // namespace

const std::vector<std::pair<std::string, std::string>>& recordable_topics() {
  using namespace transport::topics;
  static const std::vector<std::pair<std::string, std::string>> topics = {
      {std::string(kJointState), "JointState"},         {std::string(kJointCommand), "JointCommand"},
      {std::string(kControllerStatus), "ControllerStatus"}, {std::string(kPlantTruth), "PlantTruth"},
      {std::string(kParamRequest), "ParamRequest"},     {std::string(kParamEvent), "ParamEvent"},
      {std::string(kDisturbance), "Disturbance"},       {std::string(kEvent), "Event"}};
  return topics;
}

struct RecorderNode::Impl {
  RecorderNodeConfig cfg;
  transport::Participant& participant;
  recorder::Recording recording;
  std::shared_ptr<spdlog::logger> log;
  std::vector<std::unique_ptr<transport::RawSubscriber>> subs;
  std::mutex counter_mutex;
  std::unordered_map<std::string, std::uint64_t> receive_counters;  // topics without a seq field
  std::atomic<bool> run_ended{false};
  std::atomic<std::uint64_t> received{0};

  Impl(RecorderNodeConfig c, transport::Participant& p)
      : cfg(std::move(c)), participant(p), recording(cfg.path, cfg.options), log(spdlog::default_logger()->clone(cfg.name)) {
    const auto now_ns = static_cast<std::uint64_t>(
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count());
    for (const AttachedFile& f : cfg.run.files) {
      if (auto st = recording.add_attachment(f.name, f.media_type, f.data, now_ns); !st) throw std::runtime_error(st.message());
    }
    if (auto st = recording.add_metadata(kRunMetadataName, cfg.run.metadata); !st) throw std::runtime_error(st.message());
    for (const auto& [suffix, type] : recordable_topics()) {
      if (!cfg.topics.empty() && std::find(cfg.topics.begin(), cfg.topics.end(), suffix) == cfg.topics.end()) continue;
      const std::string topic = p.topic_name(suffix);
      // What the stack's writers of this topic offer (they use recorded_qos too).
      recording.add_topic(topic, type, std::string(recorder::adaptarm_idl_text()),
                          channel_metadata(recorded_qos(suffix, cfg.stack), "adaptarm::msg::" + type));
      transport::RawCallbacks callbacks;
      const bool leading_seq = has_leading_seq(type);
      const bool is_event = suffix == transport::topics::kEvent;
      callbacks.on_sample = [this, topic, leading_seq, is_event](const transport::RawSample& s) {
        std::uint64_t seq = 0;
        if (leading_seq && s.size >= 20) {
          seq = read_u64_le(s.data + 12);
        } else {
          std::lock_guard<std::mutex> lock(counter_mutex);
          seq = ++receive_counters[topic];
        }
        (void)recording.on_message(topic, seq, static_cast<std::uint64_t>(s.reception_timestamp_ns),
                                   static_cast<std::uint64_t>(s.source_timestamp_ns), s.data, s.size);
        received.fetch_add(1);
        if (is_event) {
          msg::Event e;
          if (transport::cdr_decode(s.data, s.size, e) && e.kind == msg::EventKind::kRunEnd) run_ended = true;
        }
      };
      transport::QosProfile qos = recorded_qos(suffix, cfg.stack);
      qos.deadline_s.reset();  // the recorder only listens; the loop's deadlines are not its business
      subs.push_back(p.create_raw_subscriber(suffix, "adaptarm::msg::" + type, qos, std::move(callbacks)));
    }
  }
};

RecorderNode::RecorderNode(RecorderNodeConfig config, transport::Participant& participant)
    : impl_(std::make_unique<Impl>(std::move(config), participant)) {}
RecorderNode::~RecorderNode() = default;
recorder::RecordingStats RecorderNode::stats() const { return impl_->recording.stats(); }

int RecorderNode::run(const std::atomic<bool>& stop) {
  Impl& s = *impl_;
  s.log->info("recording {} topics to {}", s.subs.size(), s.cfg.path);
  auto last_change = Clock::now();
  std::uint64_t last_count = 0;
  while (!stop) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));  // housekeeping tick, not a data wait
    (void)s.recording.close_chunk_if_older(static_cast<std::uint64_t>(
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count()));
    const std::uint64_t n = s.received.load();
    if (n != last_count) {
      last_count = n;
      last_change = Clock::now();
    }
    // After run_end, keep listening until the topics fall quiet: samples of other topics
    // published before run_end may still be in flight (no ordering across topics).
    if (s.cfg.stop_on_run_end && s.run_ended && Clock::now() - last_change > std::chrono::milliseconds(300)) break;
  }
  s.subs.clear();  // no callback runs after this
  const auto result = s.recording.close();
  const auto st = s.recording.stats();
  for (const auto& t : st.topics) {
    s.log->info("{}: {} messages, {} missing, {} reordered, {} bytes", t.topic, t.count, t.missing, t.reordered, t.bytes);
  }
  if (!result) {
    s.log->error("closing {}: {}", s.cfg.path, result.message());
    return 1;
  }
  s.log->info("wrote {} ({} bytes, {} chunks)", s.cfg.path, st.file_bytes, st.chunks);
  return 0;
}

}  // namespace adaptarm::nodes
