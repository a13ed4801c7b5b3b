// Recordings re-run from themselves alone (SPEC §12), on demo-shaped recordings of real lockstep
// stacks: a run file `extends:` a case whose `controller_overrides` (the paper's gains) live in
// the files it extends — here a two-level chain — recorded once per controller, plus a 7-DOF case.
// The run files are removed before `sim --from`; its re-run is checked step by step against the
// recording by this test's own comparison (the re-run's series.csv against the recorded
// JointState/JointCommand), not by the tool's verdict. A what-if runs under the run's overrides:
// its series equals `sim RUN --controller C`. A recording without its base file (as main wrote
// them before the chain was attached) is refused with the file's name, and re-runs with --run-dir.
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>

#include "adaptarm/transport/messages.hpp"
#include "adaptarm/recorder/mcap_reader.hpp"
#include "adaptarm/recorder/mcap_writer.hpp"
#include "adaptarm/transport/builtin_backends.hpp"
#include "adaptarm/transport/participant.hpp"
#include "stack_harness.hpp"

namespace adaptarm::report {
namespace {

namespace fs = std::filesystem;
using adaptarm::testing::TempDir;
using adaptarm::testing::config_dir;
using adaptarm::testing::read_file;
using adaptarm::testing::run_adaptarm;

constexpr double kPaperSeconds = 2.0, kSevenDofSeconds = 1.0;
const char* const kControllers[] = {"rbf_smc", "rbf_global", "adaptive_fuzzy", "wavelet", "pd_robust", "computed_torque"};

std::string shortened(const std::string& scenario_file, double seconds) {
  std::string text = read_file(scenario_file);
  const auto cut = [&](const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    if (at == std::string::npos) throw std::runtime_error(scenario_file + ": no '" + from + "'");
    text.replace(at, from.size(), to);
  };
  std::ostringstream duration, window;
  duration << "duration: " << seconds;
  window << "window_start: " << seconds / 2;
  cut("duration: 10.0", duration.str());
  cut("window_start: 5.0", window.str());
  return text;
}

/// One row of a series.csv: the columns named in its header.
struct SeriesTable {
  std::map<std::string, std::size_t> column;
  std::vector<std::vector<double>> rows;
  double at(std::size_t row, const std::string& name) const { return rows.at(row).at(column.at(name)); }
};

SeriesTable read_series(const std::string& path) {
  std::ifstream in(path);
  SeriesTable t;
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path + ": empty");
  std::stringstream header(line);
  for (std::string name; std::getline(header, name, ',');) t.column[name] = t.column.size();
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream fields(line);
    for (std::string field; std::getline(fields, field, ',');) row.push_back(std::strtod(field.c_str(), nullptr));
    t.rows.push_back(std::move(row));
  }
  return t;
}

/// Steps of the re-run (series.csv of `sim --from -o DIR --series`) equal bit for bit to the
/// recording's first JointState of that seq (q, q̇) and JointCommand answering it (τ).
struct StepCheck {
  std::size_t steps = 0, equal = 0;
  std::string first_difference;
};

StepCheck check_steps(const std::string& mcap, const std::string& series_csv, int dof) {
  std::map<std::uint64_t, msg::JointState> states;
  for (auto& s : adaptarm::testing::read_topic<msg::JointState>(mcap, "adaptarm/joint_state")) states.emplace(s.seq, s);
  std::map<std::uint64_t, msg::JointCommand> commands;
  for (auto& c : adaptarm::testing::read_topic<msg::JointCommand>(mcap, "adaptarm/joint_command")) {
    commands.emplace(c.state_seq, c);
  }
  const SeriesTable series = read_series(series_csv);
  StepCheck out;
  out.steps = series.rows.size();
  for (std::size_t k = 0; k < series.rows.size(); ++k) {
    const auto state = states.find(k);
    const auto command = commands.find(k);
    std::string diff;
    if (state == states.end() || command == commands.end()) diff = "not recorded";
    for (int j = 0; diff.empty() && j < dof; ++j) {
      const std::string n = std::to_string(j + 1);
      if (series.at(k, "q" + n) != state->second.q.at(j)) diff = "q" + n;
      else if (series.at(k, "qd" + n) != state->second.qd.at(j)) diff = "qd" + n;
      else if (series.at(k, "tau" + n) != command->second.tau.at(j)) diff = "tau" + n;
    }
    if (diff.empty()) {
      ++out.equal;
    } else if (out.first_difference.empty()) {
      out.first_difference = "step " + std::to_string(k) + ": " + diff;
    }
  }
  return out;
}

