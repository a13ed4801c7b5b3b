#include "adaptarm/nodes/recorder_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <mutex>
#include <optional>
#include <thread>
#include <unordered_map>

#include "adaptarm/frames/frame_messages.hpp"
#include "adaptarm/recorder/topic_schemas.hpp"
#include "adaptarm/transport/cdr.hpp"

namespace adaptarm::nodes {
namespace {

using Clock = std::chrono::steady_clock;

std::uint64_t read_u64_le(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

std::uint64_t wall_ns() {
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count());
}

/// Samples on their way from the DDS callbacks to the writer thread, which compresses and writes
/// them: the callback only copies. Bounded: when full, a sample is dropped and counted rather
/// than the middleware blocked. Buffers are recycled, so a warm queue does not allocate.
class SampleQueue {
 public:
  struct Sample {
    std::size_t topic = 0;  // index into the recorder's topic names
    std::uint64_t seq = 0, receive_ns = 0, publish_ns = 0;
    std::vector<std::uint8_t> bytes;
  };

  explicit SampleQueue(std::size_t capacity) : capacity_(capacity) {}

  void push(std::size_t topic, std::uint64_t seq, std::uint64_t receive_ns, std::uint64_t publish_ns,
            const std::uint8_t* data, std::size_t size) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (ready_.size() >= capacity_) {
        ++dropped_;
        return;
      }
      Sample& s = ready_.emplace_back();
      if (!spare_.empty()) {
        s.bytes = std::move(spare_.back());
        spare_.pop_back();
      }
      s.topic = topic;
      s.seq = seq;
      s.receive_ns = receive_ns;
      s.publish_ns = publish_ns;
      s.bytes.assign(data, data + size);
    }
    ready_cv_.notify_one();
  }

  /// Waits up to `timeout` for samples, then hands over every queued one (`out` is replaced).
  void take_all(std::deque<Sample>& out, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    ready_cv_.wait_for(lock, timeout, [&] { return !ready_.empty(); });
    for (Sample& done : out) spare_.push_back(std::move(done.bytes));
    out.clear();
    std::swap(out, ready_);
  }

  std::uint64_t dropped() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return dropped_;
  }

 private:
  const std::size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable ready_cv_;
  std::deque<Sample> ready_;
  std::vector<std::vector<std::uint8_t>> spare_;
  std::uint64_t dropped_ = 0;
};

// ~10 s of lockstep steps of all per-step topics: the writer thread only falls that far behind
// when the disk or the core is gone.
constexpr std::size_t kQueueCapacity = 1 << 16;
// After run_end: stop once every topic was quiet this long and the run's last state is in...
constexpr auto kQuietAfterRunEnd = std::chrono::milliseconds(300);
// ...or, short of it, once nothing at all arrived for this long (a writer that left).
constexpr auto kStalledAfterRunEnd = std::chrono::seconds(3);

}  // namespace

struct RecorderNode::Impl {
  RecorderNodeConfig cfg;
  transport::Participant& participant;
  recorder::Recording recording;
  std::shared_ptr<spdlog::logger> log;
  std::vector<std::unique_ptr<transport::RawSubscriber>> subs;
  std::vector<std::string> topic_names;  // indexed by SampleQueue::Sample::topic
  SampleQueue queue{kQueueCapacity};
  std::atomic<bool> writer_done{false};
  std::thread writer;  // started last, joined in run()
  std::mutex counter_mutex;
  std::unordered_map<std::string, std::uint64_t> receive_counters;  // topics without a seq field
  std::atomic<bool> run_ended{false};
  std::atomic<std::uint64_t> run_last_seq{0};   // run_end's value: the run's last state
  std::atomic<std::uint64_t> newest_state{0};   // highest joint_state seq received
  bool records_states = false;
  std::atomic<std::uint64_t> received{0};
  // Writer thread only: the joint_state topic's index and the tf computed from its samples.
  std::size_t state_topic = SIZE_MAX;
  std::string frames_topic;
  msg::JointState frames_state;
  Eigen::VectorXd frames_q;
  std::vector<frames::FrameTransform> frames_transforms;
  std::vector<std::uint8_t> frames_payload;
  std::optional<std::uint64_t> frames_last_seq;
  std::uint64_t frames_next_ns = 0;

