// One conformance suite run against every available backend, plus mixed-vendor pairs and the
// Cyclone serializer byte check. Each test uses a domain from its name and a topic prefix of its
// process, so parallel ctest processes never see each other's samples. Waits are on conditions with generous timeouts
// (discovery can take ~3 s); nothing sleeps.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdlib>
#include <functional>
#include <mutex>
#include <string>
#include <tuple>
#include <vector>

#include "adaptarm/transport/builtin_backends.hpp"
#include "adaptarm/transport/participant.hpp"
#include "test_domain.hpp"
#include "test_samples.hpp"

namespace adaptarm::transport {
namespace {

using testing::make_sample;
using namespace std::chrono_literals;
constexpr auto kMatchTimeout = 10s;
constexpr auto kDataTimeout = 10s;

std::vector<Vendor> vendors() {
  register_builtin_backends();
  return available_vendors();
}

/// Distinct per test and process: the prefix from the pid (what keeps tests apart), the domain from
/// the test name (spreads discovery traffic; 10..29, below the ephemeral ports: docs/testing.md).
TransportConfig config_for(Vendor vendor) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string name = std::string(info->test_suite_name()) + "." + info->name();
  TransportConfig config;
  config.vendor = vendor;
  config.domain_id = adaptarm::testing::test_domain(10 + int(std::hash<std::string>{}(name) % 20));
  config.topic_prefix = "adaptarm_test_" + std::to_string(::getpid()) + "/";
  return config;
}

QosProfile reliable_keep_all() {
  QosProfile q;
  q.history = QosProfile::History::kKeepAll;
  return q;
}

/// Blocks until pred() holds (re-checked on every notify) or the timeout passes.
class Latch {
 public:
  void notify(const std::function<void()>& change) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      change();
    }
    cv_.notify_all();
  }
  bool wait(const std::function<bool()>& pred, std::chrono::seconds timeout = kDataTimeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, timeout, pred);
  }
  std::mutex& mutex() { return mutex_; }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
};

/// Waits until `count` samples are queued in total, returning all of them.
template <class T>
std::vector<T> take_n(Subscriber<T>& sub, std::size_t count) {
  std::vector<T> all;
  const auto deadline = std::chrono::steady_clock::now() + kDataTimeout;
  while (all.size() < count && std::chrono::steady_clock::now() < deadline) {
    if (!sub.wait_for_data(100ms)) continue;
    for (T& m : sub.take_all()) all.push_back(std::move(m));
  }
  return all;
}

/// Takes until the sample with seq `last` arrived (or kDataTimeout), returning everything taken.
template <class T>
std::vector<T> take_through_seq(Subscriber<T>& sub, std::uint64_t last) {
  std::vector<T> all;
  const auto deadline = std::chrono::steady_clock::now() + kDataTimeout;
  while ((all.empty() || all.back().seq != last) && std::chrono::steady_clock::now() < deadline) {
    if (!sub.wait_for_data(100ms)) continue;
    for (T& m : sub.take_all()) all.push_back(std::move(m));
  }
  return all;
}

class Conformance : public ::testing::TestWithParam<Vendor> {
 protected:
  void SetUp() override {
    writer_side_ = make_participant(config_for(GetParam()));
    reader_side_ = make_participant(config_for(GetParam()));
  }
  void TearDown() override {
    reader_side_.reset();
    writer_side_.reset();
  }

  template <class T>
  void expect_round_trip() {
    SCOPED_TRACE(std::string(TopicTraits<T>::kTypeName));
    auto sub = reader_side_->create_subscriber<T>(reliable_keep_all());
    auto pub = writer_side_->create_publisher<T>(reliable_keep_all());
    ASSERT_TRUE(pub->wait_for_matched(1, kMatchTimeout));
    ASSERT_TRUE(sub->wait_for_matched(1, kMatchTimeout));
    const T sample = make_sample<T>(5);
    const Status status = pub->publish(sample);
    ASSERT_TRUE(status.ok()) << status.message();
    const std::vector<T> got = take_n(*sub, 1);
    ASSERT_EQ(got.size(), 1u);
    EXPECT_EQ(got[0], sample);
    EXPECT_EQ(sub->decode_error_count(), 0u);
  }

