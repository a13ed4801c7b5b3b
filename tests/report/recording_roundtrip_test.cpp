// Self-describing recordings end to end, on recordings made by real stacks (recorder, supervisor,
// plant and controller processes over DDS): `adaptarm info` shows the attachments, the run
// metadata and the channel QoS; `sim --from` reproduces a lockstep recording bit for bit and runs
// a what-if; `replay` of a lockstep and of a realtime recording into a default `record` gives the
// same messages topic by topic; `record` refuses to overwrite.
#include <unistd.h>

#include <gtest/gtest.h>

#include <fstream>
#include <cstdio>
#include <map>
#include <memory>
#include <regex>

#include "adaptarm/config/run_config.hpp"
#include "adaptarm/recorder/mcap_reader.hpp"
#include "adaptarm/sim/closed_loop.hpp"
#include "adaptarm/transport/builtin_backends.hpp"
#include "adaptarm/transport/participant.hpp"
#include "stack_harness.hpp"

namespace adaptarm::report {
namespace {

using adaptarm::testing::Child;
using adaptarm::testing::TempDir;
using adaptarm::testing::adaptarm_exe;
using adaptarm::testing::config_dir;
using adaptarm::testing::read_file;
using adaptarm::testing::run_adaptarm;

struct Sample {
  std::uint32_t sequence;
  std::uint64_t log_time;
  std::vector<std::uint8_t> data;
};

/// Each topic's messages in log-time order.
std::map<std::string, std::vector<Sample>> samples_by_topic(const std::string& path) {
  std::map<std::string, std::vector<Sample>> out;
  recorder::McapReader::open(path).read_messages({}, [&](const recorder::MessageView& m) {
    out[m.channel.topic].push_back({m.sequence, m.log_time, {m.data, m.data + m.size}});
  });
  return out;
}

bool complete_recording(const std::string& path) {
  try {
    return recorder::McapReader::open(path).mode() == recorder::ReadMode::Indexed;
  } catch (const std::exception&) {
    return false;
  }
}

class RecordedStacks : public ::testing::Test {
 protected:
  // One lockstep and one realtime run of a 2 s nominal case, shared by the tests.
  static void SetUpTestSuite() {
    transport::register_builtin_backends();
    for (transport::Vendor v : transport::available_vendors()) {
      if (v != transport::Vendor::kInMemory) dds_ = std::string(transport::to_string(v));
    }
    if (dds_.empty()) return;  // each test fails with the reason
    dir_ = std::make_unique<TempDir>();
    std::string scenario = read_file(config_dir() + "/scenarios/paper_nominal.yaml");
    scenario.replace(scenario.find("duration: 10.0"), 14, "duration: 2.0");
    scenario.replace(scenario.find("window_start: 5.0"), 17, "window_start: 1.0");
    std::ofstream(dir_->file("short_nominal.yaml")) << scenario;
    std::ofstream(dir_->file("short_run.yaml")) << "robot: " << config_dir() << "/robots/two_link_paper.yaml\n"
                                                << "controller: " << config_dir() << "/controllers/rbf_smc.yaml\n"
                                                << "scenario: " << dir_->file("short_nominal.yaml") << "\n";
    for (const std::string mode : {"lockstep", "realtime"}) {
      // The paper's stack (config/stacks/paper_lockstep.yaml) writing into the test directory.
      const std::string stack = dir_->file(mode + "_stack.yaml");
      std::ofstream(stack) << "name: " << mode << "_stack\n"
                           << "defaults: { run: " << dir_->file("short_run.yaml") << ", domain: \"" << domain(0)
                           << "\", partition: " << partition() << ", dds: " << dds_ << ", mode: " << mode << " }\n"
                           << "processes:\n"
                           << "  - { name: recorder, verb: record, args: [--output, " << dir_->file(mode + ".mcap") << "] }\n"
                           << "  - { name: supervisor, verb: supervisor, args: [--expect, \"3\"], ends_run: true }\n"
                           << "  - { name: plant, verb: plant, args: [--wait-for-supervisor, --wait-for-readers, \"3\", "
                              "--wait-for-truth-readers, \"1\"] }\n"
                           << "  - { name: controller, verb: controller, args: [--wait-for-readers, \"2\", "
                              "--wait-for-status-readers, \"2\"] }\n";
      const std::string log = dir_->file(mode + "_launch.log");
      const int rc = run_adaptarm({"launch", stack, "--grace", "5"}, log, 120);
      // A realtime run on a loaded machine may end in an e-stop (late commands): its recording is
      // still a realtime recording to replay, as long as the recorder closed it.
      const bool usable = rc == 0 || (mode == "realtime" && complete_recording(dir_->file(mode + ".mcap")));
      if (!usable) setup_failure_ += mode + " stack failed (rc " + std::to_string(rc) + "): " + read_file(log);
    }
  }
  static void TearDownTestSuite() { dir_.reset(); }