  Impl(RecorderNodeConfig c, transport::Participant& p)
      : cfg(std::move(c)), participant(p), recording(cfg.path, cfg.options), log(spdlog::default_logger()->clone(cfg.name)) {
    const auto now_ns = static_cast<std::uint64_t>(
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count());
    for (const recorder::AttachedFile& f : cfg.run.files) {
      if (auto st = recording.add_attachment(f.name, f.media_type, f.data, now_ns); !st) throw std::runtime_error(st.message());
    }
    if (auto st = recording.add_metadata(recorder::kRunMetadataName, cfg.run.metadata); !st) throw std::runtime_error(st.message());
    for (const auto& [suffix, type] : stack::recordable_topics()) {
      if (!cfg.topics.empty() && std::find(cfg.topics.begin(), cfg.topics.end(), suffix) == cfg.topics.end()) continue;
      const std::string topic = p.topic_name(suffix);
      // What the stack's writers of this topic offer (they use stack::recorded_qos too).
      recording.add_topic(topic, type, std::string(recorder::adaptarm_idl_text()),
                          recorder::channel_metadata(stack::recorded_qos(suffix, cfg.stack), "adaptarm::msg::" + type));
      const std::size_t topic_index = topic_names.size();
      topic_names.push_back(topic);
      transport::RawCallbacks callbacks;
      // The index seq without decoding: the sample's own seq where the type has one at a fixed
      // offset, else a per-topic receive counter.
      const std::optional<std::size_t> seq_at = transport::cdr_seq_offset("adaptarm::msg::" + type);
      const bool is_event = suffix == transport::topics::kEvent;
      const bool is_state = suffix == transport::topics::kJointState;
      records_states = records_states || is_state;
      callbacks.on_sample = [this, topic, topic_index, seq_at, is_event, is_state](const transport::RawSample& s) {
        std::uint64_t seq = 0;
        if (seq_at && s.size >= *seq_at + sizeof(std::uint64_t)) {
          seq = read_u64_le(s.data + *seq_at);
        } else {
          std::lock_guard<std::mutex> lock(counter_mutex);
          seq = ++receive_counters[topic];
        }
        queue.push(topic_index, seq, static_cast<std::uint64_t>(s.reception_timestamp_ns),
                   static_cast<std::uint64_t>(s.source_timestamp_ns), s.data, s.size);
        received.fetch_add(1);
        if (is_state) {
          std::uint64_t newest = newest_state.load();
          while (seq > newest && !newest_state.compare_exchange_weak(newest, seq)) {
          }
        }
        if (is_event) {
          msg::Event e;
          if (transport::cdr_decode(s.data, s.size, e) && e.kind == msg::EventKind::kRunEnd) {
            run_last_seq = e.value > 0 ? static_cast<std::uint64_t>(e.value) : 0;
            run_ended = true;
          }
        }
      };
      transport::QosProfile qos = stack::recorded_qos(suffix, cfg.stack);
      qos.deadline_s.reset();  // the recorder only listens; the loop's deadlines are not its business
      subs.push_back(p.create_raw_subscriber(suffix, "adaptarm::msg::" + type, qos, std::move(callbacks)));
    }
    if (cfg.frames) add_frame_channels(now_ns);
    writer = std::thread([this] { write_samples(); });
  }

  // The viewer channels are derived, not DDS topics: the description now, tf per joint_state.
  void add_frame_channels(std::uint64_t now_ns) {
    const std::string description_topic = participant.topic_name(frames::kRobotDescriptionTopic);
    recording.add_topic(description_topic, frames::kRobotDescriptionSchemaName,
                        std::string(frames::robot_description_idl()), {});
    frames::encode_robot_description(cfg.frames->robot_description(), frames_payload);
    if (auto st = recording.on_message(description_topic, 1, now_ns, now_ns, frames_payload.data(), frames_payload.size()); !st) {
      throw std::runtime_error(st.message());
    }
    const auto state = std::find(topic_names.begin(), topic_names.end(), participant.topic_name(transport::topics::kJointState));
    if (state == topic_names.end()) return;  // --topics without joint_state: no tf either
    state_topic = static_cast<std::size_t>(state - topic_names.begin());
    frames_topic = participant.topic_name(frames::kFrameTransformsTopic);
    recording.add_topic(frames_topic, frames::kFrameTransformsSchemaName, std::string(frames::frame_transforms_idl()), {});
    frames_q = Eigen::VectorXd::Zero(cfg.frames->dof());
  }

