// Cyclone DDS 0.10 backend (C API; Debian 12 has no cyclonedds-cxx). Readers take serialized
// samples (dds_takecdr), so raw and typed subscribers see the bytes as received. Writers hand
// Cyclone the idlc C struct (dds_write): 0.10 exports no way to get a topic's sertype, which
// dds_writecdr would need; the C struct borrows the message's buffers, nothing is copied twice.

#include "cyclonedds_backend.hpp"

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <mutex>
#include <stdexcept>

#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>

#include "adaptarm.h"  // idlc output for idl/adaptarm.idl (C)
#include "adaptarm/transport/ros2_joint_state.hpp"
#include "ros2_joint_state.h"  // idlc output for idl/ros2_joint_state.idl

#include "../wall_clock.hpp"

namespace adaptarm::transport::detail {
namespace {

std::string cyclone_error(const std::string& what, dds_return_t rc) {
  return "cyclonedds: " + what + ": " + dds_strretcode(rc);
}

/// Owns a dds_qos_t built from a profile. No DEADLINE policy (see QosProfile::deadline_s).
class Qos {
 public:
  explicit Qos(const QosProfile& profile) : qos_(dds_create_qos()) {
    dds_qset_reliability(qos_,
                         profile.reliability == QosProfile::Reliability::kReliable
                             ? DDS_RELIABILITY_RELIABLE
                             : DDS_RELIABILITY_BEST_EFFORT,
                         DDS_MSECS(100));
    dds_qset_durability(qos_, profile.durability == QosProfile::Durability::kTransientLocal
                                  ? DDS_DURABILITY_TRANSIENT_LOCAL
                                  : DDS_DURABILITY_VOLATILE);
    dds_qset_history(qos_,
                     profile.history == QosProfile::History::kKeepAll ? DDS_HISTORY_KEEP_ALL
                                                                       : DDS_HISTORY_KEEP_LAST,
                     profile.depth);
    // What a transient-local writer keeps for late joiners follows DURABILITY_SERVICE, whose
    // default is keep-last 1: without this a recorder that joined late got one sample, not depth.
    if (profile.durability == QosProfile::Durability::kTransientLocal) {
      dds_qset_durability_service(
          qos_, 0,
          profile.history == QosProfile::History::kKeepAll ? DDS_HISTORY_KEEP_ALL : DDS_HISTORY_KEEP_LAST,
          profile.depth, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
    }
    const dds_duration_t lease =
        profile.lease_s ? static_cast<dds_duration_t>(*profile.lease_s * 1e9) : DDS_INFINITY;
    switch (profile.liveliness) {
      case QosProfile::Liveliness::kAutomatic:
        dds_qset_liveliness(qos_, DDS_LIVELINESS_AUTOMATIC, lease);
        break;
      case QosProfile::Liveliness::kManualByParticipant:
        dds_qset_liveliness(qos_, DDS_LIVELINESS_MANUAL_BY_PARTICIPANT, lease);
        break;
      case QosProfile::Liveliness::kManualByTopic:
        dds_qset_liveliness(qos_, DDS_LIVELINESS_MANUAL_BY_TOPIC, lease);
        break;
    }
  }
  ~Qos() { dds_delete_qos(qos_); }
  Qos(const Qos&) = delete;
  Qos& operator=(const Qos&) = delete;
  const dds_qos_t* get() const { return qos_; }

 private:
  dds_qos_t* qos_;
};

// ---- plain struct -> idlc C struct (borrowing the message's buffers) ----------------------------

/// The idlc C type and descriptor of each topic type (idlc names: module path joined by '_');
/// the nested Parameter has no descriptor of its own.
template <class T>
struct CType;
#define ADAPTARM_C_TYPE(Type)                                                                     \
  template <>                                                                                     \
  struct CType<msg::Type> {                                                                       \
    using C = adaptarm_msg_##Type;                                                                \
    static const dds_topic_descriptor_t& descriptor() { return adaptarm_msg_##Type##_desc; }      \
  };
ADAPTARM_C_TYPE(JointState)
ADAPTARM_C_TYPE(JointCommand)
ADAPTARM_C_TYPE(ControllerStatus)
ADAPTARM_C_TYPE(PlantTruth)
ADAPTARM_C_TYPE(ParamRequest)
ADAPTARM_C_TYPE(ParamEvent)
ADAPTARM_C_TYPE(Disturbance)
ADAPTARM_C_TYPE(Event)
#undef ADAPTARM_C_TYPE

// The idlc C layout of a message, from its field list: members in IDL order, each at the next
// offset aligned for it; string<N> is char[N+1]; a sequence is {uint32 _maximum, uint32 _length,
// T* _buffer, bool _release}; enums are int-sized. Checked against sizeof of the idlc struct.
struct CSequence {
  std::uint32_t maximum;
  std::uint32_t length;
  const void* buffer;
  bool release;
};
static_assert(sizeof(CSequence) == sizeof(dds_sequence_double) && alignof(CSequence) == alignof(dds_sequence_double));

template <class T>
struct IsSequence : std::false_type {};
template <class T>
struct IsSequence<std::vector<T>> : std::true_type {};

template <class M>
struct CLayout {
  static constexpr auto kFields = msg::describe(static_cast<const M*>(nullptr)).fields;
  static constexpr std::size_t kCount = std::tuple_size_v<decltype(kFields)>;