/// `mcap` as an older adaptarm wrote it: without the files the run extends nor their metadata.
void drop_run_chain(const std::string& mcap, const std::string& copy) {
  const recorder::McapReader in = recorder::McapReader::open(mcap);
  recorder::FileSink sink(copy);
  recorder::McapWriter out(sink, {});
  for (const auto& a : in.attachments()) {
    if (a.name.rfind("run/extends/", 0) != 0) (void)out.add_attachment(a.name, a.media_type, a.data, a.log_time, a.create_time);
  }
  for (const auto& m : in.metadata()) {
    recorder::KeyValueMap kept;
    for (const auto& [k, v] : m.metadata) {
      if (k.rfind("file.run.", 0) != 0 && k.rfind("path.run.", 0) != 0) kept[k] = v;
    }
    (void)out.add_metadata(m.name, kept);
  }
  std::map<std::uint16_t, std::uint16_t> schema_ids, channel_ids;
  for (const auto& [id, s] : in.schemas()) schema_ids[id] = out.add_schema(s.name, s.encoding, s.data);
  for (const auto& [id, c] : in.channels()) {
    channel_ids[id] = out.add_channel(c.topic, c.schema_id ? schema_ids.at(c.schema_id) : 0, c.message_encoding, c.metadata);
  }
  in.read_messages({}, [&](const recorder::MessageView& m) {
    (void)out.write(channel_ids.at(m.channel.id), m.sequence, m.log_time, m.publish_time, m.data, m.size);
  });
  ASSERT_TRUE(out.close());
}

class RunChainRecordings : public ::testing::Test {
 protected:
  // Each test writes its own run files (and records what it needs): the recordings then move
  // their run files away.
  void SetUp() override {
    transport::register_builtin_backends();
    for (transport::Vendor v : transport::available_vendors()) {
      if (v != transport::Vendor::kInMemory) dds_ = std::string(transport::to_string(v));
    }
    ASSERT_FALSE(dds_.empty()) << "no DDS backend built (tools/setup.sh installs both)";
    dir_ = std::make_unique<TempDir>();
    const std::string cfg = config_dir();
    // The paper case as the demo uses it: base (robot, scenario, the paper's overrides) ← case
    // (its own override on top, relative extends) ← per-controller run (absolute extends).
    fs::create_directories(file("base"));
    fs::create_directories(file("cases"));
    fs::create_directories(file("runs"));
    std::ofstream(file("base/short_nominal.yaml")) << shortened(cfg + "/scenarios/paper_nominal.yaml", kPaperSeconds);
    std::string base = read_file(cfg + "/runs/paper_nominal.yaml");
    for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
             {"../scenarios/paper_nominal.yaml", "short_nominal.yaml"},
             {"../robots/", cfg + "/robots/"},
             {"../controllers/", cfg + "/controllers/"}}) {
      ASSERT_NE(base.find(from), std::string::npos) << from;
      base.replace(base.find(from), from.size(), to);
    }
    std::ofstream(file("base/paper_base.yaml")) << base;
    std::ofstream(file("cases/paper_case.yaml")) << "extends: ../base/paper_base.yaml\n"
                                                 << "controller_overrides: { frame: { K: 25.0 } }\n";
    std::ofstream(file("base/short_seven_dof.yaml"))
        << shortened(cfg + "/scenarios/seven_dof_nominal.yaml", kSevenDofSeconds);
    std::ofstream(file("base/seven_dof_case.yaml")) << "robot: " << cfg << "/robots/seven_dof.yaml\n"
                                                    << "controller: " << cfg << "/controllers/rbf_smc.yaml\n"
                                                    << "scenario: short_seven_dof.yaml\n";
  }

  /// Records each run named "<case>__<controller>" with a lockstep stack, checks the recording
  /// against `sim` of its run file, and then moves the run files away: from here on the
  /// recordings have only themselves (the shared config files stay).
  static void record(const std::vector<std::string>& names) {
    const std::string cfg = config_dir();
    int k = 0;
    for (const std::string& name : names) {
      const std::string controller = name.substr(name.find("__") + 2);
      const bool seven = name.rfind("seven", 0) == 0;
      const std::string run_file = file("runs/" + name + ".yaml");
      std::ofstream(run_file) << "extends: " << file(seven ? "base/seven_dof_case.yaml" : "cases/paper_case.yaml") << "\n"
                              << "controller: " << cfg << "/controllers/" << controller << ".yaml\n";
      const std::string stack = file(name + "_stack.yaml");
      std::ofstream(stack) << "name: " << name << "\n"
                           << "defaults: { run: " << run_file << ", domain: \"" << domain(k++)
                           << "\", partition: " << partition() << ", dds: " << dds_ << ", mode: lockstep }\n"
                           << "processes:\n"
                           << "  - { name: recorder, verb: record, args: [--output, " << file(name + ".mcap") << "] }\n"
                           << "  - { name: supervisor, verb: supervisor, ends_run: true }\n"
                           << "  - { name: plant, verb: plant, args: [--wait-for-supervisor] }\n"
                           << "  - { name: controller, verb: controller }\n";
      const int rc = run_adaptarm({"launch", stack, "--grace", "5"}, file(name + "_launch.log"), 120);
      ASSERT_EQ(rc, 0) << name << ": " << read_file(file(name + "_launch.log"));
      const auto c = adaptarm::testing::compare_with_sim(run_file, file(name + ".mcap"), seconds(name));
      ASSERT_TRUE(c.equal()) << name << ": the recording is not `sim` of its run: " << c.summary();
    }
    for (const char* d : {"base", "cases", "runs"}) fs::rename(file(d), file(std::string("moved_") + d));
  }
  static double seconds(const std::string& name) { return name.rfind("seven", 0) == 0 ? kSevenDofSeconds : kPaperSeconds; }

  void TearDown() override { dir_.reset(); }

  // A domain of this test's own (docs/testing.md); other test runs on the machine: the pid partition.
  static std::string domain(int k) { return adaptarm::testing::test_domain_text(83 + k); }
  static std::string partition() { return "chain" + std::to_string(::getpid()); }
  static std::string file(const std::string& name) { return dir_->file(name); }

  static int run(const std::vector<std::string>& args, const std::string& log, std::string& output) {
    return run_adaptarm(args, file(log), 180, output);
  }

  static inline std::string dds_;
  static inline std::unique_ptr<TempDir> dir_;
};