  void record_frames(const SampleQueue::Sample& s) {
    if (frames_last_seq && s.seq <= *frames_last_seq) return;  // a re-send of a state already framed
    if (!transport::cdr_decode(s.bytes.data(), s.bytes.size(), frames_state) ||
        static_cast<int>(frames_state.q.size()) != frames_q.size() || frames_state.stamp_ns < frames_next_ns) {
      return;
    }
    frames_last_seq = s.seq;
    frames_next_ns = frames_state.stamp_ns + static_cast<std::uint64_t>(std::llround(cfg.frames_period_s * 1e9));
    for (int i = 0; i < frames_q.size(); ++i) frames_q[i] = frames_state.q[static_cast<std::size_t>(i)];
    cfg.frames->transforms(frames_q, frames_transforms);
    frames::encode_frame_transforms(frames_state.stamp_ns, frames_transforms, frames_payload);
    (void)recording.on_message(frames_topic, s.seq, s.receive_ns, s.publish_ns, frames_payload.data(), frames_payload.size());
  }

  ~Impl() {
    subs.clear();  // no callback into the queue after this
    stop_writer();
  }

  // The writer thread: records what the callbacks queued (compression happens here), and closes
  // a chunk that got old so a quiet topic's samples reach the file.
  void write_samples() {
    std::deque<SampleQueue::Sample> batch;
    for (;;) {
      const bool last = writer_done.load();  // one more round after the stop: drains the queue
      queue.take_all(batch, std::chrono::milliseconds(50));
      for (const auto& s : batch) {
        (void)recording.on_message(topic_names[s.topic], s.seq, s.receive_ns, s.publish_ns, s.bytes.data(),
                                   s.bytes.size());
        if (s.topic == state_topic) record_frames(s);
      }
      (void)recording.close_chunk_if_older(wall_ns());
      if (last && batch.empty()) return;
    }
  }

  void stop_writer() {
    writer_done = true;
    if (writer.joinable()) writer.join();
  }
};

RecorderNode::RecorderNode(RecorderNodeConfig config, transport::Participant& participant)
    : impl_(std::make_unique<Impl>(std::move(config), participant)) {}
RecorderNode::~RecorderNode() = default;
recorder::RecordingStats RecorderNode::stats() const {
  recorder::RecordingStats st = impl_->recording.stats();
  if (const std::uint64_t full = impl_->queue.dropped(); full > 0) {
    st.dropped += full;
    if (st.first_error.empty()) st.first_error = "recorder queue full: " + std::to_string(full) + " samples dropped";
  }
  return st;
}

int RecorderNode::run(const std::atomic<bool>& stop) {
  Impl& s = *impl_;
  s.log->info("recording {} topics to {}", s.subs.size(), s.cfg.path);
  auto last_change = Clock::now();
  std::uint64_t last_count = 0;
  while (!stop) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));  // run-end check tick, not a data wait
    const std::uint64_t n = s.received.load();
    if (n != last_count) {
      last_count = n;
      last_change = Clock::now();
    }
    // After run_end, keep listening until the topics fall quiet: samples of other topics
    // published before run_end may still be in flight (no ordering across topics). A reader
    // still behind the run's last state (it lost samples and waits for their repair, or it is
    // slower than a lockstep loop) goes on while samples keep coming.
    if (s.cfg.stop_on_run_end && s.run_ended) {
      const auto quiet = Clock::now() - last_change;
      const bool whole_run = !s.records_states || s.newest_state >= s.run_last_seq;
      if (quiet > kQuietAfterRunEnd && whole_run) break;
      if (quiet > kStalledAfterRunEnd) {
        s.log->warn("run ended at state {}, but the recording has states only up to {}: nothing arrived for {} s",
                    s.run_last_seq.load(), s.newest_state.load(),
                    std::chrono::duration_cast<std::chrono::seconds>(kStalledAfterRunEnd).count());
        break;
      }
    }
  }
  s.subs.clear();  // no callback runs after this
  s.stop_writer();  // after it drained the queue
  const auto result = s.recording.close();
  const auto st = stats();
  for (const auto& t : st.topics) {
    s.log->info("{}: {} messages, {} missing, {} reordered, {} bytes", t.topic, t.count, t.missing, t.reordered, t.bytes);
  }
  if (!result) {
    s.log->error("closing {}: {}", s.cfg.path, result.message());
    return 1;
  }
  if (st.dropped > 0) s.log->warn("{} samples dropped: {}", st.dropped, st.first_error);
  s.log->info("wrote {} ({} bytes, {} chunks)", s.cfg.path, st.file_bytes, st.chunks);
  return 0;
}

}  // namespace adaptarm::nodes