  template <class F>
  static constexpr std::size_t size_of(const F& f) {
    using T = typename F::Type;
    if constexpr (std::is_same_v<T, std::string>) return f.bound + 1;
    if constexpr (IsSequence<T>::value) return sizeof(CSequence);
    if constexpr (std::is_enum_v<T>) return sizeof(std::int32_t);
    if constexpr (std::is_arithmetic_v<T>) return sizeof(T);
    return 0;
  }
  template <class F>
  static constexpr std::size_t align_of(const F&) {
    using T = typename F::Type;
    if constexpr (std::is_same_v<T, std::string>) return 1;
    if constexpr (IsSequence<T>::value) return alignof(CSequence);
    if constexpr (std::is_enum_v<T>) return alignof(std::int32_t);
    if constexpr (std::is_arithmetic_v<T>) return alignof(T);
    return 1;
  }
  static constexpr std::size_t align_up(std::size_t n, std::size_t a) { return (n + a - 1) / a * a; }

  struct Result {
    std::array<std::size_t, kCount> offsets{};
    std::size_t size = 0;
    std::size_t align = 1;
  };
  static constexpr Result compute() {
    Result r;
    std::size_t at = 0, i = 0;
    std::apply(
        [&](const auto&... f) {
          ((at = align_up(at, align_of(f)), r.offsets[i++] = at, at += size_of(f),
            r.align = r.align > align_of(f) ? r.align : align_of(f)),
           ...);
        },
        kFields);
    r.size = align_up(at, r.align);
    return r;
  }
  static constexpr Result kLayout = compute();
};

template <class... T>
constexpr bool c_layouts_match(std::tuple<T...>*) {
  return ((CLayout<T>::kLayout.size == sizeof(typename CType<T>::C) &&
           CLayout<T>::kLayout.align == alignof(typename CType<T>::C)) &&
          ...);
}
static_assert(c_layouts_match(static_cast<msg::TopicTypes*>(nullptr)) &&
                  CLayout<msg::Parameter>::kLayout.size == sizeof(adaptarm_msg_Parameter),
              "a describe() list does not match the idlc C struct: fields missing or out of IDL order");

/// Writes a message as its idlc C struct into raw storage, borrowing the message's sequence
/// buffers; nested struct sequences go to scratch buffers reused from write to write.
class CSampleBuilder {
 public:
  template <class M>
  const void* build(const M& m) {
    used_ = 0;
    std::byte* c = storage(CLayout<M>::kLayout.size);
    fill(m, c);
    return c;
  }

