// The report's metrics of a real lockstep recording (4 processes over DDS, `adaptarm launch`)
// equal what `adaptarm sim` computes in-process for the same run.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "adaptarm/config/run_config.hpp"
#include "adaptarm/report/recording_series.hpp"
#include "adaptarm/sim/closed_loop.hpp"
#include "adaptarm/transport/builtin_backends.hpp"
#include "adaptarm/transport/participant.hpp"
#include "synthetic_recording.hpp"
#include "test_domain.hpp"

namespace adaptarm::report {
namespace {

namespace fs = std::filesystem;

/// Runs `argv` in `dir` with stdout+stderr to dir/launch.log; returns the exit status.
int run_process(const std::vector<std::string>& argv, const std::string& dir) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open((dir + "/launch.log").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, STDOUT_FILENO);
    ::dup2(fd, STDERR_FILENO);
    if (::chdir(dir.c_str()) != 0) ::_exit(126);
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void expect_close(double report, double sim, const std::string& what) {
  EXPECT_NEAR(report, sim, 1e-12 * std::max(1.0, std::abs(sim))) << what;
}

TEST(ReportVsSim, LockstepRecordingGivesTheSimMetrics) {
  transport::register_builtin_backends();
  std::string dds;
  for (transport::Vendor v : transport::available_vendors()) {
    if (v != transport::Vendor::kInMemory) dds = std::string(transport::to_string(v));
  }
  ASSERT_FALSE(dds.empty()) << "no DDS backend built (tools/setup.sh installs both): a multi-process stack cannot run";

  // The paper's nominal case, shortened to 3 s (window from 1 s) to keep the test quick.
  const std::string dir = testing::fresh_test_dir();
  const std::string config_dir = ADAPTARM_CONFIG_DIR;
  std::string scenario = read_text(config_dir + "/scenarios/paper_nominal.yaml");
  scenario.replace(scenario.find("duration: 10.0"), 14, "duration: 3.0");
  scenario.replace(scenario.find("window_start: 5.0"), 17, "window_start: 1.0");
  std::ofstream(dir + "/short_nominal.yaml") << scenario;
  std::ofstream(dir + "/short_run.yaml") << "robot: " << config_dir << "/robots/two_link_paper.yaml\n"
                                         << "controller: " << config_dir << "/controllers/rbf_smc.yaml\n"
                                         << "scenario: " << dir << "/short_nominal.yaml\n"
                                         << "control_period: 0.001\nplant_substep: 0.0001\n";
  const int domain = 90;  // its own (docs/testing.md); other test runs on the machine: the pid partition
  const int rc = run_process({ADAPTARM_EXE, "launch", config_dir + "/stacks/paper_lockstep.yaml", "--set",
                              "domain=" + adaptarm::testing::test_domain_text(domain), "--set", "partition=vs_sim" + std::to_string(::getpid()),
                              "--set", "dds=" + dds, "--set",
                              "run=" + dir + "/short_run.yaml"},
                             dir);
  ASSERT_EQ(rc, 0) << read_text(dir + "/launch.log");
  // The stack's recorder names its file after the run: short_run_YYYY_MM_DD-HH_MM_SS.mcap.
  std::string recording;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("short_run_", 0) == 0 && entry.path().extension() == ".mcap") recording = entry.path().string();
  }
  ASSERT_FALSE(recording.empty()) << "no short_run_*.mcap in " << dir << ": " << read_text(dir + "/launch.log");

  const config::RunConfig run = config::load_run_config(dir + "/short_run.yaml");
  const sim::RunResult reference = sim::run_closed_loop(run);
  const RunSeries series = build_series(load_recording(recording));
  const metrics::RunMetrics m = compute_metrics(series, run.scenario.metrics_window_start);
  const metrics::RunMetrics& s = reference.metrics;

  EXPECT_EQ(m.controller, s.controller);
  EXPECT_EQ(m.scenario, s.scenario);
  EXPECT_EQ(m.samples, s.samples);
  EXPECT_EQ(series.unmatched_statuses, 0u);
  expect_close(m.sample_period, s.sample_period, "sample period");
  expect_close(m.duration, s.duration, "duration");
  ASSERT_EQ(m.joints.size(), s.joints.size());
  for (std::size_t j = 0; j < s.joints.size(); ++j) {
    const std::string joint = "joint " + std::to_string(j + 1) + ": ";
    expect_close(m.joints[j].rms_error, s.joints[j].rms_error, joint + "rms_error");
    expect_close(m.joints[j].rms_error_after, s.joints[j].rms_error_after, joint + "rms_error_after");
    expect_close(m.joints[j].max_error, s.joints[j].max_error, joint + "max_error");
    expect_close(m.joints[j].max_error_after, s.joints[j].max_error_after, joint + "max_error_after");
    expect_close(m.joints[j].iae, s.joints[j].iae, joint + "iae");
    expect_close(m.joints[j].rms_torque, s.joints[j].rms_torque, joint + "rms_torque");
    expect_close(m.joints[j].torque_tv, s.joints[j].torque_tv, joint + "torque_tv");
    expect_close(m.joints[j].peak_torque, s.joints[j].peak_torque, joint + "peak_torque");
  }
}

}  // namespace
}  // namespace adaptarm::report
