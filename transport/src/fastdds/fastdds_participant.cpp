// Fast DDS 2.9 backend (DDS API). Samples travel as the bytes of adaptarm's CDR codec through one
// TopicDataType that copies them (CdrBytesType): the codec's output equals fastddsgen's
// serializer byte for byte (tests/transport), it enforces the IDL bounds that Fast does not,
// and typed and raw endpoints then share one registered type per name.
// No TypeObject/TypeInformation is announced (Cyclone 0.10 drops discovery data carrying it).

#include "fastdds_backend.hpp"

#include <algorithm>
#include <cstring>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include <fastdds/dds/core/LoanableSequence.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/common/SerializedPayload.h>
#include <fastdds/rtps/transport/SocketTransportDescriptor.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include "../wall_clock.hpp"

namespace adaptarm::transport::detail {
namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::Duration_t;
using eprosima::fastrtps::rtps::InstanceHandle_t;
using eprosima::fastrtps::rtps::SerializedPayload_t;
using eprosima::fastrtps::types::ReturnCode_t;

/// What CdrBytesType reads from (write) and fills (take): serialized bytes incl. the header.
struct CdrSample {
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
  std::vector<std::uint8_t> received;  // storage for taken samples, capacity reused
};

class CdrBytesType final : public fdds::TopicDataType {
 public:
  CdrBytesType(const std::string& type_name, std::size_t max_size) {
    setName(type_name.c_str());
    m_typeSize = static_cast<std::uint32_t>(max_size);
    m_isGetKeyDefined = false;  // adaptarm types are keyless
  }
  bool serialize(void* data, SerializedPayload_t* payload) override {
    const auto* sample = static_cast<const CdrSample*>(data);
    if (sample->size > payload->max_size) return false;
    std::memcpy(payload->data, sample->data, sample->size);
    payload->length = static_cast<std::uint32_t>(sample->size);
    payload->encapsulation = CDR_LE;
    return true;
  }
  bool deserialize(SerializedPayload_t* payload, void* data) override {
    auto* sample = static_cast<CdrSample*>(data);
    sample->received.assign(payload->data, payload->data + payload->length);
    sample->data = sample->received.data();
    sample->size = sample->received.size();
    return true;
  }
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    const auto size = static_cast<std::uint32_t>(static_cast<const CdrSample*>(data)->size);
    return [size] { return size; };
  }
  void* createData() override { return new CdrSample(); }
  void deleteData(void* data) override { delete static_cast<CdrSample*>(data); }
  bool getKey(void*, InstanceHandle_t*, bool) override { return false; }
};

Duration_t to_duration(double seconds) { return Duration_t(static_cast<long double>(seconds)); }