 private:
  template <class M>
  void fill(const M& m, std::byte* c) {
    std::size_t i = 0;
    std::apply([&](const auto&... f) { (put(m.*f.member, f.bound, c + CLayout<M>::kLayout.offsets[i++]), ...); },
               CLayout<M>::kFields);
  }
  template <class T>
  void put(const T& value, std::size_t bound, std::byte* at) {
    if constexpr (std::is_same_v<T, std::string>) {
      const std::size_t n = std::min(value.size(), bound);  // bounds already checked by the codec
      std::memcpy(at, value.data(), n);
      at[n] = std::byte{0};
    } else if constexpr (std::is_same_v<T, std::vector<double>>) {
      write(at, CSequence{static_cast<std::uint32_t>(value.size()), static_cast<std::uint32_t>(value.size()),
                          value.data(), false});
    } else if constexpr (IsSequence<T>::value) {
      using E = typename T::value_type;
      std::byte* elements = storage(CLayout<E>::kLayout.size * value.size());
      for (std::size_t k = 0; k < value.size(); ++k) fill(value[k], elements + k * CLayout<E>::kLayout.size);
      write(at, CSequence{static_cast<std::uint32_t>(value.size()), static_cast<std::uint32_t>(value.size()),
                          elements, false});
    } else if constexpr (std::is_enum_v<T>) {
      write(at, static_cast<std::int32_t>(value));
    } else {
      write(at, value);
    }
  }
  template <class T>
  static void write(std::byte* at, const T& value) {
    std::memcpy(at, &value, sizeof(T));
  }
  /// Zeroed, max-aligned scratch of `bytes`, valid until the next build().
  std::byte* storage(std::size_t bytes) {
    if (used_ == buffers_.size()) buffers_.emplace_back();
    auto& b = buffers_[used_++];
    b.assign((bytes + sizeof(std::max_align_t) - 1) / sizeof(std::max_align_t) + 1, std::max_align_t{});
    return reinterpret_cast<std::byte*>(b.data());
  }

  std::vector<std::vector<std::max_align_t>> buffers_;
  std::size_t used_ = 0;
};

/// Decodes a serialized sample of one type and writes it as the C struct. Scratch objects are
/// reused, so steady-state writes do not allocate.
class SampleWriter {
 public:
  virtual ~SampleWriter() = default;
  virtual Status write(dds_entity_t writer, const std::uint8_t* data, std::size_t size) = 0;
};

template <class T>
class TypedSampleWriter final : public SampleWriter {
 public:
  Status write(dds_entity_t writer, const std::uint8_t* data, std::size_t size) override {
    if (Status decoded = cdr_decode(data, size, message_); !decoded) return decoded;
    const dds_return_t rc = dds_write(writer, builder_.build(message_));
    if (rc < 0) return Status::error(cyclone_error("dds_write", rc));
    return Status::success();
  }

 private:
  T message_;
  CSampleBuilder builder_;
};

dds_sequence_double borrow(const std::vector<double>& values) {
  dds_sequence_double sequence{};
  sequence._maximum = sequence._length = static_cast<std::uint32_t>(values.size());
  sequence._buffer = const_cast<double*>(values.data());  // dds_write only reads
  sequence._release = false;
  return sequence;
}

/// ROS 2's JointState (unbounded strings and sequences): the C struct points into the decoded
/// message's buffers.
class Ros2JointStateSampleWriter final : public SampleWriter {
 public:
  Status write(dds_entity_t writer, const std::uint8_t* data, std::size_t size) override {
    if (Status decoded = ros2::decode(data, size, message_); !decoded) return decoded;
    sensor_msgs_msg_dds__JointState_ c{};
    c.header.stamp.sec = message_.sec;
    c.header.stamp.nanosec = message_.nanosec;
    c.header.frame_id = const_cast<char*>(message_.frame_id.c_str());  // dds_write only reads
    names_.clear();
    for (const std::string& n : message_.name) names_.push_back(const_cast<char*>(n.c_str()));
    c.name._maximum = c.name._length = static_cast<std::uint32_t>(names_.size());
    c.name._buffer = names_.data();
    c.name._release = false;
    c.position = borrow(message_.position);
    c.velocity = borrow(message_.velocity);
    c.effort = borrow(message_.effort);
    const dds_return_t rc = dds_write(writer, &c);
    if (rc < 0) return Status::error(cyclone_error("dds_write", rc));
    return Status::success();
  }