  std::unique_ptr<Participant> writer_side_;
  std::unique_ptr<Participant> reader_side_;
};

TEST_P(Conformance, EveryMessageTypeArrivesFieldForField) {
  testing::for_each_topic_type([&](const auto* type) { expect_round_trip<std::decay_t<decltype(*type)>>(); });
}

TEST_P(Conformance, KeepLastOneQueuesOnlyTheNewestSample) {
  QosProfile qos;  // reliable keep-last 1, as the lockstep loop uses
  auto sub = reader_side_->create_subscriber<msg::JointState>(qos);
  auto pub = writer_side_->create_publisher<msg::JointState>(qos);
  ASSERT_TRUE(pub->wait_for_matched(1, kMatchTimeout));
  for (std::uint64_t seq = 1; seq <= 5; ++seq) ASSERT_TRUE(pub->publish(make_sample<msg::JointState>(seq)).ok());
  std::uint64_t newest = 0;
  const auto deadline = std::chrono::steady_clock::now() + kDataTimeout;
  while (newest < 5 && std::chrono::steady_clock::now() < deadline) {
    if (!sub->wait_for_data(100ms)) continue;
    const std::vector<msg::JointState> queued = sub->take_all();
    ASSERT_EQ(queued.size(), 1u);  // depth 1: never more than one queued
    EXPECT_GT(queued[0].seq, newest);
    newest = queued[0].seq;
  }
  EXPECT_EQ(newest, 5u);
  EXPECT_FALSE(sub->take_latest().has_value());
}

TEST_P(Conformance, TakeLatestReturnsTheNewestAndEmptiesTheQueue) {
  QosProfile qos;
  qos.depth = 4;
  auto sub = reader_side_->create_subscriber<msg::JointCommand>(qos);
  auto pub = writer_side_->create_publisher<msg::JointCommand>(reliable_keep_all());
  ASSERT_TRUE(pub->wait_for_matched(1, kMatchTimeout));
  for (std::uint64_t seq = 1; seq <= 3; ++seq) ASSERT_TRUE(pub->publish(make_sample<msg::JointCommand>(seq)).ok());
  std::optional<msg::JointCommand> latest;
  const auto deadline = std::chrono::steady_clock::now() + kDataTimeout;
  while (!(latest && latest->seq == 3) && std::chrono::steady_clock::now() < deadline) {
    if (sub->wait_for_data(100ms)) latest = sub->take_latest();
  }
  ASSERT_TRUE(latest.has_value());
  EXPECT_EQ(*latest, make_sample<msg::JointCommand>(3));
  EXPECT_TRUE(sub->take_all().empty());
}

TEST_P(Conformance, ReliableKeepAllDeliversEverySampleInOrder) {
  auto sub = reader_side_->create_subscriber<msg::Event>(reliable_keep_all());
  auto pub = writer_side_->create_publisher<msg::Event>(reliable_keep_all());
  ASSERT_TRUE(pub->wait_for_matched(1, kMatchTimeout));
  ASSERT_TRUE(sub->wait_for_matched(1, kMatchTimeout));
  constexpr std::uint64_t kCount = 300;
  for (std::uint64_t seq = 1; seq <= kCount; ++seq) {
    ASSERT_TRUE(pub->publish(make_sample<msg::Event>(seq)).ok());
  }
  const std::vector<msg::Event> got = take_n(*sub, kCount);
  ASSERT_EQ(got.size(), kCount);
  for (std::uint64_t i = 0; i < kCount; ++i) EXPECT_EQ(got[i].seq, i + 1);
}