/// Maps the policies DataWriterQos and DataReaderQos have in common. No DEADLINE policy: the
/// RawSubscriber watchdog supervises deadlines (Fast 2.9 truncates its deadline timer to whole
/// ms, and a 1 ms deadline becomes a 0 ms timer: a callback storm; docs/dds-interop.md).
template <class EndpointQos>
void apply_profile(const QosProfile& profile, EndpointQos& qos) {
  qos.reliability().kind = profile.reliability == QosProfile::Reliability::kReliable
                               ? fdds::RELIABLE_RELIABILITY_QOS
                               : fdds::BEST_EFFORT_RELIABILITY_QOS;
  qos.durability().kind = profile.durability == QosProfile::Durability::kTransientLocal
                              ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS
                              : fdds::VOLATILE_DURABILITY_QOS;
  // Resource limits follow the history, so the declared depth is the only limit (Fast's defaults,
  // 5000 samples and 400 per instance, are below the lockstep recorder's 16384; Fast 2.9 widens
  // them for keyless types today, which the conformance suite checks). adaptarm types are keyless.
  auto& limits = qos.resource_limits();
  limits.max_instances = 1;
  if (profile.history == QosProfile::History::kKeepAll) {
    qos.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
    limits.max_samples = fdds::LENGTH_UNLIMITED;
    limits.max_samples_per_instance = fdds::LENGTH_UNLIMITED;
  } else {
    qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    qos.history().depth = profile.depth;
    limits.max_samples = profile.depth;
    limits.max_samples_per_instance = profile.depth;
  }
  limits.allocated_samples = std::min(limits.allocated_samples, profile.depth);
  switch (profile.liveliness) {
    case QosProfile::Liveliness::kAutomatic:
      qos.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
      break;
    case QosProfile::Liveliness::kManualByParticipant:
      qos.liveliness().kind = fdds::MANUAL_BY_PARTICIPANT_LIVELINESS_QOS;
      break;
    case QosProfile::Liveliness::kManualByTopic:
      qos.liveliness().kind = fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS;
      break;
  }
  if (profile.lease_s) {
    qos.liveliness().lease_duration = to_duration(*profile.lease_s);
    qos.liveliness().announcement_period = to_duration(*profile.lease_s / 2.0);
  }
  // Data-sharing leaves /dev/shm/fast_datasharing_* behind after crashes that `fastdds shm clean`
  // does not remove, for no latency gain; the SHM transport stays on between Fast peers.
  qos.data_sharing().off();
}

constexpr std::uint32_t kSocketBuffer = 4u << 20;

// 4 MiB socket buffers for every participant, whatever its transports: with the system's 208 KiB
// a burst at lockstep speed overflowed them, and a Fast reader that has to wait for repairs falls
// ever further behind (docs/dds-interop.md, "Recorder"). Memory is all it costs.
void raise_socket_buffers(fdds::DomainParticipantQos& qos) {
  auto& transport = qos.transport();
  if (transport.listen_socket_buffer_size == 0) transport.listen_socket_buffer_size = kSocketBuffer;
  if (transport.send_socket_buffer_size == 0) transport.send_socket_buffer_size = kSocketBuffer;
  // A profile's own UDP/TCP descriptors carry their buffer sizes (0: the system default).
  for (const auto& descriptor : transport.user_transports) {
    if (auto socket = std::dynamic_pointer_cast<eprosima::fastdds::rtps::SocketTransportDescriptor>(descriptor)) {
      socket->receiveBufferSize = std::max(socket->receiveBufferSize, kSocketBuffer);
      socket->sendBufferSize = std::max(socket->sendBufferSize, kSocketBuffer);
    }
  }
}

// Fast DDS 2.9's UDP transport opens output channels for a remote reader's unicast locators only
// (UDPTransportInterface::OpenOutputChannels), yet its locator selection sends to a multicast
// locator that two matched readers share — Cyclone readers announce their participant's data
// multicast group on any multicast-capable interface. Debian's build has statistics and asserts
// on, so the first such send aborts the writer's process (OutputTrafficManager.hpp:87, "it !=
// collection_.end()"): a Fast plant with two Cyclone readers of joint_state on a LAN or a docker
// bridge, in 6 of 12 runs. With no room for remote multicast locators every send is unicast.
// docs/dds-interop.md, "Multicast".
void ignore_remote_multicast_locators(fdds::DomainParticipantQos& qos) {
  qos.allocation().locators.max_multicast_locators = 0;
}

// See TransportConfig::bulk_receiver: UDPv4 instead of the builtin SHM + UDPv4. Transports a
// profile chose are kept: a UDP-only participant among secure SHM+UDP peers made Fast 2.9's
// authentication handshakes stall far more often (docs/security.md).
void make_bulk_receiver(fdds::DomainParticipantQos& qos, bool profile_given) {
  if (!qos.transport().use_builtin_transports || profile_given) return;
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  qos.transport().user_transports.push_back(udp);
  qos.transport().use_builtin_transports = false;
}

class FastParticipant;