 private:
  ros2::JointState message_;
  std::vector<char*> names_;
};

template <class F>
void with_topic_type(const std::string& type_name, F&& f) {
  bool found = false;
  std::apply(
      [&](const auto&... sample) {
        ((!found && TopicTraits<std::decay_t<decltype(sample)>>::kTypeName == type_name
              ? (found = true, f(&sample))
              : void()),
         ...);
      },
      msg::TopicTypes{});
  if (!found) throw std::invalid_argument("type_name: '" + type_name + "' is not an adaptarm topic type");
}

const dds_topic_descriptor_t& descriptor_of(const std::string& type_name) {
  if (type_name == ros2::kJointStateTypeName) return sensor_msgs_msg_dds__JointState__desc;
  const dds_topic_descriptor_t* descriptor = nullptr;
  with_topic_type(type_name, [&](const auto* t) { descriptor = &CType<std::decay_t<decltype(*t)>>::descriptor(); });
  return *descriptor;
}

// The topic a reader or writer of `type_name` is made on (each entity owns its own handle).
dds_entity_t create_topic(dds_entity_t participant, const std::string& topic_name, const std::string& type_name) {
  const dds_entity_t topic = dds_create_topic(participant, &descriptor_of(type_name), topic_name.c_str(), nullptr, nullptr);
  if (topic < 0) throw std::runtime_error(cyclone_error("create_topic '" + topic_name + "'", topic));
  return topic;
}

// `entity` (a reader or writer just made on `topic`), or, when making it failed, the topic
// deleted and an error naming `what`.
dds_entity_t made_on_topic(dds_entity_t topic, dds_entity_t entity, const std::string& what) {
  if (entity >= 0) return entity;
  dds_delete(topic);
  throw std::runtime_error(cyclone_error(what, entity));
}

std::unique_ptr<SampleWriter> make_sample_writer(const std::string& type_name) {
  if (type_name == ros2::kJointStateTypeName) return std::make_unique<Ros2JointStateSampleWriter>();
  std::unique_ptr<SampleWriter> writer;
  with_topic_type(type_name, [&](const auto* t) { writer = std::make_unique<TypedSampleWriter<std::decay_t<decltype(*t)>>>(); });
  return writer;
}

// ---- domains with an explicit configuration -------------------------------------------------

/// dds_create_domain may be called once per domain id and process; participants of the same
/// domain share it. Without a config, participants create the domain implicitly
/// (CYCLONEDDS_URI or defaults).
class DomainRegistry {
 public:
  static DomainRegistry& instance() {
    static DomainRegistry registry;
    return registry;
  }
  void acquire(int domain_id, const std::string& config) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = domains_.find(domain_id);
    if (it != domains_.end()) {
      if (it->second.config != config) {
        throw std::runtime_error("TransportConfig.vendor_config_file: Cyclone domain " +
                                 std::to_string(domain_id) +
                                 " already runs in this process with another configuration");
      }
      ++it->second.users;
      return;
    }
    const dds_entity_t domain = dds_create_domain(static_cast<dds_domainid_t>(domain_id), config.c_str());
    if (domain < 0) {
      throw std::runtime_error(cyclone_error(
          "TransportConfig.vendor_config_file '" + config + "' for domain " +
              std::to_string(domain_id),
          domain));
    }
    domains_[domain_id] = Domain{domain, config, 1};
  }
  void release(int domain_id) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = domains_.find(domain_id);
    if (it == domains_.end() || --it->second.users > 0) return;
    dds_delete(it->second.entity);
    domains_.erase(it);
  }

