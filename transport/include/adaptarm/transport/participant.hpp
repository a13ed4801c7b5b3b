#pragma once
// Vendor-neutral DDS participant, typed publishers/subscribers and raw-bytes endpoints.
// Backends: in-memory (always), Fast DDS and Cyclone DDS (when built); chosen at run time by
// make_participant(). No vendor header is reachable from here.
//
// Threading: subscriber callbacks run on a middleware thread (the publishing thread for the
// in-memory backend, the deadline watchdog thread for deadline misses). The callbacks of one
// subscriber never run concurrently. Publishers and subscribers must be destroyed before the
// participant that created them; after a subscriber's destructor returns, none of its callbacks run.

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "adaptarm/transport/cdr.hpp"
#include "adaptarm/transport/messages.hpp"
#include "adaptarm/transport/qos.hpp"
#include "adaptarm/transport/status.hpp"

namespace adaptarm::transport {

enum class Vendor { kInMemory, kFastDds, kCycloneDds };

/// "inmemory" | "fastdds" | "cyclonedds" (also accepted: "memory", "fast", "cyclone");
/// throws std::invalid_argument naming the bad value.
Vendor vendor_from_string(std::string_view name);
/// Canonical name: "inmemory", "fastdds", "cyclonedds".
std::string_view to_string(Vendor vendor);
/// Vendors whose backend is registered in this process (in-memory always first).
std::vector<Vendor> available_vendors();
/// Environment ADAPTARM_DDS if set (throws if it names an unknown vendor), else the first
/// registered DDS backend (Fast DDS, then Cyclone DDS), else in-memory.
Vendor default_vendor();
/// Environment ADAPTARM_DOMAIN_ID, nullopt when unset or empty; throws std::invalid_argument
/// naming the variable and its value unless it is an integer in 0..232. Like ROS_DOMAIN_ID: the
/// domain of every process started from this shell whose --domain does not say otherwise.
std::optional<int> environment_domain_id();

/// The UDP ports RTPS's default mapping gives domain `domain`: 7400 + 250·d + {0, 1, 10 + 2p,
/// 11 + 2p} for participant p — the block [7400 + 250·d, 7400 + 250·d + 249] (Fast DDS and
/// Cyclone DDS alike).
struct PortRange { int low = 0, high = 0; };
PortRange domain_ports(int domain);
/// Linux's ephemeral range (/proc/sys/net/ipv4/ip_local_port_range), nullopt where it cannot be read.
std::optional<PortRange> ephemeral_ports();
/// Why `domain` is a poor choice on this host, or nullopt: its ports overlap `ephemeral`, where
/// any socket of the machine may already hold one ("address in use", or a participant on another
/// port than its peers expect). ROS 2 advises domains 0–101 on Linux for the same reason.
std::optional<std::string> ephemeral_port_warning(int domain, PortRange ephemeral);

struct TransportConfig {
  Vendor vendor = Vendor::kInMemory;
  /// DDS domain id (0..232 for the RTPS port mapping).
  int domain_id = 0;
  /// Prepended to every topic suffix ("adaptarm/" + "joint_state").
  std::string topic_prefix = std::string(kDefaultTopicPrefix);
  /// DDS partition of every publisher and subscriber; empty = default partition.
  std::string partition;
  /// Optional vendor configuration passed through: a Fast DDS XML profiles file (its default
  /// participant profile applies) or a Cyclone config (file path, file:// URI or XML text).
  std::string vendor_config_file;
  /// A participant that takes in many topics at loop speed and must not fall behind or lose any
  /// (the recorder). Fast DDS then receives over UDPv4 only, off its shared-memory ports, which
  /// overflow while the consumer is busy; a Fast reader that has to wait for repairs walks its
  /// whole history on every take and never catches up (docs/dds-interop.md, "Recorder"). With
  /// a vendor_config_file its transports are kept. Cyclone needs nothing: unchanged.
  bool bulk_receiver = false;
};

/// One sample as serialized bytes, for the recorder. Valid only during the callback.
struct RawSample {
  /// XCDR1 bytes including the 4-byte encapsulation header.
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
  /// Writer's DDS source timestamp, ns since the Unix epoch (the in-memory backend stamps at publish).
  std::int64_t source_timestamp_ns = 0;
  /// When this process received the sample, ns since the Unix epoch.
  std::int64_t reception_timestamp_ns = 0;
};

/// Reader status notifications; each one is optional.
struct ReaderStatusCallbacks {
  /// No sample for QosProfile::deadline_s (then once per deadline while silent); total so far.
  std::function<void(std::uint64_t total_missed)> on_deadline_missed;
  std::function<void(int alive_writers, int not_alive_writers)> on_liveliness_changed;
  std::function<void(int matched_writers)> on_matched_changed;
};

/// Typed subscriber callbacks. When on_data is set, samples go to it and are not queued
/// (take_latest/take_all then return nothing); otherwise they are queued per the QoS history.
template <class T>
struct SubscriberCallbacks : ReaderStatusCallbacks {
  std::function<void(const T&)> on_data;
};

struct RawCallbacks : ReaderStatusCallbacks {
  std::function<void(const RawSample&)> on_sample;
};

namespace detail {
/// How many remote endpoints an endpoint is matched with: set from the backend's matched
/// notification, waited on by whoever needs its peers.
class MatchedCount {
 public:
  int get() const;
  /// Blocks until at least `count` are matched or `timeout` passes; true if matched.
  bool wait_for(int count, std::chrono::milliseconds timeout) const;
  void set(int count);

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  int count_ = 0;
};
}  // namespace detail

/// Writes serialized samples of one topic. Implemented by each backend.
class RawPublisher {
 public:
  virtual ~RawPublisher();
  RawPublisher(const RawPublisher&) = delete;
  RawPublisher& operator=(const RawPublisher&) = delete;