TEST_F(RunChainRecordings, EveryRecordingReRunsBitForBitFromItselfAlone) {
  std::vector<std::string> names;
  for (const char* c : kControllers) names.push_back(std::string("paper_case__") + c);
  names.push_back("seven_dof_case__rbf_smc");
  ASSERT_NO_FATAL_FAILURE(record(names));
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    const std::string out_dir = file("from_" + name);
    std::string out;
    EXPECT_EQ(run({"sim", "--from", file(name + ".mcap"), "-o", out_dir, "--series"}, name + "_from.log", out), 0) << out;
    const bool seven = name.rfind("seven", 0) == 0;
    const StepCheck check = check_steps(file(name + ".mcap"), out_dir + "/series.csv", seven ? 7 : 2);
    EXPECT_EQ(check.steps, static_cast<std::size_t>(seconds(name) * 1000)) << out;
    EXPECT_EQ(check.equal, check.steps) << "first difference: " << check.first_difference << "\n" << out;
    if (!seven) {  // the header names the chain and the overrides it applied
      EXPECT_NE(out.find("run: run/" + name + ".yaml extends run/extends/paper_case.yaml extends "
                         "run/extends/extends/paper_base.yaml; controller_overrides of run/extends/extends/paper_base.yaml, "
                         "run/extends/paper_case.yaml applied"),
                std::string::npos)
          << out;
    }
  }
}

TEST_F(RunChainRecordings, InfoNamesTheChain) {
  ASSERT_NO_FATAL_FAILURE(record({"paper_case__wavelet"}));
  std::string out;
  ASSERT_EQ(run({"info", file("paper_case__wavelet.mcap")}, "info.log", out), 0) << out;
  for (const std::string& expected : std::vector<std::string>{"run/paper_case__wavelet.yaml", "run/extends/paper_case.yaml",
                                     "run/extends/extends/paper_base.yaml", "file.run.1 = run/extends/paper_case.yaml",
                                     "file.run.2 = run/extends/extends/paper_base.yaml",
                                     "path.run.2 = " + file("base/paper_base.yaml")}) {
    EXPECT_NE(out.find(expected), std::string::npos) << "no '" << expected << "' in\n" << out;
  }
}