 private:
  struct Domain {
    dds_entity_t entity;
    std::string config;
    int users;
  };
  std::mutex mutex_;
  std::map<int, Domain> domains_;
};

/// A path becomes a file:// URI; XML text and URIs pass through.
std::string cyclone_config_string(const std::string& config) {
  if (config.rfind("file://", 0) == 0 || config.find('<') != std::string::npos) return config;
  return "file://" + config;
}

/// Whether a Cyclone config (a file:// URI or XML text, as cyclone_config_string makes it) has a
/// <Security> section, i.e. loads the DDS Security plugins.
bool configures_security(const std::string& config) {
  std::string text = config;
  if (config.rfind("file://", 0) == 0) {
    std::ifstream file(config.substr(7));
    text.assign(std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>());
  }
  return text.find("<Security>") != std::string::npos || text.find("<Security ") != std::string::npos;
}

// ---- endpoints ---------------------------------------------------------------------------------

class CyclonePublisher final : public RawPublisher {
 public:
  CyclonePublisher(dds_entity_t participant, dds_entity_t publisher, const std::string& topic_name,
                   const std::string& type_name, const QosProfile& profile)
      : RawPublisher(topic_name, type_name), sample_writer_(make_sample_writer(type_name)) {
    topic_ = create_topic(participant, topic_name, type_name);
    dds_listener_t* listener = dds_create_listener(this);
    dds_lset_publication_matched(listener, &CyclonePublisher::on_publication_matched);
    Qos qos(profile);
    const dds_entity_t writer = dds_create_writer(publisher, topic_, qos.get(), listener);
    dds_delete_listener(listener);
    writer_ = made_on_topic(topic_, writer, "create_writer '" + topic_name + "'");
  }
  ~CyclonePublisher() override {
    dds_delete(writer_);  // waits for a listener call in progress
    dds_delete(topic_);
  }

  Status publish(const std::uint8_t* data, std::size_t size) override {
    std::lock_guard<std::mutex> lock(write_mutex_);  // the sample writer's scratch is shared
    Status written = sample_writer_->write(writer_, data, size);
    if (!written) return Status::error(topic_name() + ": " + written.message());
    return written;
  }

  bool wait_for_acknowledgments(std::chrono::milliseconds timeout) override {
    return dds_wait_for_acks(writer_, DDS_MSECS(timeout.count())) == DDS_RETCODE_OK;
  }
  bool paces_to_slow_readers() const override { return true; }

 private:
  static void on_publication_matched(dds_entity_t, const dds_publication_matched_status_t status,
                                     void* self) {
    static_cast<CyclonePublisher*>(self)->set_matched_count(static_cast<int>(status.current_count));
  }

  std::mutex write_mutex_;
  std::unique_ptr<SampleWriter> sample_writer_;
  dds_entity_t topic_ = 0;
  dds_entity_t writer_ = 0;
};

class CycloneSubscriber final : public RawSubscriber {
 public:
  CycloneSubscriber(dds_entity_t participant, dds_entity_t subscriber,
                    const std::string& topic_name, const std::string& type_name,
                    const QosProfile& profile, RawCallbacks callbacks)
      : RawSubscriber(topic_name, type_name, profile, std::move(callbacks)) {
    topic_ = create_topic(participant, topic_name, type_name);
    dds_listener_t* listener = dds_create_listener(this);
    dds_lset_data_available(listener, &CycloneSubscriber::on_data_available);
    dds_lset_subscription_matched(listener, &CycloneSubscriber::on_subscription_matched);
    dds_lset_liveliness_changed(listener, &CycloneSubscriber::on_liveliness_changed);
    Qos qos(profile);
    const dds_entity_t reader = dds_create_reader(subscriber, topic_, qos.get(), listener);
    dds_delete_listener(listener);
    reader_ = made_on_topic(topic_, reader, "create_reader '" + topic_name + "'");
  }
  ~CycloneSubscriber() override {
    close();
    dds_delete(reader_);
    dds_delete(topic_);
  }

 private:
  static void on_data_available(dds_entity_t reader, void* self) {
    static_cast<CycloneSubscriber*>(self)->take_all(reader);
  }
  static void on_subscription_matched(dds_entity_t, const dds_subscription_matched_status_t status,
                                      void* self) {
    static_cast<CycloneSubscriber*>(self)->set_matched_count(static_cast<int>(status.current_count));
  }
  static void on_liveliness_changed(dds_entity_t, const dds_liveliness_changed_status_t status,
                                    void* self) {
    static_cast<CycloneSubscriber*>(self)->report_liveliness(
        static_cast<int>(status.alive_count), static_cast<int>(status.not_alive_count));
  }