TEST_P(Conformance, TransientLocalLateJoinerGetsTheLastSample) {
  QosProfile qos;
  qos.durability = QosProfile::Durability::kTransientLocal;  // keep-last 1, as param_event
  auto pub = writer_side_->create_publisher<msg::ParamEvent>(qos);
  for (std::uint64_t seq = 1; seq <= 3; ++seq) ASSERT_TRUE(pub->publish(make_sample<msg::ParamEvent>(seq)).ok());
  auto late = reader_side_->create_subscriber<msg::ParamEvent>(qos);
  ASSERT_TRUE(late->wait_for_matched(1, kMatchTimeout));
  ASSERT_TRUE(late->wait_for_data(kDataTimeout));
  const std::vector<msg::ParamEvent> got = late->take_all();
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0], make_sample<msg::ParamEvent>(3));
}

// param_event has a writer per process (controller, plant, supervisor) on one keyless topic. A
// late `adaptarm param` or bridge must get the current set of each, even when they arrive at once:
// a keep-last 1 reader history would keep one of them (the reader keeps all, reader_keeps_all).
TEST_P(Conformance, ParamEventLateJoinerGetsTheCurrentSetOfEveryWriter) {
  const QosProfile qos = default_qos(topics::kParamEvent, ClockMode::kLockstep, 1e-3);
  auto controller = writer_side_->create_publisher<msg::ParamEvent>(qos);
  auto plant = writer_side_->create_publisher<msg::ParamEvent>(qos);
  for (std::uint64_t seq = 1; seq <= 3; ++seq) {
    msg::ParamEvent c = make_sample<msg::ParamEvent>(seq), p = make_sample<msg::ParamEvent>(seq);
    p.target = "plant";
    ASSERT_TRUE(controller->publish(c).ok());
    ASSERT_TRUE(plant->publish(p).ok());
  }
  auto late = reader_side_->create_subscriber<msg::ParamEvent>(qos);
  ASSERT_TRUE(late->wait_for_matched(2, kMatchTimeout));
  ASSERT_TRUE(controller->wait_for_matched(1, kMatchTimeout));
  ASSERT_TRUE(plant->wait_for_matched(1, kMatchTimeout));
  // Both histories delivered before the first take.
  ASSERT_TRUE(controller->wait_for_acknowledgments(std::chrono::milliseconds(10000)));
  ASSERT_TRUE(plant->wait_for_acknowledgments(std::chrono::milliseconds(10000)));
  std::vector<msg::ParamEvent> got = late->take_all();
  ASSERT_EQ(got.size(), 2u);
  if (got[0].target != "controller") std::swap(got[0], got[1]);
  EXPECT_EQ(got[0], make_sample<msg::ParamEvent>(3));  // each writer's last sample only
  EXPECT_EQ(got[1].target, "plant");
  EXPECT_EQ(got[1].request_id, 3u);
}

// The lockstep recorder relies on the writer keeping its whole declared depth (16384) for a
// reader that fell behind. Fast DDS's default resource limits (400 per instance) used to cap it.
TEST_P(Conformance, TransientLocalLateJoinerGetsTheWholeKeepLastDepth) {
  constexpr int kDepth = 2000;
  constexpr std::uint64_t kPublished = kDepth + 500;
  QosProfile qos;
  qos.durability = QosProfile::Durability::kTransientLocal;
  qos.depth = kDepth;
  auto pub = writer_side_->create_publisher<msg::JointState>(qos);
  for (std::uint64_t seq = 1; seq <= kPublished; ++seq) {
    ASSERT_TRUE(pub->publish(make_sample<msg::JointState>(seq)).ok());
  }
  auto late = reader_side_->create_subscriber<msg::JointState>(qos);
  ASSERT_TRUE(late->wait_for_matched(1, kMatchTimeout));
  const std::vector<msg::JointState> got = take_n(*late, kDepth);
  ASSERT_EQ(got.size(), std::size_t{kDepth});
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_EQ(got[i].seq, kPublished - kDepth + 1 + i);
}

