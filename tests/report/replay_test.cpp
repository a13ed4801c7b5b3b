// Replayer over the in-memory backend with a fake clock: pacing, rate, topic filter, start
// offset, loop and stop, bytes unchanged.
#include <gtest/gtest.h>

#include <atomic>
#include <map>
#include <optional>
#include <mutex>
#include <stdexcept>

#include "adaptarm/recorder/mcap_reader.hpp"
#include "adaptarm/report/recording_series.hpp"
#include "adaptarm/report/replayer.hpp"
#include "synthetic_recording.hpp"

namespace adaptarm::report {
namespace {

/// Time moves only when the replayer sleeps.
class FakeClock : public ReplayClock {
 public:
  std::int64_t now_ns() override { return now_; }
  void sleep_until_ns(std::int64_t deadline_ns) override {
    longest_sleep_ = std::max(longest_sleep_, deadline_ns - now_);
    now_ = std::max(now_, deadline_ns);
  }
  std::int64_t longest_sleep() const { return longest_sleep_; }

 private:
  std::int64_t now_ = 5'000'000'000;  // any origin
  std::int64_t longest_sleep_ = 0;
};

class ReplayTest : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = testing::fresh_test_dir() + "/replay.mcap";
    testing::write_synthetic_recording(path_, run_);
    reader_ = std::make_unique<recorder::McapReader>(recorder::McapReader::open(path_));
    transport::TransportConfig config;
    config.vendor = transport::Vendor::kInMemory;
    config.domain_id = next_domain_++;  // tests never hear each other
    participant_ = transport::make_participant(config);
  }

  /// Subscribes to joint_state, controller_status and event, noting the fake time of each sample.
  void subscribe() {
    auto note = [this](const std::string& topic) {
      return [this, topic](const auto& /*msg*/) {
        std::lock_guard<std::mutex> lock(mutex_);
        arrivals_[topic].push_back(clock_.now_ns());
      };
    };
    transport::SubscriberCallbacks<msg::JointState> states;
    states.on_data = note("joint_state");
    state_sub_ = participant_->create_subscriber<msg::JointState>(stack::stack_qos("joint_state", stack_), states);
    transport::SubscriberCallbacks<msg::ControllerStatus> statuses;
    statuses.on_data = note("controller_status");
    status_sub_ = participant_->create_subscriber<msg::ControllerStatus>(stack::stack_qos("controller_status", stack_), statuses);
    transport::SubscriberCallbacks<msg::Event> events;
    events.on_data = note("event");
    event_sub_ = participant_->create_subscriber<msg::Event>(stack::stack_qos("event", stack_), events);
  }

  /// Replays the whole recording with `options` to subscribe()'s readers; returns the fake time it
  /// started at.
  std::int64_t replay(const ReplayOptions& options) {
    Replayer replayer(*reader_, *participant_, stack_, options, clock_);
    subscribe();
    const std::int64_t start = clock_.now_ns();
    replayer.run(stop_);
    return start;
  }