class FastPublisher final : public RawPublisher, private fdds::DataWriterListener {
 public:
  FastPublisher(FastParticipant& owner, const std::string& topic_name, const std::string& type_name,
                const QosProfile& qos);
  ~FastPublisher() override;

  Status publish(const std::uint8_t* data, std::size_t size) override {
    CdrSample sample;
    sample.data = data;
    sample.size = size;
    if (!writer_->write(&sample)) {
      return Status::error(topic_name() + ": Fast DDS refused the write of " +
                           std::to_string(size) + " bytes");
    }
    return Status::success();
  }

  bool wait_for_acknowledgments(std::chrono::milliseconds timeout) override {
    const auto ms = timeout.count();
    return writer_->wait_for_acknowledgments(
               eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(ms / 1000),
                                              static_cast<std::uint32_t>((ms % 1000) * 1000000))) ==
           ReturnCode_t::RETCODE_OK;
  }
  bool paces_to_slow_readers() const override { return false; }  // keep-last overwrites, never waits

 private:
  void on_publication_matched(fdds::DataWriter*,
                              const fdds::PublicationMatchedStatus& status) override {
    set_matched_count(status.current_count);
  }

  FastParticipant& owner_;
  fdds::Topic* topic_ = nullptr;
  fdds::DataWriter* writer_ = nullptr;
};

class FastSubscriber final : public RawSubscriber, private fdds::DataReaderListener {
 public:
  FastSubscriber(FastParticipant& owner, const std::string& topic_name,
                 const std::string& type_name, const QosProfile& qos, RawCallbacks callbacks);
  ~FastSubscriber() override;

 private:
  // One loaned batch per notification rather than take_next_sample() per sample: every take
  // walks the reader's history, with a gettid syscall per change in Debian's Fast 2.9 build
  // (perf), which is what a reader waiting for repairs spends its time on.
  void on_data_available(fdds::DataReader* reader) override {
    for (;;) {
      fdds::LoanableSequence<CdrSample> samples;
      fdds::SampleInfoSeq infos;
      if (reader->take(samples, infos) != ReturnCode_t::RETCODE_OK) return;
      const auto count = infos.length();
      if (count == 0) {  // never seen, but a loop that cannot end on it must not exist
        reader->return_loan(samples, infos);
        return;
      }
      for (fdds::LoanableCollection::size_type i = 0; i < count; ++i) {
        const fdds::SampleInfo& info = infos[i];
        if (!info.valid_data) continue;
        const std::int64_t received = info.reception_timestamp.to_ns();
        deliver(RawSample{samples[i].data, samples[i].size, info.source_timestamp.to_ns(),
                          received > 0 ? received : wall_clock_ns()});
      }
      reader->return_loan(samples, infos);
    }
  }
  void on_subscription_matched(fdds::DataReader*,
                               const fdds::SubscriptionMatchedStatus& status) override {
    set_matched_count(status.current_count);
  }
  void on_liveliness_changed(fdds::DataReader*,
                             const fdds::LivelinessChangedStatus& status) override {
    report_liveliness(status.alive_count, status.not_alive_count);
  }

  FastParticipant& owner_;
  fdds::Topic* topic_ = nullptr;
  fdds::DataReader* reader_ = nullptr;
};