// A reader that does not take for a while (a recorder busy writing a chunk) still holds its
// whole keep-last depth once the writer's samples are acknowledged.
TEST_P(Conformance, KeepLastReaderQueuesTheWholeDepthWhileNotTaking) {
  constexpr int kDepth = 2000;
  constexpr std::uint64_t kPublished = kDepth + 500;
  QosProfile qos;
  qos.depth = kDepth;
  auto sub = reader_side_->create_subscriber<msg::JointState>(qos);
  auto pub = writer_side_->create_publisher<msg::JointState>(qos);
  ASSERT_TRUE(pub->wait_for_matched(1, kMatchTimeout));
  ASSERT_TRUE(sub->wait_for_matched(1, kMatchTimeout));
  for (std::uint64_t seq = 1; seq <= kPublished; ++seq) {
    ASSERT_TRUE(pub->publish(make_sample<msg::JointState>(seq)).ok());
  }
  ASSERT_TRUE(pub->wait_for_acknowledgments(std::chrono::milliseconds(10000)));
  const std::vector<msg::JointState> got = sub->take_all();
  ASSERT_EQ(got.size(), std::size_t{kDepth});
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_EQ(got[i].seq, kPublished - kDepth + 1 + i);
}

TEST_P(Conformance, VolatileReaderDoesNotMatchRequestForTransientLocal) {
  QosProfile volatile_qos;
  QosProfile tl_qos;
  tl_qos.durability = QosProfile::Durability::kTransientLocal;
  auto pub = writer_side_->create_publisher<msg::ParamEvent>(volatile_qos);
  auto tl_reader = reader_side_->create_subscriber<msg::ParamEvent>(tl_qos);
  auto volatile_reader = reader_side_->create_subscriber<msg::ParamEvent>(volatile_qos);
  // The compatible reader matching first shows discovery is done; the other must stay unmatched.
  // The writer's side too: a volatile sample written before the writer matched is lost.
  ASSERT_TRUE(volatile_reader->wait_for_matched(1, kMatchTimeout));
  ASSERT_TRUE(pub->wait_for_matched(1, kMatchTimeout));
  ASSERT_TRUE(pub->publish(make_sample<msg::ParamEvent>(1)).ok());
  ASSERT_TRUE(volatile_reader->wait_for_data(kDataTimeout));
  EXPECT_EQ(tl_reader->matched_count(), 0);
  EXPECT_TRUE(tl_reader->take_all().empty());
}

TEST_P(Conformance, DeadlineMissedFiresWhenTheWriterStops) {
  Latch latch;
  std::uint64_t reported = 0;
  SubscriberCallbacks<msg::JointState> callbacks;
  callbacks.on_deadline_missed = [&](std::uint64_t total) { latch.notify([&] { reported = total; }); };
  QosProfile qos;
  qos.deadline_s = 0.05;
  auto sub = reader_side_->create_subscriber<msg::JointState>(qos, callbacks);
  auto pub = writer_side_->create_publisher<msg::JointState>(QosProfile{});
  ASSERT_TRUE(pub->wait_for_matched(1, kMatchTimeout));
  ASSERT_TRUE(pub->publish(make_sample<msg::JointState>(1)).ok());
  ASSERT_TRUE(sub->wait_for_data(kDataTimeout));
  // The writer now stays silent: misses keep coming, one per deadline, counted up.
  ASSERT_TRUE(latch.wait([&] { return reported >= 2; }));
  EXPECT_GE(sub->deadline_missed_count(), 2u);
}

TEST_P(Conformance, RawSubscriberGetsBytesThatDecodeToTheSample) {
  Latch latch;
  std::vector<std::uint8_t> bytes;
  RawSample seen;
  RawCallbacks callbacks;
  callbacks.on_sample = [&](const RawSample& s) {
    latch.notify([&] {
      bytes.assign(s.data, s.data + s.size);
      seen = s;
    });
  };
  auto raw = reader_side_->create_raw_subscriber(std::string(topics::kJointState),
                                                 "adaptarm::msg::JointState", QosProfile{}, callbacks);
  auto pub = writer_side_->create_publisher<msg::JointState>(QosProfile{});
  ASSERT_TRUE(raw->wait_for_matched(1, kMatchTimeout));
  ASSERT_TRUE(pub->wait_for_matched(1, kMatchTimeout));
  const auto sample = make_sample<msg::JointState>(9);
  ASSERT_TRUE(pub->publish(sample).ok());
  ASSERT_TRUE(latch.wait([&] { return !bytes.empty(); }));
  std::lock_guard<std::mutex> lock(latch.mutex());
  msg::JointState decoded;
  const Status status = cdr_decode(bytes, decoded);
  ASSERT_TRUE(status.ok()) << status.message();
  EXPECT_EQ(decoded, sample);
  EXPECT_EQ(raw->topic_name(), reader_side_->topic_name(topics::kJointState));
  EXPECT_GT(seen.source_timestamp_ns, 0);
  EXPECT_GT(seen.reception_timestamp_ns, 0);
}