  void SetUp() override {
    ASSERT_FALSE(dds_.empty()) << "no DDS backend built (tools/setup.sh installs both)";
    ASSERT_TRUE(setup_failure_.empty()) << setup_failure_;
  }

  /// This test's domains (docs/testing.md) and partition (apart from other test runs on the machine).
  static std::string domain(int k) { return adaptarm::testing::test_domain_text(93 + k); }
  static std::string partition() { return "roundtrip" + std::to_string(::getpid()); }
  static std::string file(const std::string& name) { return dir_->file(name); }

  /// `adaptarm args…` to completion; its output.
  static int run(const std::vector<std::string>& args, const std::string& log, std::string& output) {
    return run_adaptarm(args, file(log), 120, output);
  }

  static inline std::string dds_;
  static inline std::unique_ptr<TempDir> dir_;
  static inline std::string setup_failure_;
};

TEST_F(RecordedStacks, InfoShowsTheAttachmentsTheRunMetadataAndTheChannelQos) {
  std::string out;
  ASSERT_EQ(run({"info", file("lockstep.mcap")}, "info_lockstep.log", out), 0) << out;
  for (const char* expected : {"attachments:", "run/short_run.yaml  [application/yaml]", "robot/two_link_paper.yaml",
                               "controller/rbf_smc.yaml", "scenario/short_nominal.yaml", "metadata 'adaptarm.run':",
                               "mode = lockstep", "control_period = 0.001", "plant_backend = rk4", "adaptarm_version = ",
                               "stack_vendors = recorder=", "library:     adaptarm ",
                               "dds_type=adaptarm::msg::JointState", "qos.durability=transient_local",
                               "qos.reliability=reliable"}) {
    EXPECT_NE(out.find(expected), std::string::npos) << "no '" << expected << "' in\n" << out;
  }
  EXPECT_NE(out.find(" ok\n"), std::string::npos) << "attachment CRCs not verified:\n" << out;
  EXPECT_NE(out.find(",controller=" + dds_ + "\n"), std::string::npos) << out;
  ASSERT_EQ(run({"info", file("realtime.mcap")}, "info_realtime.log", out), 0) << out;
  EXPECT_NE(out.find("mode = realtime"), std::string::npos) << out;
  EXPECT_NE(out.find("qos.reliability=best_effort"), std::string::npos) << out;
}

TEST_F(RecordedStacks, SimFromALockstepRecordingIsBitIdentical) {
  // Independently of `sim --from`'s own verdict: the recording is `sim` of the run file it was
  // made from, state by state (the harness's comparison, not the tool's).
  const testing::SimComparison recorded = testing::compare_with_sim(file("short_run.yaml"), file("lockstep.mcap"), 2.0);
  ASSERT_TRUE(recorded.equal()) << recorded.summary();
  EXPECT_EQ(recorded.states, 2001u) << recorded.summary();

  std::string out;
  ASSERT_EQ(run({"sim", "--from", file("lockstep.mcap")}, "from.log", out), 0) << out;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(out, m, std::regex(R"((\d+) of the re-run's (\d+) steps recorded and bit-identical)")))
      << out;
  EXPECT_EQ(m[1].str(), m[2].str()) << out;
  EXPECT_EQ(m[2].str(), "2000") << out;  // 2 s at 1 kHz: every step recorded and reproduced
  EXPECT_NE(out.find("| recorded (rbf_smc) | re-run (rbf_smc) |"), std::string::npos) << out;
  EXPECT_EQ(out.find("first difference"), std::string::npos) << out;