  /// Writes one sample as is: XCDR1 bytes including the encapsulation header.
  virtual Status publish(const std::uint8_t* data, std::size_t size) = 0;
  /// Reliable writers: blocks until every matched reader acknowledged everything written, or
  /// `timeout`; true if acknowledged. A process that writes a last sample (run_end) and exits
  /// calls this first, or the sample may die with its participant.
  virtual bool wait_for_acknowledgments(std::chrono::milliseconds timeout) = 0;
  /// True when the middleware itself makes writes wait for reliable readers that fall behind:
  /// Cyclone's writers block at their history cache's high-water mark (WhcHigh), in-memory
  /// delivery is synchronous. A Fast DDS keep-last writer never waits, so a loop that must not
  /// outrun its readers paces itself over it (docs/dds-interop.md, "Flow control").
  virtual bool paces_to_slow_readers() const = 0;

  int matched_count() const;
  /// Blocks until at least `count` readers are matched or `timeout` passes; true if matched.
  /// A volatile sample written right after may still be lost to a Cyclone reader of a Fast DDS
  /// writer; what it writes after a reader acknowledged a sample, that reader gets
  /// (docs/dds-interop.md, "Right after matching").
  bool wait_for_matched(int count, std::chrono::milliseconds timeout) const;
  const std::string& topic_name() const { return topic_name_; }
  const std::string& type_name() const { return type_name_; }

 protected:
  RawPublisher(std::string topic_name, std::string type_name);
  /// Backends call this from their publication-matched notification.
  void set_matched_count(int count);

 private:
  std::string topic_name_;
  std::string type_name_;
  detail::MatchedCount matched_;
};

namespace detail {
class DeadlineWatchdog;
}

/// Receives serialized samples of one topic. Implemented by each backend, which feeds samples and
/// status changes through the protected hooks; deadline supervision is done here, the same way
/// for every vendor.
class RawSubscriber {
 public:
  virtual ~RawSubscriber();
  RawSubscriber(const RawSubscriber&) = delete;
  RawSubscriber& operator=(const RawSubscriber&) = delete;

  int matched_count() const;
  bool wait_for_matched(int count, std::chrono::milliseconds timeout) const;
  std::uint64_t deadline_missed_count() const;
  const std::string& topic_name() const { return topic_name_; }
  const std::string& type_name() const { return type_name_; }

 protected:
  RawSubscriber(std::string topic_name, std::string type_name, const QosProfile& qos,
                RawCallbacks callbacks);
  /// Hands one received sample to the callbacks and feeds the deadline watchdog.
  void deliver(const RawSample& sample);
  void set_matched_count(int count);
  void report_liveliness(int alive_writers, int not_alive_writers);
  /// Backends call this first in their destructor: afterwards no callback runs.
  void close();

 private:
  void report_deadline_missed();