TEST_P(Conformance, RawPublishDeliversToATypedSubscriber) {
  auto sub = reader_side_->create_subscriber<msg::PlantTruth>(reliable_keep_all());
  auto raw = writer_side_->create_raw_publisher(std::string(topics::kPlantTruth),
                                                "adaptarm::msg::PlantTruth", reliable_keep_all());
  ASSERT_TRUE(raw->wait_for_matched(1, kMatchTimeout));
  const auto sample = make_sample<msg::PlantTruth>(4);
  std::vector<std::uint8_t> bytes;
  ASSERT_TRUE(cdr_encode(sample, bytes).ok());
  ASSERT_TRUE(raw->publish(bytes.data(), bytes.size()).ok());
  const auto got = take_n(*sub, 1);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0], sample);
}

TEST_P(Conformance, OversizeSampleIsRefusedAndNothingIsWritten) {
  auto sub = reader_side_->create_subscriber<msg::JointState>(reliable_keep_all());
  auto pub = writer_side_->create_publisher<msg::JointState>(reliable_keep_all());
  ASSERT_TRUE(pub->wait_for_matched(1, kMatchTimeout));
  msg::JointState too_many = make_sample<msg::JointState>(1);
  too_many.q.assign(17, 0.0);
  too_many.qd.clear();  // total size fits: Fast DDS alone would send it
  const Status refused = pub->publish(too_many);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.message(),
            writer_side_->topic_name(topics::kJointState) + ": JointState.q: length 17 exceeds bound 16");
  ASSERT_TRUE(pub->publish(make_sample<msg::JointState>(2)).ok());
  const auto got = take_n(*sub, 1);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].seq, 2u);
}

TEST_P(Conformance, OnDataCallbackReceivesSamplesInsteadOfTheQueue) {
  Latch latch;
  std::vector<std::uint64_t> seqs;
  SubscriberCallbacks<msg::JointCommand> callbacks;
  callbacks.on_data = [&](const msg::JointCommand& m) { latch.notify([&] { seqs.push_back(m.seq); }); };
  auto sub = reader_side_->create_subscriber<msg::JointCommand>(reliable_keep_all(), callbacks);
  auto pub = writer_side_->create_publisher<msg::JointCommand>(reliable_keep_all());
  ASSERT_TRUE(pub->wait_for_matched(1, kMatchTimeout));
  for (std::uint64_t seq = 1; seq <= 3; ++seq) ASSERT_TRUE(pub->publish(make_sample<msg::JointCommand>(seq)).ok());
  ASSERT_TRUE(latch.wait([&] { return seqs.size() == 3; }));
  EXPECT_EQ(seqs, (std::vector<std::uint64_t>{1, 2, 3}));
  EXPECT_TRUE(sub->take_all().empty());
}

TEST_P(Conformance, PartitionsKeepParticipantsApart) {
  TransportConfig other = config_for(GetParam());
  other.partition = "other_stack";
  auto foreign = make_participant(other);
  auto foreign_sub = foreign->create_subscriber<msg::Event>(reliable_keep_all());
  auto sub = reader_side_->create_subscriber<msg::Event>(reliable_keep_all());
  auto pub = writer_side_->create_publisher<msg::Event>(reliable_keep_all());
  ASSERT_TRUE(sub->wait_for_matched(1, kMatchTimeout));
  ASSERT_TRUE(pub->wait_for_matched(1, kMatchTimeout));  // volatile: a sample before that is lost
  ASSERT_TRUE(pub->publish(make_sample<msg::Event>(1)).ok());
  ASSERT_EQ(take_n(*sub, 1).size(), 1u);
  EXPECT_EQ(foreign_sub->matched_count(), 0);
  EXPECT_TRUE(foreign_sub->take_all().empty());
}