TEST_F(RunChainRecordings, AWhatIfRunsUnderTheRunsOverrides) {
  // The reference: `sim` of the recorded run with another controller.
  std::string out;
  std::ofstream(file("runs/reference.yaml")) << "extends: " << file("cases/paper_case.yaml") << "\n";
  ASSERT_EQ(run({"sim", file("runs/reference.yaml"), "--controller", config_dir() + "/controllers/wavelet.yaml", "-o",
                 file("sim_wavelet"), "--series"},
                "sim_wavelet.log", out),
            0)
      << out;
  ASSERT_NO_FATAL_FAILURE(record({"paper_case__rbf_smc"}));
  ASSERT_EQ(run({"sim", "--from", file("paper_case__rbf_smc.mcap"), "--controller",
                 config_dir() + "/controllers/wavelet.yaml", "-o", file("whatif"), "--series"},
                "whatif.log", out),
            0)
      << out;
  EXPECT_NE(out.find("applied to the what-if's controller"), std::string::npos) << out;
  EXPECT_NE(out.find("| recorded (rbf_smc) | what-if (wavelet) |"), std::string::npos) << out;
  // Step for step and metric for metric what `sim RUN --controller wavelet.yaml` computes.
  EXPECT_EQ(read_file(file("whatif/series.csv")), read_file(file("sim_wavelet/series.csv")));
  EXPECT_EQ(read_file(file("whatif/metrics.csv")), read_file(file("sim_wavelet/metrics.csv")));
  EXPECT_GT(read_file(file("whatif/series.csv")).size(), 2000u * 20);
}

TEST_F(RunChainRecordings, ARecordingWithoutItsBaseSaysWhichFileIsMissing) {
  ASSERT_NO_FATAL_FAILURE(record({"paper_case__pd_robust"}));
  const std::string old = file("old.mcap");
  drop_run_chain(file("paper_case__pd_robust.mcap"), old);
  std::string out;
  EXPECT_EQ(run({"sim", "--from", old}, "old.log", out), 1) << out;
  EXPECT_NE(out.find("run/paper_case__pd_robust.yaml extends '" + file("cases/paper_case.yaml") + "'"), std::string::npos)
      << out;
  EXPECT_NE(out.find("which the recording does not carry"), std::string::npos) << out;
  EXPECT_NE(out.find("--run-dir DIR, a directory holding paper_case.yaml; the original path no longer exists"),
            std::string::npos)
      << out;
  EXPECT_EQ(out.find("bit-identical"), std::string::npos) << "it re-ran something else:\n" << out;

  fs::rename(file("moved_cases"), file("cases"));  // the original is back: the message points at it
  EXPECT_EQ(run({"sim", "--from", old}, "old_back.log", out), 1) << out;
  EXPECT_NE(out.find("the original still exists, so --run-dir " + file("cases")), std::string::npos) << out;
  fs::rename(file("cases"), file("moved_cases"));

  // Supplied by hand, level by level by file name: the re-run is the recorded run again.
  fs::create_directories(file("supplied"));
  fs::copy_file(file("moved_cases/paper_case.yaml"), file("supplied/paper_case.yaml"));
  EXPECT_EQ(run({"sim", "--from", old, "--run-dir", file("supplied")}, "old_half.log", out), 1) << out;
  EXPECT_NE(out.find("--run-dir " + file("supplied") + " holds no paper_base.yaml"), std::string::npos) << out;
  fs::copy_file(file("moved_base/paper_base.yaml"), file("supplied/paper_base.yaml"));
  EXPECT_EQ(run({"sim", "--from", old, "--run-dir", file("supplied"), "-o", file("from_old"), "--series"},
                "old_supplied.log", out),
            0)
      << out;
  EXPECT_NE(out.find(file("supplied/paper_base.yaml") + " (from --run-dir)"), std::string::npos) << out;
  const StepCheck check = check_steps(old, file("from_old/series.csv"), 2);
  EXPECT_EQ(check.equal, check.steps) << check.first_difference;
  EXPECT_GT(check.steps, 0u);
}

}  // namespace
}  // namespace adaptarm::report
