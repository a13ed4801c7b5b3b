// Cyclone DDS 0.10 backend (C API; Debian 12 has no cyclonedds-cxx). Readers take serialized
// samples (dds_takecdr), so raw and typed subscribers see the bytes as received. Writers hand
// Cyclone the idlc C struct (dds_write): 0.10 exports no way to get a topic's sertype, which
// dds_writecdr would need; the C struct borrows the message's buffers, nothing is copied twice.

#include "cyclonedds_backend.hpp"

#include <algorithm>
#include <cstring>
#include <map>
#include <mutex>
#include <stdexcept>

#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>

#include "adaptarm.h"  // idlc output for idl/adaptarm.idl (C)
#include "adaptarm/transport/ros2_joint_state.hpp"
#include "ros2_joint_state.h"  // idlc output for idl/ros2_joint_state.idl

namespace adaptarm::transport::detail {
namespace {

std::int64_t wall_clock_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::string cyclone_error(const std::string& what, dds_return_t rc) {
  return "cyclonedds: " + what + ": " + dds_strretcode(rc);
}

const dds_topic_descriptor_t& descriptor_of(const std::string& type_name) {
  static const std::map<std::string, const dds_topic_descriptor_t*> descriptors = {
      {"adaptarm::msg::JointState", &adaptarm_msg_JointState_desc},
      {"adaptarm::msg::JointCommand", &adaptarm_msg_JointCommand_desc},
      {"adaptarm::msg::ControllerStatus", &adaptarm_msg_ControllerStatus_desc},
      {"adaptarm::msg::PlantTruth", &adaptarm_msg_PlantTruth_desc},
      {"adaptarm::msg::ParamRequest", &adaptarm_msg_ParamRequest_desc},
      {"adaptarm::msg::ParamEvent", &adaptarm_msg_ParamEvent_desc},
      {"adaptarm::msg::Disturbance", &adaptarm_msg_Disturbance_desc},
      {"adaptarm::msg::Event", &adaptarm_msg_Event_desc},
      {std::string(ros2::kJointStateTypeName), &sensor_msgs_msg_dds__JointState__desc}};
  return *descriptors.at(type_name);  // type names were validated by Participant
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

dds_sequence_double borrow(const std::vector<double>& values) {
  dds_sequence_double sequence{};
  sequence._maximum = sequence._length = static_cast<std::uint32_t>(values.size());
  sequence._buffer = const_cast<double*>(values.data());  // dds_write only reads
  sequence._release = false;
  return sequence;
}

template <std::size_t N>
void copy_string(char (&target)[N], const std::string& value) {
  const std::size_t n = std::min(value.size(), N - 1);  // bounds already checked by the codec
  std::memcpy(target, value.data(), n);
  target[n] = '\0';
}

/// The C sample of each message type plus what it borrows beyond the message itself.
template <class T>
struct CSample;

template <>
struct CSample<msg::JointState> {
  adaptarm_msg_JointState c{};
  void fill(const msg::JointState& m) {
    c.stamp_ns = m.stamp_ns;
    c.seq = m.seq;
    c.q = borrow(m.q);
    c.qd = borrow(m.qd);
    c.tau = borrow(m.tau);
  }
};
template <>
struct CSample<msg::JointCommand> {
  adaptarm_msg_JointCommand c{};
  void fill(const msg::JointCommand& m) {
    c.stamp_ns = m.stamp_ns;
    c.seq = m.seq;
    c.state_seq = m.state_seq;
    c.tau = borrow(m.tau);
  }
};
template <>
struct CSample<msg::ControllerStatus> {
  adaptarm_msg_ControllerStatus c{};
  void fill(const msg::ControllerStatus& m) {
    c.stamp_ns = m.stamp_ns;
    c.seq = m.seq;
    c.state_seq = m.state_seq;
    copy_string(c.controller, m.controller);
    c.q_desired = borrow(m.q_desired);
    c.qd_desired = borrow(m.qd_desired);
    c.error = borrow(m.error);
    c.s = borrow(m.s);
    c.robust = borrow(m.robust);
    c.weight_norms = borrow(m.weight_norms);
    c.lyapunov = m.lyapunov;
    c.m_hat_norm = m.m_hat_norm;
    c.c_hat_norm = m.c_hat_norm;
    c.g_hat_norm = m.g_hat_norm;
    c.f_hat_norm = m.f_hat_norm;
    c.compute_ns = m.compute_ns;
    c.adaptation_frozen = m.adaptation_frozen;
  }
};
template <>
struct CSample<msg::PlantTruth> {
  adaptarm_msg_PlantTruth c{};
  void fill(const msg::PlantTruth& m) {
    c.stamp_ns = m.stamp_ns;
    c.seq = m.seq;
    c.m_norm = m.m_norm;
    c.c_norm = m.c_norm;
    c.g_norm = m.g_norm;
    c.energy = m.energy;
    c.disturbance = borrow(m.disturbance);
    c.friction = borrow(m.friction);
    c.payload = borrow(m.payload);
    c.safe_mode = m.safe_mode;
  }
};
template <>
struct CSample<msg::ParamRequest> {
  adaptarm_msg_ParamRequest c{};
  void fill(const msg::ParamRequest& m) {
    c.request_id = m.request_id;
    copy_string(c.target, m.target);
    copy_string(c.name, m.name);
    c.values = borrow(m.values);
  }
};
template <>
struct CSample<msg::ParamEvent> {
  adaptarm_msg_ParamEvent c{};
  std::vector<adaptarm_msg_Parameter> parameters;
  void fill(const msg::ParamEvent& m) {
    c.request_id = m.request_id;
    copy_string(c.target, m.target);
    copy_string(c.name, m.name);
    c.accepted = m.accepted;
    copy_string(c.reason, m.reason);
    c.applied_at_seq = m.applied_at_seq;
    parameters.resize(m.parameters.size());
    for (std::size_t i = 0; i < m.parameters.size(); ++i) {
      copy_string(parameters[i].name, m.parameters[i].name);
      parameters[i].values = borrow(m.parameters[i].values);
    }
    c.parameters._maximum = c.parameters._length = static_cast<std::uint32_t>(parameters.size());
    c.parameters._buffer = parameters.data();
    c.parameters._release = false;
  }
};
template <>
struct CSample<msg::Disturbance> {
  adaptarm_msg_Disturbance c{};
  void fill(const msg::Disturbance& m) {
    c.stamp_ns = m.stamp_ns;
    copy_string(c.id, m.id);
    c.kind = static_cast<adaptarm_msg_DisturbanceKind>(m.kind);
    c.amplitude = borrow(m.amplitude);
    c.omega = m.omega;
    c.omega_end = m.omega_end;
    c.phase = m.phase;
    c.start_s = m.start_s;
    c.end_s = m.end_s;
    c.sample_period_s = m.sample_period_s;
    c.seed = m.seed;
    c.link = m.link;
    c.mass_kg = m.mass_kg;
    c.delay_s = m.delay_s;
  }
};
template <>
struct CSample<msg::Event> {
  adaptarm_msg_Event c{};
  void fill(const msg::Event& m) {
    c.stamp_ns = m.stamp_ns;
    c.seq = m.seq;
    copy_string(c.source, m.source);
    c.kind = static_cast<adaptarm_msg_EventKind>(m.kind);
    c.joint = m.joint;
    c.value = m.value;
    c.limit = m.limit;
    copy_string(c.detail, m.detail);
  }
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
    sample_.fill(message_);
    const dds_return_t rc = dds_write(writer, &sample_.c);
    if (rc < 0) return Status::error(cyclone_error("dds_write", rc));
    return Status::success();
  }

 private:
  T message_;
  CSample<T> sample_;
};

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

std::unique_ptr<SampleWriter> make_sample_writer(const std::string& type_name) {
  if (type_name == ros2::kJointStateTypeName) return std::make_unique<Ros2JointStateSampleWriter>();
  using TT = std::string_view;
  const TT name = type_name;
  if (name == TopicTraits<msg::JointState>::kTypeName) return std::make_unique<TypedSampleWriter<msg::JointState>>();
  if (name == TopicTraits<msg::JointCommand>::kTypeName) return std::make_unique<TypedSampleWriter<msg::JointCommand>>();
  if (name == TopicTraits<msg::ControllerStatus>::kTypeName) return std::make_unique<TypedSampleWriter<msg::ControllerStatus>>();
  if (name == TopicTraits<msg::PlantTruth>::kTypeName) return std::make_unique<TypedSampleWriter<msg::PlantTruth>>();
  if (name == TopicTraits<msg::ParamRequest>::kTypeName) return std::make_unique<TypedSampleWriter<msg::ParamRequest>>();
  if (name == TopicTraits<msg::ParamEvent>::kTypeName) return std::make_unique<TypedSampleWriter<msg::ParamEvent>>();
  if (name == TopicTraits<msg::Disturbance>::kTypeName) return std::make_unique<TypedSampleWriter<msg::Disturbance>>();
  if (name == TopicTraits<msg::Event>::kTypeName) return std::make_unique<TypedSampleWriter<msg::Event>>();
  throw std::invalid_argument("type_name: '" + type_name + "' is not an adaptarm topic type");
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

// ---- endpoints ---------------------------------------------------------------------------------

class CyclonePublisher final : public RawPublisher {
 public:
  CyclonePublisher(dds_entity_t participant, dds_entity_t publisher, const std::string& topic_name,
                   const std::string& type_name, const QosProfile& profile)
      : RawPublisher(topic_name, type_name), sample_writer_(make_sample_writer(type_name)) {
    topic_ = dds_create_topic(participant, &descriptor_of(type_name), topic_name.c_str(), nullptr,
                              nullptr);
    if (topic_ < 0) throw std::runtime_error(cyclone_error("create_topic '" + topic_name + "'", topic_));
    dds_listener_t* listener = dds_create_listener(this);
    dds_lset_publication_matched(listener, &CyclonePublisher::on_publication_matched);
    Qos qos(profile);
    writer_ = dds_create_writer(publisher, topic_, qos.get(), listener);
    dds_delete_listener(listener);
    if (writer_ < 0) {
      dds_delete(topic_);
      throw std::runtime_error(cyclone_error("create_writer '" + topic_name + "'", writer_));
    }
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
    topic_ = dds_create_topic(participant, &descriptor_of(type_name), topic_name.c_str(), nullptr,
                              nullptr);
    if (topic_ < 0) throw std::runtime_error(cyclone_error("create_topic '" + topic_name + "'", topic_));
    dds_listener_t* listener = dds_create_listener(this);
    dds_lset_data_available(listener, &CycloneSubscriber::on_data_available);
    dds_lset_subscription_matched(listener, &CycloneSubscriber::on_subscription_matched);
    dds_lset_liveliness_changed(listener, &CycloneSubscriber::on_liveliness_changed);
    Qos qos(profile);
    reader_ = dds_create_reader(subscriber, topic_, qos.get(), listener);
    dds_delete_listener(listener);
    if (reader_ < 0) {
      dds_delete(topic_);
      throw std::runtime_error(cyclone_error("create_reader '" + topic_name + "'", reader_));
    }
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
      DomainRegistry::instance().acquire(config.domain_id,
                                         cyclone_config_string(config.vendor_config_file));
      owns_domain_ = true;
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
  dds_entity_t participant_ = 0;
  dds_entity_t publisher_ = 0;
  dds_entity_t subscriber_ = 0;
};

}  // namespace

std::unique_ptr<Participant> make_cyclonedds_participant(const TransportConfig& config) {
  return std::make_unique<CycloneParticipant>(config);
}

}  // namespace adaptarm::transport::detail