class FastParticipant final : public Participant {
 public:
  explicit FastParticipant(const TransportConfig& config) : Participant(config) {
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    fdds::DomainParticipantQos qos;
    {
      std::lock_guard<std::mutex> lock(factory_mutex());
      // load_profiles() applies FASTRTPS_DEFAULT_PROFILES_FILE; a copy of PARTICIPANT_QOS_DEFAULT
      // would silently ignore it.
      factory->load_profiles();
      qos = factory->get_default_participant_qos();
      if (!config.vendor_config_file.empty()) {
        // Fast DDS keeps loaded profiles per process by name, and the first file's
        // 'adaptarm_participant' wins: a second participant with another file would silently get
        // the first one's QoS (a secure profile after a plain one: no security). Forget the
        // earlier file's profiles first; participants already made keep their QoS.
        if (!last_config_file().empty() && last_config_file() != config.vendor_config_file) {
          eprosima::fastrtps::xmlparser::XMLProfileManager::DeleteInstance();
        }
        last_config_file() = config.vendor_config_file;
        if (factory->load_XML_profiles_file(config.vendor_config_file) != ReturnCode_t::RETCODE_OK) {
          throw std::runtime_error("TransportConfig.vendor_config_file: Fast DDS cannot load '" +
                                   config.vendor_config_file + "' as an XML profiles file");
        }
        if (factory->get_participant_qos_from_profile(kFastDdsParticipantProfile, qos) !=
            ReturnCode_t::RETCODE_OK) {
          throw std::runtime_error("TransportConfig.vendor_config_file: '" +
                                   config.vendor_config_file + "' has no participant profile '" +
                                   kFastDdsParticipantProfile + "'");
        }
      }
    }
    qos.name("adaptarm");
    for (const auto& property : qos.properties().properties()) {
      if (property.name() == "dds.sec.auth.plugin" && !property.value().empty()) secure_ = true;
    }
    if (config.bulk_receiver) make_bulk_receiver(qos, /*profile_given=*/!config.vendor_config_file.empty());
    raise_socket_buffers(qos);
    ignore_remote_multicast_locators(qos);
    participant_ = factory->create_participant(config.domain_id, qos);
    if (participant_ == nullptr) {
      throw std::runtime_error("fastdds: create_participant failed for domain " +
                               std::to_string(config.domain_id));
    }
    fdds::PublisherQos publisher_qos = participant_->get_default_publisher_qos();
    fdds::SubscriberQos subscriber_qos = participant_->get_default_subscriber_qos();
    if (!config.partition.empty()) {
      publisher_qos.partition().push_back(config.partition.c_str());
      subscriber_qos.partition().push_back(config.partition.c_str());
    }
    publisher_ = participant_->create_publisher(publisher_qos);
    subscriber_ = participant_->create_subscriber(subscriber_qos);
    if (publisher_ == nullptr || subscriber_ == nullptr) {
      destroy();
      throw std::runtime_error("fastdds: cannot create publisher/subscriber in domain " +
                               std::to_string(config.domain_id));
    }
  }
  ~FastParticipant() override { destroy(); }

  bool secure() const override { return secure_; }
  std::string guid() const override {
    std::ostringstream text;
    text << participant_->guid();
    return text.str();
  }

  fdds::Publisher* publisher() const { return publisher_; }
  fdds::Subscriber* subscriber() const { return subscriber_; }