  std::uint64_t first_log_time() const { return run_.log_start_ns - 10'000; }  // the run_start event

  static inline int next_domain_ = 100;
  testing::SyntheticRun run_;
  std::string path_;
  std::unique_ptr<recorder::McapReader> reader_;
  stack::StackSettings stack_;
  std::unique_ptr<transport::Participant> participant_;
  FakeClock clock_;
  std::atomic<bool> stop_{false};
  std::mutex mutex_;
  std::map<std::string, std::vector<std::int64_t>> arrivals_;
  std::unique_ptr<transport::Subscriber<msg::JointState>> state_sub_;
  std::unique_ptr<transport::Subscriber<msg::ControllerStatus>> status_sub_;
  std::unique_ptr<transport::Subscriber<msg::Event>> event_sub_;
};

TEST_F(ReplayTest, KeepsTheRecordedSpacing) {
  Replayer replayer(*reader_, *participant_, stack_, {}, clock_);
  subscribe();
  const std::int64_t start = clock_.now_ns();
  const std::uint64_t published = replayer.run(stop_);
  EXPECT_EQ(published, reader_->statistics()->message_count);
  const auto& states = arrivals_["joint_state"];
  ASSERT_EQ(states.size(), static_cast<std::size_t>(run_.steps));
  for (int k : {0, 1, 99, run_.steps - 1}) {
    const auto log = run_.log_start_ns + static_cast<std::uint64_t>(k) * run_.log_step_ns;
    EXPECT_EQ(states[static_cast<std::size_t>(k)] - start, static_cast<std::int64_t>(log - first_log_time())) << k;
  }
  EXPECT_LE(clock_.longest_sleep(), 100'000'000);  // sleeps are sliced so Ctrl-C is seen
}

TEST_F(ReplayTest, RateScalesTheSpacing) {
  ReplayOptions options;
  options.rate = 4.0;
  const std::int64_t start = replay(options);
  const auto& states = arrivals_["joint_state"];
  ASSERT_EQ(states.size(), static_cast<std::size_t>(run_.steps));
  const auto log = run_.log_start_ns + 100 * run_.log_step_ns;
  EXPECT_EQ(states[100] - start, static_cast<std::int64_t>((log - first_log_time()) / 4));
}

TEST_F(ReplayTest, TopicFilterTakesSuffixesOrRecordedNames) {
  ReplayOptions options;
  options.topics = {"joint_state", "adaptarm/event"};
  Replayer replayer(*reader_, *participant_, stack_, options, clock_);
  subscribe();
  ASSERT_EQ(replayer.topics().size(), 2u);
  replayer.run(stop_);
  EXPECT_EQ(arrivals_["joint_state"].size(), static_cast<std::size_t>(run_.steps));
  EXPECT_EQ(arrivals_["event"].size(), 6u);  // run_start, estop, 3 deadline misses, safe mode
  EXPECT_EQ(arrivals_["controller_status"].size(), 0u);
}

TEST_F(ReplayTest, UnknownTopicInTheFilterIsAnError) {
  ReplayOptions options;
  options.topics = {"joint_stat"};
  try {
    Replayer replayer(*reader_, *participant_, stack_, options, clock_);
    FAIL() << "no error for an unknown topic";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'joint_stat' matches no"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("adaptarm/joint_state"), std::string::npos) << e.what();
  }
}

TEST_F(ReplayTest, StartOffsetSkipsTheBeginning) {
  ReplayOptions options;
  options.start_offset_s = 0.1;
  const std::int64_t start = replay(options);
  // The window opens at first_log + 100 ms: the first state in it is step 50 (log_start + 100 ms).
  const auto& states = arrivals_["joint_state"];
  ASSERT_EQ(states.size(), static_cast<std::size_t>(run_.steps - 50));
  EXPECT_EQ(states.front() - start, 10'000);  // 10 µs after the window start
  ReplayOptions too_far;
  too_far.start_offset_s = 10.0;
  EXPECT_THROW(Replayer(*reader_, *participant_, stack_, too_far, clock_), std::invalid_argument);
}

TEST_F(ReplayTest, LoopsUntilStopped) {
  ReplayOptions options;
  options.loop = true;
  options.topics = {"joint_state"};
  Replayer replayer(*reader_, *participant_, stack_, options, clock_);
  subscribe();
  std::vector<int> loops;
  const std::uint64_t published = replayer.run(stop_, [&](const ReplayProgress& p) {
    if (p.published == 2 * p.per_loop + 5) stop_ = true;
    loops.push_back(p.loop);
  });
  EXPECT_EQ(published, 2u * run_.steps + 5);
  EXPECT_EQ(loops.back(), 2);
  EXPECT_EQ(arrivals_["joint_state"].size(), 2u * run_.steps + 5);
  // The second pass restarts the timing where the first ended: its first state comes 10 µs
  // after the start of the recording (the run_start event, not replayed here), as in pass one.
  const auto& t = arrivals_["joint_state"];
  EXPECT_EQ(t[static_cast<std::size_t>(run_.steps)] - t[static_cast<std::size_t>(run_.steps - 1)], 10'000);
}

TEST_F(ReplayTest, PublishesTheRecordedBytesUnchanged) {
  ReplayOptions options;
  options.topics = {"joint_state"};
  Replayer replayer(*reader_, *participant_, stack_, options, clock_);
  std::vector<std::vector<std::uint8_t>> received;
  transport::RawCallbacks raw;
  raw.on_sample = [&](const transport::RawSample& s) { received.emplace_back(s.data, s.data + s.size); };
  auto sub = participant_->create_raw_subscriber("joint_state", "adaptarm::msg::JointState",
                                                 stack::stack_qos("joint_state", stack_), raw);
  replayer.run(stop_);
  std::vector<std::vector<std::uint8_t>> recorded;
  reader_->read_messages({{"adaptarm/joint_state"}}, [&](const recorder::MessageView& m) {
    recorded.emplace_back(m.data, m.data + m.size);
  });
  ASSERT_FALSE(recorded.empty()) << "the test recording has joint_state samples";
  EXPECT_EQ(received.size(), recorded.size());
  EXPECT_EQ(received, recorded);
}

// A recording of a build before Parameter.units: its param_events go out in today's layout, so
// today's readers decode them (units empty, everything else as recorded).
TEST(ReplayOfAnOlderBuild, ReEncodesItsSamplesInTodaysLayout) {
  const std::string dir = testing::fresh_test_dir();
  testing::SyntheticRun older;
  older.before_parameter_units = true;
  testing::write_synthetic_recording(dir + "/older.mcap", older);
  testing::write_synthetic_recording(dir + "/today.mcap", testing::SyntheticRun{});
  const recorder::McapReader reader = recorder::McapReader::open(dir + "/older.mcap");
  transport::TransportConfig config;
  config.vendor = transport::Vendor::kInMemory;
  config.domain_id = 99;
  auto participant = transport::make_participant(config);
  const stack::StackSettings stack;
  ReplayOptions options;
  options.topics = {"param_event"};
  FakeClock clock;
  Replayer replayer(reader, *participant, stack, options, clock);
  ASSERT_EQ(replayer.topics().size(), 1u);
  EXPECT_EQ(replayer.topics()[0].absent_fields, transport::AbsentFields{"Parameter.units"});
  std::mutex mutex;
  std::vector<msg::ParamEvent> received;
  transport::SubscriberCallbacks<msg::ParamEvent> callbacks;
  callbacks.on_data = [&](const msg::ParamEvent& e) {
    std::lock_guard<std::mutex> lock(mutex);
    received.push_back(e);
  };
  auto sub = participant->create_subscriber<msg::ParamEvent>(stack::stack_qos("param_event", stack), callbacks);
  const std::atomic<bool> stop{false};
  replayer.run(stop);
  std::vector<msg::ParamEvent> expected = load_recording(dir + "/today.mcap").param_events;
  ASSERT_EQ(expected.size(), 3u);
  for (msg::ParamEvent& e : expected) {
    for (msg::Parameter& p : e.parameters) p.units.clear();
  }
  std::lock_guard<std::mutex> lock(mutex);
  EXPECT_EQ(received, expected);
}

/// A recording of each kind replayed to the two readers users point at it: a default (lockstep)
/// recorder — reliable, transient-local — and a realtime controller — best-effort, volatile.
/// Offered ≥ requested: the replay must reach both, whatever the recording's own QoS was.
class ReplayQos : public ::testing::TestWithParam<std::optional<transport::ClockMode>> {};

TEST_P(ReplayQos, EveryReaderKindGetsEveryState) {
  testing::SyntheticRun run;
  run.recorded_mode = GetParam();
  const std::string path = testing::fresh_test_dir() + "/qos.mcap";
  testing::write_synthetic_recording(path, run);
  const recorder::McapReader reader = recorder::McapReader::open(path);
  transport::TransportConfig config;
  config.vendor = transport::Vendor::kInMemory;
  static int next_domain = 120;  // apart from ReplayTest's
  config.domain_id = next_domain++;
  auto participant = transport::make_participant(config);
  FakeClock clock;
  ReplayOptions options;
  options.topics = {"joint_state"};
  stack::StackSettings replay_stack;  // the replayer's own flags: defaults
  Replayer replayer(reader, *participant, replay_stack, options, clock);
  ASSERT_EQ(replayer.topics().size(), 1u);
  const ReplayTopic& topic = replayer.topics().front();
  EXPECT_EQ(topic.qos_recorded, GetParam().has_value());
  EXPECT_EQ(topic.qos.reliability, transport::QosProfile::Reliability::kReliable);
  EXPECT_EQ(topic.qos.durability, transport::QosProfile::Durability::kTransientLocal);
  EXPECT_GE(topic.qos.depth, kReplayMinDepth);
  if (GetParam() == transport::ClockMode::kRealtime) {
    ASSERT_TRUE(topic.qos.deadline_s.has_value());
    EXPECT_DOUBLE_EQ(*topic.qos.deadline_s, 2 * run.period);  // the recorded offer's deadline is kept
  }

  stack::StackSettings lockstep, realtime;
  realtime.mode = transport::ClockMode::kRealtime;
  std::map<std::string, std::size_t> received;
  auto count = [&](const std::string& who) {
    transport::RawCallbacks callbacks;
    callbacks.on_sample = [&received, who](const transport::RawSample&) { ++received[who]; };
    return callbacks;
  };
  auto recorder_reader = participant->create_raw_subscriber("joint_state", "adaptarm::msg::JointState",
                                                            stack::recorded_qos("joint_state", lockstep), count("recorder"));
  auto controller_reader = participant->create_raw_subscriber("joint_state", "adaptarm::msg::JointState",
                                                              stack::stack_qos("joint_state", realtime), count("controller"));
  std::atomic<bool> stop{false};
  EXPECT_EQ(replayer.run(stop), static_cast<std::uint64_t>(run.steps));
  EXPECT_EQ(received["recorder"], static_cast<std::size_t>(run.steps));
  EXPECT_EQ(received["controller"], static_cast<std::size_t>(run.steps));
}

INSTANTIATE_TEST_SUITE_P(RecordedModes, ReplayQos,
                         ::testing::Values(std::optional<transport::ClockMode>(transport::ClockMode::kLockstep),
                                           std::optional<transport::ClockMode>(transport::ClockMode::kRealtime),
                                           std::optional<transport::ClockMode>()),
                         [](const auto& param_info) {
                           return param_info.param ? std::string(*param_info.param == transport::ClockMode::kLockstep ? "lockstep" : "realtime")
                                             : std::string("no_recorded_qos");
                         });

TEST_F(ReplayTest, StopBeforeStartPublishesNothing) {
  Replayer replayer(*reader_, *participant_, stack_, {}, clock_);
  stop_ = true;
  EXPECT_EQ(replayer.run(stop_), 0u);
}

}  // namespace
}  // namespace adaptarm::report