std::string vendor_name(const ::testing::TestParamInfo<Vendor>& info) {
  return std::string(to_string(info.param));
}
INSTANTIATE_TEST_SUITE_P(AllBackends, Conformance, ::testing::ValuesIn(vendors()), vendor_name);

// ---- mixed vendors -----------------------------------------------------------------------------

class MixedVendors : public ::testing::TestWithParam<std::tuple<Vendor, Vendor>> {};

// The control and parameter topics with the stack's QoS (SPEC §4), across vendors, written the
// moment both sides report matched. That moment promises less than it seems: a Cyclone DDS 0.10
// reader reports a Fast DDS writer matched before its proxy writer takes data, and the first
// heartbeat it then accepts marks everything up to it as history, so a volatile sample written in
// between is dropped for good (seen under load: "no readers", then "in sync" past it;
// docs/dds-interop.md, "Right after matching"). Transient-local param_event is not exposed: its
// reader fetches the writer's history. For volatile joint_state the stack re-sends lockstep state 0
// until it is answered, and relies on what the test checks: once the reader acknowledged one
// sample, it gets every later one.
TEST_P(MixedVendors, ControlAndParameterTopicsCrossVendors) {
  const auto [writer_vendor, reader_vendor] = GetParam();
  auto writer_side = make_participant(config_for(writer_vendor));
  auto reader_side = make_participant(config_for(reader_vendor));
  const QosProfile state_qos = default_qos(topics::kJointState, ClockMode::kLockstep, 1e-3);
  const QosProfile event_qos = default_qos(topics::kParamEvent, ClockMode::kLockstep, 1e-3);
  auto state_sub = reader_side->create_subscriber<msg::JointState>(reader_qos(state_qos));
  auto event_sub = reader_side->create_subscriber<msg::ParamEvent>(reader_qos(event_qos));
  auto state_pub = writer_side->create_publisher<msg::JointState>(state_qos);
  auto event_pub = writer_side->create_publisher<msg::ParamEvent>(event_qos);
  ASSERT_TRUE(state_pub->wait_for_matched(1, kMatchTimeout));
  ASSERT_TRUE(state_sub->wait_for_matched(1, kMatchTimeout));
  ASSERT_TRUE(event_pub->wait_for_matched(1, kMatchTimeout));
  ASSERT_TRUE(event_sub->wait_for_matched(1, kMatchTimeout));
  ASSERT_TRUE(event_pub->publish(make_sample<msg::ParamEvent>(1)).ok());
  ASSERT_TRUE(state_pub->publish(make_sample<msg::JointState>(1)).ok());
  // Delivered or skipped, state 1 is acknowledged once the reader is in step with the writer.
  ASSERT_TRUE(state_pub->wait_for_acknowledgments(kDataTimeout));
  ASSERT_TRUE(state_pub->publish(make_sample<msg::JointState>(2)).ok());
  const auto events = take_n(*event_sub, 1);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0], make_sample<msg::ParamEvent>(1));
  // Keep-last 1: state 1, if it came, may have been replaced by state 2 before a take.
  const std::vector<msg::JointState> states = take_through_seq(*state_sub, 2);
  ASSERT_FALSE(states.empty()) << "state 2, written after the reader acknowledged state 1, never came";
  EXPECT_EQ(states.back(), make_sample<msg::JointState>(2));
  ASSERT_LE(states.size(), 2u);
  if (states.size() == 2) {
    EXPECT_EQ(states.front(), make_sample<msg::JointState>(1));
  }
}