  std::string topic_name_;
  std::string type_name_;
  RawCallbacks callbacks_;
  // Serializes callbacks and close(); recursive so a callback may publish to its own topic on
  // the synchronous in-memory backend.
  mutable std::recursive_mutex callback_mutex_;
  bool closed_ = false;
  std::uint64_t deadline_missed_ = 0;
  detail::MatchedCount matched_;
  std::unique_ptr<detail::DeadlineWatchdog> watchdog_;  // last: stopped first
};

/// Typed writer: validates (IDL bounds) and encodes, then writes.
template <class T>
class Publisher {
 public:
  explicit Publisher(std::unique_ptr<RawPublisher> raw) : raw_(std::move(raw)) {}

  /// Refuses a sample that breaks an IDL bound (message names the field) or that the middleware
  /// rejects; nothing is written then.
  Status publish(const T& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    Status encoded = cdr_encode(msg, buffer_);
    if (!encoded) return Status::error(raw_->topic_name() + ": " + encoded.message());
    return raw_->publish(buffer_.data(), buffer_.size());
  }
  int matched_count() const { return raw_->matched_count(); }
  bool wait_for_matched(int count, std::chrono::milliseconds timeout) const {
    return raw_->wait_for_matched(count, timeout);
  }
  bool wait_for_acknowledgments(std::chrono::milliseconds timeout) { return raw_->wait_for_acknowledgments(timeout); }
  bool paces_to_slow_readers() const { return raw_->paces_to_slow_readers(); }
  const std::string& topic_name() const { return raw_->topic_name(); }

 private:
  std::mutex mutex_;
  std::vector<std::uint8_t> buffer_;  // reused encode buffer
  std::unique_ptr<RawPublisher> raw_;
};

/// Typed reader: decodes every sample; queues it (history per QoS) or hands it to on_data.
template <class T>
class Subscriber {
 public:
  /// Used by Participant::create_subscriber; `make_raw` builds the raw reader with the given
  /// callbacks (the state must exist before the first sample can arrive).
  template <class MakeRaw>
  Subscriber(const QosProfile& qos, SubscriberCallbacks<T> callbacks, MakeRaw&& make_raw)
      : state_(std::make_shared<State>()) {
    const QosProfile reader = reader_qos(qos);
    state_->depth = reader.history == QosProfile::History::kKeepAll ? 0 : std::size_t(reader.depth);
    state_->on_data = std::move(callbacks.on_data);
    RawCallbacks raw_callbacks;
    static_cast<ReaderStatusCallbacks&>(raw_callbacks) = callbacks;
    raw_callbacks.on_sample = [state = state_](const RawSample& sample) { state->accept(sample); };
    raw_ = make_raw(std::move(raw_callbacks));
  }

  /// The newest queued sample, discarding older ones; nullopt if none arrived since the last take.
  std::optional<T> take_latest() {
    std::lock_guard<std::mutex> lock(state_->mutex);
    if (state_->samples.empty()) return std::nullopt;
    std::optional<T> latest(std::move(state_->samples.back()));
    state_->samples.clear();
    return latest;
  }
  /// Every queued sample, oldest first.
  std::vector<T> take_all() {
    std::lock_guard<std::mutex> lock(state_->mutex);
    std::vector<T> all(std::make_move_iterator(state_->samples.begin()),
                       std::make_move_iterator(state_->samples.end()));
    state_->samples.clear();
    return all;
  }
  /// Blocks (condition variable, no polling) until a sample is queued or `timeout` passes.
  bool wait_for_data(std::chrono::nanoseconds timeout) {
    std::unique_lock<std::mutex> lock(state_->mutex);
    return state_->arrived.wait_for(lock, timeout, [&] { return !state_->samples.empty(); });
  }
  int matched_count() const { return raw_->matched_count(); }
  bool wait_for_matched(int count, std::chrono::milliseconds timeout) const {
    return raw_->wait_for_matched(count, timeout);
  }
  std::uint64_t deadline_missed_count() const { return raw_->deadline_missed_count(); }
  /// Samples dropped because they did not decode (a foreign writer with another layout).
  std::uint64_t decode_error_count() const {
    std::lock_guard<std::mutex> lock(state_->mutex);
    return state_->decode_errors;
  }
  const std::string& topic_name() const { return raw_->topic_name(); }