  /// One Topic per name and participant (Fast refuses a second create_topic), shared by count.
  fdds::Topic* acquire_topic(const std::string& topic_name, const std::string& type_name) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = topics_.find(topic_name);
    if (it != topics_.end()) {
      if (it->second.topic->get_type_name() != type_name) {
        throw std::invalid_argument("fastdds: topic '" + topic_name + "' already has type '" +
                                    it->second.topic->get_type_name() + "', not '" + type_name +
                                    "'");
      }
      ++it->second.users;
      return it->second.topic;
    }
    if (participant_->find_type(type_name).empty()) {
      fdds::TypeSupport type(new CdrBytesType(type_name, *cdr_max_encoded_size(type_name)));
      if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
        throw std::runtime_error("fastdds: register_type failed for '" + type_name + "'");
      }
    }
    fdds::Topic* topic = participant_->create_topic(topic_name, type_name, fdds::TOPIC_QOS_DEFAULT);
    if (topic == nullptr) {
      throw std::runtime_error("fastdds: create_topic failed for '" + topic_name + "'");
    }
    topics_[topic_name] = TopicUse{topic, 1};
    return topic;
  }
  void release_topic(fdds::Topic* topic) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = topics_.find(topic->get_name());
    if (it == topics_.end() || --it->second.users > 0) return;
    participant_->delete_topic(topic);
    topics_.erase(it);
  }

 protected:
  std::unique_ptr<RawSubscriber> make_raw_subscriber(const std::string& topic_name,
                                                     const std::string& type_name,
                                                     const QosProfile& qos,
                                                     RawCallbacks callbacks) override {
    return std::make_unique<FastSubscriber>(*this, topic_name, type_name, qos,
                                            std::move(callbacks));
  }
  std::unique_ptr<RawPublisher> make_raw_publisher(const std::string& topic_name,
                                                   const std::string& type_name,
                                                   const QosProfile& qos) override {
    return std::make_unique<FastPublisher>(*this, topic_name, type_name, qos);
  }

 private:
  struct TopicUse {
    fdds::Topic* topic = nullptr;
    int users = 0;
  };
  // The factory's profile state is process-wide.
  /// The vendor config file whose profiles Fast DDS holds now (guarded by factory_mutex()).
  static std::string& last_config_file() {
    static std::string path;
    return path;
  }
  static std::mutex& factory_mutex() {
    static std::mutex mutex;
    return mutex;
  }
  void destroy() {
    if (participant_ == nullptr) return;
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
    participant_ = nullptr;
  }

  fdds::DomainParticipant* participant_ = nullptr;
  bool secure_ = false;  // the profile loads an authentication plugin
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, TopicUse> topics_;
};

FastPublisher::FastPublisher(FastParticipant& owner, const std::string& topic_name,
                             const std::string& type_name, const QosProfile& qos)
    : RawPublisher(topic_name, type_name), owner_(owner) {
  topic_ = owner_.acquire_topic(topic_name, type_name);
  fdds::DataWriterQos writer_qos = owner_.publisher()->get_default_datawriter_qos();
  apply_profile(qos, writer_qos);
  // Fast's default 3 s heartbeat leaves a lost sample unrepaired for > 1 s; it also
  // paces how fast a lockstep loop's flow-control wait sees its readers' acknowledgements.
  // Heartbeats stop once everything is acknowledged, so an idle writer sends none.
  writer_qos.reliable_writer_qos().times.heartbeatPeriod = to_duration(0.01);
  writer_ = owner_.publisher()->create_datawriter(topic_, writer_qos, this);
  if (writer_ == nullptr) {
    owner_.release_topic(topic_);
    throw std::runtime_error("fastdds: create_datawriter failed for '" + topic_name + "'");
  }
}

FastPublisher::~FastPublisher() {
  owner_.publisher()->delete_datawriter(writer_);
  owner_.release_topic(topic_);
}

FastSubscriber::FastSubscriber(FastParticipant& owner, const std::string& topic_name,
                               const std::string& type_name, const QosProfile& qos,
                               RawCallbacks callbacks)
    : RawSubscriber(topic_name, type_name, qos, std::move(callbacks)), owner_(owner) {
  topic_ = owner_.acquire_topic(topic_name, type_name);
  fdds::DataReaderQos reader_qos = owner_.subscriber()->get_default_datareader_qos();
  apply_profile(qos, reader_qos);
  reader_ = owner_.subscriber()->create_datareader(topic_, reader_qos, this);
  if (reader_ == nullptr) {
    owner_.release_topic(topic_);
    throw std::runtime_error("fastdds: create_datareader failed for '" + topic_name + "'");
  }
}

FastSubscriber::~FastSubscriber() {
  close();
  reader_->set_listener(nullptr);
  owner_.subscriber()->delete_datareader(reader_);
  owner_.release_topic(topic_);
}

}  // namespace

std::unique_ptr<Participant> make_fastdds_participant(const TransportConfig& config) {
  return std::make_unique<FastParticipant>(config);
}

}  // namespace adaptarm::transport::detail