  // ... and its re-run is that same configuration: each metric of its "re-run" column equals
  // (as printed, %.6g) the in-process run of the original run file (a re-run of another
  // configuration tracks differently).
  const sim::RunResult direct = sim::run_closed_loop(config::load_run_config(file("short_run.yaml")));
  ASSERT_FALSE(direct.failed()) << direct.metrics.failure;
  const auto fmt = [](double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.6g", v);
    return std::string(text);
  };
  const std::pair<const char*, double metrics::JointMetrics::*> rows[] = {
      {R"(RMS e, t≥1 s \[rad\])", &metrics::JointMetrics::rms_error_after},
      {R"(IAE \[rad·s\])", &metrics::JointMetrics::iae},
      {R"(RMS τ \[N·m\])", &metrics::JointMetrics::rms_torque},
      {R"(peak τ \[N·m\])", &metrics::JointMetrics::peak_torque},
      {R"(τ TV \[N·m/s\])", &metrics::JointMetrics::torque_tv}};
  for (const auto& [label, field] : rows) {
    for (std::size_t j = 0; j < direct.metrics.joints.size(); ++j) {
      std::smatch cell;
      const std::regex row(std::string(R"(\| )") + label + " \\| " + std::to_string(j + 1) + R"( \| [^ ]+ \| ([^ ]+) \|)");
      ASSERT_TRUE(std::regex_search(out, cell, row)) << label << " joint " << j + 1 << "\n" << out;
      EXPECT_EQ(cell[1].str(), fmt(direct.metrics.joints[j].*field)) << label << " joint " << j + 1 << "\n" << out;
    }
  }
}

TEST_F(RecordedStacks, SimFromWithAnotherControllerIsAWhatIf) {
  std::string out;
  ASSERT_EQ(run({"sim", "--from", file("lockstep.mcap"), "--controller", config_dir() + "/controllers/wavelet.yaml"},
                "whatif.log", out),
            0)
      << out;
  EXPECT_NE(out.find("| recorded (rbf_smc) | what-if (wavelet) |"), std::string::npos) << out;
  EXPECT_EQ(out.find("bit-identical"), std::string::npos) << "a what-if is not compared step by step:\n" << out;
  // The rows carry numbers for both: the what-if's RMS error differs from the recorded one.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(out, m, std::regex(R"(\| RMS e, t≥1 s \[rad\] \| 1 \| ([^ ]+) \| ([^ ]+) \|)"))) << out;
  EXPECT_NE(m[1].str(), m[2].str()) << out;
}

TEST_F(RecordedStacks, ReplayIntoADefaultRecordGivesTheSameMessages) {
  for (const std::string mode : {"lockstep", "realtime"}) {
    SCOPED_TRACE(mode);
    const std::string copy = file(mode + "_copy.mcap");
    // Both with their defaults (lockstep QoS), on a fresh domain.
    Child recorder({adaptarm_exe(), "record", "-o", copy, "--domain", domain(1), "--partition", partition()}, {},
                   file(mode + "_record.log"));
    std::string out;
    const int replay_rc = run({"replay", file(mode + ".mcap"), "--wait-for-readers", "--domain", domain(1),
                               "--partition", partition()},
                              mode + "_replay.log", out);
    ASSERT_EQ(replay_rc, 0) << out;
    ASSERT_EQ(recorder.wait(60), 0) << read_file(file(mode + "_record.log"));  // stops after the replayed run_end

    const auto original = samples_by_topic(file(mode + ".mcap"));
    const auto copied = samples_by_topic(copy);
    ASSERT_GE(original.count("adaptarm/joint_state"), 1u);
    EXPECT_GT(original.at("adaptarm/joint_state").size(), 500u);  // not an empty pass
    for (const auto& [topic, messages] : original) {
      // Derived by the recorder from its run's robot, not DDS topics: replay does not send them,
      // and this copy's recorder has no run.
      if (topic == "adaptarm/tf" || topic == "adaptarm/robot_description") continue;
      ASSERT_EQ(copied.count(topic), 1u) << topic << " not in the copy";
      const auto& got = copied.at(topic);
      EXPECT_EQ(got.size(), messages.size()) << topic;
      for (std::size_t i = 0; i < std::min(got.size(), messages.size()); ++i) {
        if (got[i].data != messages[i].data) {
          ADD_FAILURE() << topic << ": message " << i << " differs: sequence " << got[i].sequence << " at "
                        << got[i].log_time << ", recorded " << messages[i].sequence << " at " << messages[i].log_time
                        << "; next " << (i + 1 < got.size() ? got[i + 1].sequence : 0) << " / "
                        << (i + 1 < messages.size() ? messages[i + 1].sequence : 0);
          break;
        }
      }
    }
  }
}

TEST_F(RecordedStacks, RecordRefusesAnExistingOutputWithoutOverwrite) {
  const auto size = std::filesystem::file_size(file("lockstep.mcap"));
  std::string out;
  EXPECT_NE(run({"record", "-o", file("lockstep.mcap"), "--domain", domain(1), "--partition", partition()},
                "refuse.log", out),
            0);
  EXPECT_NE(out.find("exists: pass --overwrite to replace it"), std::string::npos) << out;
  EXPECT_EQ(std::filesystem::file_size(file("lockstep.mcap")), size);
}

}  // namespace
}  // namespace adaptarm::report
