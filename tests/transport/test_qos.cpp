// QoS defaults of SPEC §4, validation errors and vendor selection.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>

#include <stdlib.h>

#include "adaptarm/transport/builtin_backends.hpp"
#include "adaptarm/transport/participant.hpp"
#include "adaptarm/transport/qos.hpp"

namespace adaptarm::transport {
namespace {

using R = QosProfile::Reliability;
using D = QosProfile::Durability;
using H = QosProfile::History;

TEST(DefaultQos, JointStateIsReliableInLockstepAndBestEffortInRealtime) {
  const QosProfile lockstep = TopicTraits<msg::JointState>::default_qos(ClockMode::kLockstep, 0.001);
  const QosProfile realtime = TopicTraits<msg::JointState>::default_qos(ClockMode::kRealtime, 0.001);
  EXPECT_EQ(lockstep.reliability, R::kReliable);
  EXPECT_EQ(realtime.reliability, R::kBestEffort);
  for (const QosProfile& q : {lockstep, realtime}) {
    EXPECT_EQ(q.history, H::kKeepLast);
    EXPECT_EQ(q.depth, 1);
    ASSERT_TRUE(q.deadline_s.has_value());
    EXPECT_DOUBLE_EQ(*q.deadline_s, 0.002);
  }
}

TEST(DefaultQos, JointCommandDeadlineIsThreePeriods) {
  const QosProfile q = default_qos(topics::kJointCommand, ClockMode::kRealtime, 0.004);
  EXPECT_EQ(q.reliability, R::kBestEffort);
  ASSERT_TRUE(q.deadline_s.has_value());
  EXPECT_DOUBLE_EQ(*q.deadline_s, 0.012);
}

TEST(DefaultQos, EventTopicsFollowTheContract) {
  const auto q = [](std::string_view t) { return default_qos(t, ClockMode::kLockstep, 0.001); };
  EXPECT_EQ(q(topics::kControllerStatus).reliability, R::kBestEffort);
  EXPECT_EQ(q(topics::kPlantTruth).reliability, R::kBestEffort);
  EXPECT_EQ(q(topics::kParamRequest).history, H::kKeepAll);
  EXPECT_EQ(q(topics::kParamRequest).reliability, R::kReliable);
  EXPECT_EQ(q(topics::kParamEvent).durability, D::kTransientLocal);
  EXPECT_EQ(q(topics::kParamEvent).reliability, R::kReliable);
  // One writer per process on a keyless topic: writers keep their last set, readers keep all.
  EXPECT_EQ(q(topics::kParamEvent).history, H::kKeepLast);
  EXPECT_TRUE(q(topics::kParamEvent).reader_keeps_all);
  EXPECT_EQ(reader_qos(q(topics::kParamEvent)).history, H::kKeepAll);
  for (auto topic : {topics::kJointState, topics::kJointCommand, topics::kControllerStatus, topics::kPlantTruth,
                     topics::kParamRequest, topics::kEvent, topics::kDisturbance}) {
    EXPECT_FALSE(q(topic).reader_keeps_all) << topic;
    EXPECT_EQ(reader_qos(q(topic)).history, q(topic).history) << topic;
  }
  EXPECT_EQ(q(topics::kEvent).history, H::kKeepAll);
  EXPECT_EQ(q(topics::kDisturbance).durability, D::kTransientLocal);
  EXPECT_EQ(q(topics::kDisturbance).history, H::kKeepAll);
  EXPECT_FALSE(q(topics::kEvent).deadline_s.has_value());
}

TEST(DefaultQos, UnknownTopicAndBadPeriodAreRefused) {
  EXPECT_THROW(default_qos("joint_states", ClockMode::kLockstep, 0.001), std::invalid_argument);
  try {
    default_qos(topics::kJointState, ClockMode::kLockstep, 0.0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("period_s"), std::string::npos) << e.what();
  }
}

TEST(ValidateQos, ErrorsNameFieldAndValue) {
  QosProfile q;
  q.depth = 0;
  try {
    validate_qos(q);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "QosProfile.depth: keep-last depth must be >= 1, got 0");
  }
  q = QosProfile{};
  q.deadline_s = -1.0;
  EXPECT_THROW(validate_qos(q), std::invalid_argument);
  q = QosProfile{};
  q.history = H::kKeepAll;
  q.depth = 0;  // ignored for keep-all
  EXPECT_NO_THROW(validate_qos(q));
}

TEST(Vendors, NamesRoundTripAndUnknownIsRefused) {
  for (Vendor v : {Vendor::kInMemory, Vendor::kFastDds, Vendor::kCycloneDds}) {
    EXPECT_EQ(vendor_from_string(to_string(v)), v);
  }
  EXPECT_EQ(vendor_from_string("cyclone"), Vendor::kCycloneDds);
  try {
    vendor_from_string("opendds");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'opendds'"), std::string::npos);
  }
}

TEST(Vendors, InMemoryIsAlwaysAvailableAndEnvSelectsTheDefault) {
  register_builtin_backends();
  const auto vendors = available_vendors();
  ASSERT_FALSE(vendors.empty());
  EXPECT_EQ(vendors.front(), Vendor::kInMemory);
  ::setenv("ADAPTARM_DDS", "inmemory", 1);
  EXPECT_EQ(default_vendor(), Vendor::kInMemory);
  ::setenv("ADAPTARM_DDS", "nonsense", 1);
  EXPECT_THROW(default_vendor(), std::invalid_argument);
  ::unsetenv("ADAPTARM_DDS");
}

TEST(Vendors, BadParticipantConfigIsRefused) {
  TransportConfig config;
  config.domain_id = 300;
  EXPECT_THROW(make_participant(config), std::invalid_argument);
  config.domain_id = 1;
  auto participant = make_participant(config);
  QosProfile bad;
  bad.depth = -3;
  EXPECT_THROW(participant->create_publisher<msg::Event>(bad), std::invalid_argument);
  EXPECT_THROW(participant->create_raw_publisher("event", "adaptarm::msg::Nope", QosProfile{}),
               std::invalid_argument);
}

}  // namespace
}  // namespace adaptarm::transport