// Two Cyclone readers (in processes of their own, as a controller and a supervisor are) of one
// Fast DDS writer share their domain's data multicast group: Cyclone announces it on a
// multicast-capable interface, which config/qos/cyclonedds.xml picks. Fast DDS 2.9 then selects
// that group for the writer's sends without ever opening it, and Debian's build aborts on the
// statistics assertion (OutputTrafficManager.hpp:87): a Fast plant died so with a Cyclone
// controller and supervisor, on the docker bridge and on a LAN alike. The writer's participant
// ignores remote multicast locators (fastdds_participant.cpp), so it sends unicast. On a host
// without a multicast-capable interface Cyclone announces no group and the test cannot see the
// defect; it still checks that both readers get every sample.
TEST(MixedVendorsBuilt, FastWriterDeliversToTwoCycloneReadersSharingAMulticastGroup) {
  const auto available = vendors();
  for (Vendor v : {Vendor::kFastDds, Vendor::kCycloneDds}) {
    ASSERT_NE(std::find(available.begin(), available.end(), v), available.end())
        << to_string(v) << " backend not built (tools/setup.sh installs it)";
  }
  constexpr int kSamples = 50;
  TransportConfig cyclone = config_for(Vendor::kCycloneDds);
  cyclone.vendor_config_file = std::string(ADAPTARM_SOURCE_DIR) + "/config/qos/cyclonedds.xml";
  // Each reader process writes one byte to `matched` once it has matched the writer and exits 0
  // once it has samples 1..kSamples in order, 1 otherwise. Sample 0 is written first and
  // acknowledged by both: a volatile Cyclone reader of a Fast writer may skip what comes before
  // that (see ControlAndParameterTopicsCrossVendors), never what comes after. Forked before any
  // participant exists in this process.
  int matched[2];
  ASSERT_EQ(::pipe(matched), 0);
  std::vector<pid_t> readers;
  for (int r = 0; r < 2; ++r) {
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0) << "fork failed";
    if (pid == 0) {
      int code = 1;
      try {
        auto side = make_participant(cyclone);
        auto sub = side->create_subscriber<msg::JointState>(reliable_keep_all());
        if (sub->wait_for_matched(1, kMatchTimeout)) {
          const char byte = 'm';
          if (::write(matched[1], &byte, 1) == 1) {
            std::vector<msg::JointState> got = take_through_seq(*sub, kSamples);
            if (!got.empty() && got.front().seq == 0) got.erase(got.begin());
            std::vector<std::uint64_t> seqs;
            for (const msg::JointState& s : got) seqs.push_back(s.seq);
            std::vector<std::uint64_t> expected(kSamples);
            for (int i = 0; i < kSamples; ++i) expected[i] = static_cast<std::uint64_t>(i + 1);
            if (seqs == expected) code = 0;
          }
        }
      } catch (...) {
      }
      std::_Exit(code);
    }
    readers.push_back(pid);
  }
  ::close(matched[1]);
  TransportConfig fast = config_for(Vendor::kFastDds);
  fast.vendor_config_file = std::string(ADAPTARM_SOURCE_DIR) + "/config/qos/fastdds_udp_only.xml";
  {
    auto writer_side = make_participant(fast);
    auto writer = writer_side->create_publisher<msg::JointState>(reliable_keep_all());
    EXPECT_TRUE(writer->wait_for_matched(2, kMatchTimeout));
    // Both readers matched, or one gave up: read() returns 0 once every write end is closed.
    char byte = 0;
    int readers_matched = 0;
    while (readers_matched < 2 && ::read(matched[0], &byte, 1) == 1) ++readers_matched;
    ::close(matched[0]);
    EXPECT_EQ(readers_matched, 2) << "a Cyclone reader never matched the Fast writer";
    EXPECT_TRUE(writer->publish(make_sample<msg::JointState>(0)).ok());
    EXPECT_TRUE(writer->wait_for_acknowledgments(kDataTimeout)) << "a Cyclone reader never acknowledged sample 0";
    for (int i = 1; i <= kSamples; ++i) EXPECT_TRUE(writer->publish(make_sample<msg::JointState>(i)).ok());
    for (const pid_t pid : readers) {
      int status = 0;
      ASSERT_EQ(::waitpid(pid, &status, 0), pid);
      EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
          << "a Cyclone reader did not get the writer's " << kSamples << " samples";
    }
  }
}