  void take_all(dds_entity_t reader) {
    struct ddsi_serdata* serdata = nullptr;
    dds_sample_info_t info;
    while (dds_takecdr(reader, &serdata, 1, &info, DDS_ANY_STATE) == 1) {
      if (info.valid_data) {
        // Header included; to_ser_ref avoids a copy when the data is contiguous.
        const std::uint32_t size = ddsi_serdata_size(serdata);
        ddsrt_iovec_t bytes;
        struct ddsi_serdata* ref = ddsi_serdata_to_ser_ref(serdata, 0, size, &bytes);
        deliver(RawSample{static_cast<const std::uint8_t*>(bytes.iov_base),
                          static_cast<std::size_t>(bytes.iov_len), info.source_timestamp,
                          wall_clock_ns()});
        ddsi_serdata_to_ser_unref(ref, &bytes);
      }
      ddsi_serdata_unref(serdata);
    }
  }

  dds_entity_t topic_ = 0;
  dds_entity_t reader_ = 0;
};

class CycloneParticipant final : public Participant {
 public:
  explicit CycloneParticipant(const TransportConfig& config) : Participant(config) {
    if (!config.vendor_config_file.empty()) {
      const std::string cyclone_config = cyclone_config_string(config.vendor_config_file);
      DomainRegistry::instance().acquire(config.domain_id, cyclone_config);
      owns_domain_ = true;
      secure_ = configures_security(cyclone_config);
    }
    participant_ = dds_create_participant(static_cast<dds_domainid_t>(config.domain_id), nullptr,
                                          nullptr);
    if (participant_ < 0) {
      release_domain();
      throw std::runtime_error(cyclone_error(
          "create_participant in domain " + std::to_string(config.domain_id), participant_));
    }
    dds_qos_t* qos = dds_create_qos();
    if (!config.partition.empty()) dds_qset_partition1(qos, config.partition.c_str());
    publisher_ = dds_create_publisher(participant_, qos, nullptr);
    subscriber_ = dds_create_subscriber(participant_, qos, nullptr);
    dds_delete_qos(qos);
    if (publisher_ < 0 || subscriber_ < 0) {
      dds_delete(participant_);
      release_domain();
      throw std::runtime_error(cyclone_error("create_publisher/subscriber",
                                             publisher_ < 0 ? publisher_ : subscriber_));
    }
  }
  ~CycloneParticipant() override {
    dds_delete(participant_);
    release_domain();
  }

  bool secure() const override { return secure_; }
  std::string guid() const override {
    dds_guid_t guid{};
    if (dds_get_guid(participant_, &guid) != DDS_RETCODE_OK) return "?";
    std::string text;
    char byte[4];
    for (std::size_t i = 0; i < sizeof guid.v; ++i) {
      std::snprintf(byte, sizeof byte, "%02x", guid.v[i]);
      text += byte;
      if (i % 4 == 3 && i + 1 < sizeof guid.v) text += '.';
    }
    return text;
  }

 protected:
  std::unique_ptr<RawSubscriber> make_raw_subscriber(const std::string& topic_name,
                                                     const std::string& type_name,
                                                     const QosProfile& qos,
                                                     RawCallbacks callbacks) override {
    return std::make_unique<CycloneSubscriber>(participant_, subscriber_, topic_name, type_name,
                                               qos, std::move(callbacks));
  }
  std::unique_ptr<RawPublisher> make_raw_publisher(const std::string& topic_name,
                                                   const std::string& type_name,
                                                   const QosProfile& qos) override {
    return std::make_unique<CyclonePublisher>(participant_, publisher_, topic_name, type_name, qos);
  }

 private:
  void release_domain() {
    if (owns_domain_) DomainRegistry::instance().release(config().domain_id);
    owns_domain_ = false;
  }

  bool owns_domain_ = false;
  bool secure_ = false;  // the config has a <Security> section
  dds_entity_t participant_ = 0;
  dds_entity_t publisher_ = 0;
  dds_entity_t subscriber_ = 0;
};

}  // namespace

std::unique_ptr<Participant> make_cyclonedds_participant(const TransportConfig& config) {
  return std::make_unique<CycloneParticipant>(config);
}

}  // namespace adaptarm::transport::detail