namespace adaptarm::transport {
namespace {

// A vendor that is not built fails the test (as everywhere else), instead of passing unchecked.
bool available(Vendor vendor) {
  register_builtin_backends();
  const auto vendors = available_vendors();
  const bool built = std::find(vendors.begin(), vendors.end(), vendor) != vendors.end();
  if (!built) ADD_FAILURE() << to_string(vendor) << " backend not built (tools/setup.sh installs it)";
  return built;
}

TEST(VendorConfig, ShippedConfigFilesLoad) {
  for (const auto& [vendor, file] : {std::pair{Vendor::kFastDds, "fastdds_udp_only.xml"},
                                     std::pair{Vendor::kCycloneDds, "cyclonedds.xml"}}) {
    if (!available(vendor)) continue;
    TransportConfig config;
    config.vendor = vendor;
    config.domain_id = 224;
    config.vendor_config_file = std::string(ADAPTARM_SOURCE_DIR) + "/config/qos/" + file;
    EXPECT_NO_THROW(make_participant(config)) << file;
  }
}

/// The Fast DDS shared-memory files this process has mapped (/proc/self/maps): the segment and
/// port files of the SHM transport live in /dev/shm, named fastrtps_*.
int mapped_fastdds_shm_files() {
  std::ifstream maps("/proc/self/maps");
  std::set<std::string> files;
  for (std::string line; std::getline(maps, line);) {
    const auto at = line.find("/dev/shm/fastrtps_");
    if (at != std::string::npos) files.insert(line.substr(at));
  }
  return static_cast<int>(files.size());
}

/// A participant of `config` with a matched writer and reader of `event` that exchanged a sample.
std::unique_ptr<Participant> exchanging_participant(const TransportConfig& config) {
  auto participant = make_participant(config);
  QosProfile qos = default_qos(topics::kEvent, ClockMode::kLockstep, 0.001);
  auto writer = participant->create_publisher<msg::Event>(qos);
  auto reader = participant->create_subscriber<msg::Event>(qos);
  EXPECT_TRUE(writer->wait_for_matched(1, std::chrono::seconds(20)));
  msg::Event e;
  e.detail = "udp only";
  EXPECT_TRUE(writer->publish(e));
  bool got = false;
  for (int i = 0; i < 100 && !got; ++i) {
    reader->wait_for_data(std::chrono::milliseconds(100));
    for (const auto& m : reader->take_all()) got = got || m.detail == "udp only";
  }
  EXPECT_TRUE(got) << "no sample through the participant";
  return participant;
}

// The UDP-only profile takes effect: a participant made with it maps no shared-memory file
// (and still delivers), where the same participant with Fast DDS's builtin transports maps its
// SHM segment and ports (the check can see SHM when it is there). Each gtest runs in its own
// process (gtest_discover_tests), so no other participant's files are mapped here.
TEST(VendorConfig, FastDdsUdpOnlyProfileUsesNoSharedMemory) {
  if (!available(Vendor::kFastDds)) return;
  ASSERT_EQ(mapped_fastdds_shm_files(), 0) << "a Fast DDS participant already exists in this process";
  TransportConfig config;
  config.vendor = Vendor::kFastDds;
  config.domain_id = 227;
  config.vendor_config_file = std::string(ADAPTARM_SOURCE_DIR) + "/config/qos/fastdds_udp_only.xml";
  {
    const auto udp_only = exchanging_participant(config);
    EXPECT_EQ(mapped_fastdds_shm_files(), 0) << "fastdds_udp_only.xml: the participant uses shared memory";
  }
  config.vendor_config_file.clear();
  const auto builtin = exchanging_participant(config);
  EXPECT_GT(mapped_fastdds_shm_files(), 0) << "the builtin transports mapped no /dev/shm/fastrtps_* file: "
                                              "the check above cannot tell";
}

/// The local UDP ports bound by any socket of this network namespace (/proc/net/udp, IPv4).
std::set<int> bound_udp_ports() {
  std::ifstream table("/proc/net/udp");
  std::set<int> ports;
  std::string line;
  std::getline(table, line);  // header
  while (std::getline(table, line)) {
    std::istringstream fields(line);
    std::string slot, local;
    fields >> slot >> local;  // "0100007F:F1CC"
    const auto colon = local.find(':');
    if (colon != std::string::npos) ports.insert(std::stoi(local.substr(colon + 1), nullptr, 16));
  }
  return ports;
}

/// A fresh directory under TMPDIR, removed with the object.
struct TempDir {
  std::string path;
  TempDir() {
    const char* base = std::getenv("TMPDIR");
    std::string pattern = std::string(base != nullptr && *base != '\0' ? base : "/tmp") + "/adaptarm_secure_profile.XXXXXX";
    if (mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp " + pattern + " failed");
    path = pattern;
  }
  ~TempDir() { std::filesystem::remove_all(path); }
};

/// A fresh set of the stack's secure identities (tools/security/make_identities.sh); the plant's
/// Fast DDS profile is `path + "/plant/fastdds.xml"`.
struct SecureIdentities : TempDir {
  SecureIdentities() {
    const std::string make =
        std::string(ADAPTARM_SOURCE_DIR) + "/tools/security/make_identities.sh " + path + " > /dev/null";
    if (std::system(make.c_str()) != 0) throw std::runtime_error(make + " failed");
  }
};

// The secure Fast DDS profile (tools/security/make_identities.sh) takes in discovery on one
// port: the RTPS metatraffic multicast port (7400 + 250·d) stays unbound, the participant's own
// unicast discovery port is bound. On two ports Fast DDS 2.9.1 handles newly discovered
// participants on two threads at once and now and then mismatches one peer's handshake endpoints
// for good (docs/security.md). The same participant without the profile binds the multicast
// port: the check can see it when it is there. Domain 218 is this test's alone.
TEST(VendorConfig, FastDdsSecureProfileTakesDiscoveryOnOnePort) {
  if (!available(Vendor::kFastDds)) return;
  const SecureIdentities ids;
  constexpr int kDomain = 218;
  constexpr int kMulticastPort = 7400 + 250 * kDomain;  // RTPS default port mapping
  // A participant's unicast discovery port is kMulticastPort + 10 + 2·(its index); the index
  // counts up in a process (the earlier tests' participants took some).
  auto bound_discovery_ports = [](const std::set<int>& ports) {
    return std::count_if(ports.begin(), ports.end(), [](int port) {
      const int offset = port - kMulticastPort - 10;
      return offset >= 0 && offset < 240 && offset % 2 == 0;
    });
  };
  TransportConfig config;
  config.vendor = Vendor::kFastDds;
  config.domain_id = kDomain;
  config.vendor_config_file = ids.path + "/plant/fastdds.xml";
  {
    const auto secure = make_participant(config);
    ASSERT_TRUE(secure->secure()) << config.vendor_config_file << " loads no authentication plugin";
    const auto ports = bound_udp_ports();
    EXPECT_EQ(ports.count(kMulticastPort), 0u) << "the secure profile's participant bound the multicast port " << kMulticastPort;
    EXPECT_EQ(bound_discovery_ports(ports), 1) << "the secure profile's participant bound no unicast discovery port";
  }
  config.vendor_config_file.clear();
  const auto plain = make_participant(config);
  EXPECT_EQ(bound_udp_ports().count(kMulticastPort), 1u)
      << "a default participant bound no multicast port " << kMulticastPort << ": the check above cannot tell";
}

// Fast DDS registers a file's profiles per process by name, and every adaptarm file names its
// participant profile 'adaptarm_participant': a later file must still get its own (here: secure
// after plain, plain after secure). Domain 229 is this test's alone.
TEST(VendorConfig, EachFastDdsParticipantGetsItsOwnFilesProfileInOneProcess) {
  if (!available(Vendor::kFastDds)) return;
  const SecureIdentities ids;
  TransportConfig config;
  config.vendor = Vendor::kFastDds;
  config.domain_id = 229;
  const std::string plain = std::string(ADAPTARM_SOURCE_DIR) + "/config/qos/fastdds_udp_only.xml";
  const std::string secure = ids.path + "/plant/fastdds.xml";
  for (const std::string& file : {plain, secure, plain, secure}) {
    config.vendor_config_file = file;
    const auto participant = make_participant(config);
    EXPECT_EQ(participant->secure(), file == secure) << file;
  }
}

TEST(VendorConfig, MissingFileIsReportedWithItsName) {
  for (Vendor vendor : {Vendor::kFastDds, Vendor::kCycloneDds}) {
    if (!available(vendor)) continue;
    TransportConfig config;
    config.vendor = vendor;
    config.domain_id = 225;
    config.vendor_config_file = "/nonexistent/adaptarm.xml";
    try {
      make_participant(config);
      ADD_FAILURE() << to_string(vendor) << " accepted a missing config file";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("/nonexistent/adaptarm.xml"), std::string::npos)
          << e.what();
    }
  }
}

}  // namespace
}  // namespace adaptarm::transport