// The mixed-vendor suite below has no instance without both vendors: say so instead of passing.
TEST(MixedVendorsBuilt, FastDdsAndCycloneDdsAreBothBuilt) {
  const auto available = vendors();
  for (Vendor v : {Vendor::kFastDds, Vendor::kCycloneDds}) {
    EXPECT_NE(std::find(available.begin(), available.end(), v), available.end())
        << to_string(v) << " backend not built (tools/setup.sh installs it)";
  }
}

std::vector<std::tuple<Vendor, Vendor>> mixed_pairs() {
  const auto available = vendors();
  const auto has = [&](Vendor v) {
    return std::find(available.begin(), available.end(), v) != available.end();
  };
  if (!has(Vendor::kFastDds) || !has(Vendor::kCycloneDds)) return {};
  return {{Vendor::kFastDds, Vendor::kCycloneDds}, {Vendor::kCycloneDds, Vendor::kFastDds}};
}
std::string pair_name(const ::testing::TestParamInfo<std::tuple<Vendor, Vendor>>& info) {
  return std::string(to_string(std::get<0>(info.param))) + "_to_" +
         std::string(to_string(std::get<1>(info.param)));
}
INSTANTIATE_TEST_SUITE_P(FastAndCyclone, MixedVendors, ::testing::ValuesIn(mixed_pairs()), pair_name);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(MixedVendors);

// ---- Cyclone's own serializer vs our encoder -------------------------------------------------
// The Cyclone backend writes the idlc C struct, so Cyclone serializes; its reader hands back
// those bytes (dds_takecdr). They must equal cdr_encode's, up to the end padding Cyclone adds and
// declares in the header options (XTypes 7.6.3.1.2).

class CycloneSerializer : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto available = vendors();
    if (std::find(available.begin(), available.end(), Vendor::kCycloneDds) == available.end()) {
      FAIL() << "Cyclone DDS backend not built (tools/setup.sh installs it)";
    }
    participant_ = make_participant(config_for(Vendor::kCycloneDds));
  }

  template <class T>
  void expect_same_bytes() {
    SCOPED_TRACE(std::string(TopicTraits<T>::kTypeName));
    Latch latch;
    std::vector<std::uint8_t> received;
    RawCallbacks callbacks;
    callbacks.on_sample = [&](const RawSample& s) {
      latch.notify([&] { received.assign(s.data, s.data + s.size); });
    };
    auto raw = participant_->create_raw_subscriber(std::string(TopicTraits<T>::kTopic),
                                                   std::string(TopicTraits<T>::kTypeName),
                                                   reliable_keep_all(), callbacks);
    auto pub = participant_->create_publisher<T>(reliable_keep_all());
    ASSERT_TRUE(pub->wait_for_matched(1, kMatchTimeout));
    const T sample = make_sample<T>(6);
    ASSERT_TRUE(pub->publish(sample).ok());
    ASSERT_TRUE(latch.wait([&] { return !received.empty(); }));
    std::vector<std::uint8_t> ours;
    ASSERT_TRUE(cdr_encode(sample, ours).ok());
    std::lock_guard<std::mutex> lock(latch.mutex());
    ASSERT_GE(received.size(), 4u);
    const std::size_t padding = received[3] & 0x3;
    EXPECT_EQ(received[0], 0x00);
    EXPECT_EQ(received[1], 0x01);
    EXPECT_EQ(received[2], 0x00);
    ASSERT_EQ(received.size() - padding, ours.size());
    EXPECT_TRUE(std::equal(ours.begin() + 4, ours.end(), received.begin() + 4));
  }

  std::unique_ptr<Participant> participant_;
};

TEST_F(CycloneSerializer, BytesEqualOurEncoderForEveryType) {
  testing::for_each_topic_type([&](const auto* type) { expect_same_bytes<std::decay_t<decltype(*type)>>(); });
}

}  // namespace
}  // namespace adaptarm::transport