 private:
  struct State {
    std::mutex mutex;
    std::condition_variable arrived;
    std::deque<T> samples;
    std::size_t depth = 1;  // 0 = keep all
    std::uint64_t decode_errors = 0;
    std::function<void(const T&)> on_data;

    void accept(const RawSample& sample) {
      T msg;
      if (!cdr_decode(sample.data, sample.size, msg)) {
        std::lock_guard<std::mutex> lock(mutex);
        ++decode_errors;
        return;
      }
      if (on_data) {
        on_data(msg);
        return;
      }
      {
        std::lock_guard<std::mutex> lock(mutex);
        samples.push_back(std::move(msg));
        if (depth != 0 && samples.size() > depth) samples.pop_front();
      }
      arrived.notify_all();
    }
  };
  std::shared_ptr<State> state_;
  std::unique_ptr<RawSubscriber> raw_;  // last: destroyed first, so no callback outlives state_
};

/// A DDS domain participant of one vendor. Topic names are config().topic_prefix + suffix.
class Participant {
 public:
  virtual ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  Vendor vendor() const { return config_.vendor; }
  const TransportConfig& config() const { return config_; }
  /// The vendor config loads the DDS Security plugins: this participant authenticates its peers
  /// (and is seen only by authenticated ones).
  virtual bool secure() const { return false; }
  /// The participant's GUID as the middleware prints it (a recreated participant has a new one).
  virtual std::string guid() const = 0;
  /// A suffix that starts with '/' is absolute: "/rt/joint_states" names the DDS topic
  /// "rt/joint_states" whatever the prefix (ROS 2's names, ros2_joint_state.hpp).
  std::string topic_name(std::string_view topic_suffix) const {
    if (!topic_suffix.empty() && topic_suffix.front() == '/') return std::string(topic_suffix.substr(1));
    return config_.topic_prefix + std::string(topic_suffix);
  }

  /// Topic and type from TopicTraits<T>. Throws std::invalid_argument for a bad QoS and
  /// std::runtime_error (naming vendor and topic) if the middleware refuses the endpoint.
  template <class T>
  std::unique_ptr<Publisher<T>> create_publisher(const QosProfile& qos) {
    return std::make_unique<Publisher<T>>(create_raw_publisher(
        std::string(TopicTraits<T>::kTopic), std::string(TopicTraits<T>::kTypeName), qos));
  }
  template <class T>
  std::unique_ptr<Subscriber<T>> create_subscriber(const QosProfile& qos,
                                                   SubscriberCallbacks<T> callbacks = {}) {
    return std::make_unique<Subscriber<T>>(qos, std::move(callbacks), [&](RawCallbacks raw) {
      return create_raw_subscriber(std::string(TopicTraits<T>::kTopic),
                                   std::string(TopicTraits<T>::kTypeName), qos, std::move(raw));
    });
  }

  /// Bytes as received (no decode/re-encode), for the recorder. `type_name` must be one of
  /// topic_type_names(). Same errors as create_publisher.
  std::unique_ptr<RawSubscriber> create_raw_subscriber(std::string topic_suffix,
                                                       std::string type_name,
                                                       const QosProfile& qos,
                                                       RawCallbacks callbacks);
  /// Writes recorded bytes as is, for replay.
  std::unique_ptr<RawPublisher> create_raw_publisher(std::string topic_suffix,
                                                     std::string type_name,
                                                     const QosProfile& qos);

 protected:
  explicit Participant(TransportConfig config) : config_(std::move(config)) {}
  // Backends implement these; arguments are already validated, topic_name is the full name.
  virtual std::unique_ptr<RawSubscriber> make_raw_subscriber(const std::string& topic_name,
                                                             const std::string& type_name,
                                                             const QosProfile& qos,
                                                             RawCallbacks callbacks) = 0;
  virtual std::unique_ptr<RawPublisher> make_raw_publisher(const std::string& topic_name,
                                                           const std::string& type_name,
                                                           const QosProfile& qos) = 0;

 private:
  TransportConfig config_;
};

/// Builds a participant of config.vendor. Throws std::invalid_argument naming the vendor if its
/// backend is not registered (not built, or register_builtin_backends() not called), and
/// std::runtime_error if the middleware fails to create the participant.
std::unique_ptr<Participant> make_participant(const TransportConfig& config);

}  // namespace adaptarm::transport
