// Decoding a recording into series, marker extraction, metrics, and errors for bad files.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "adaptarm/metrics/tables.hpp"
#include "adaptarm/report/recording_series.hpp"
#include "adaptarm/report/report.hpp"
#include "synthetic_recording.hpp"

namespace adaptarm::report {
namespace {

using testing::SyntheticRun;

/// One 1-joint step k of a hand-made recording (1 ms apart): the controller's status, and its
/// command `tau` unless `tau` is empty (a lost command).
void add_step(DecodedRecording& rec, std::uint64_t k, const std::string& controller, double q_desired,
              std::vector<double> tau) {
  msg::ControllerStatus st;
  st.stamp_ns = k * 1'000'000;
  st.state_seq = k;
  st.controller = controller;
  st.q_desired = st.error = {q_desired};
  rec.controller_statuses.push_back(st);
  if (tau.empty()) return;
  msg::JointCommand c;
  c.state_seq = k;
  c.tau = std::move(tau);
  rec.joint_commands.push_back(c);
}

TEST(Series, DecodesEveryStepOnStackTime) {
  const std::string path = testing::fresh_test_dir() + "/run_a.mcap";
  const SyntheticRun run;
  testing::write_synthetic_recording(path, run);
  const RunSeries s = build_series(load_recording(path));
  EXPECT_EQ(s.name, "run_a");
  EXPECT_EQ(s.controller, "rbf_smc");
  EXPECT_EQ(s.scenario, "synthetic");
  EXPECT_EQ(s.dof, 2);
  EXPECT_DOUBLE_EQ(s.sample_period, run.period);
  EXPECT_EQ(s.unmatched_statuses, 0u);
  ASSERT_EQ(s.steps.size(), static_cast<std::size_t>(run.steps));
  for (int k : {0, 1, 57, run.steps - 1}) {
    const StepSample& step = s.steps[static_cast<std::size_t>(k)];
    EXPECT_EQ(step.seq, static_cast<std::uint64_t>(k));
    EXPECT_EQ(step.stamp_ns, testing::synthetic_stamp(run, k));
    EXPECT_DOUBLE_EQ(step.t, static_cast<double>(testing::synthetic_stamp(run, k)) / 1e9);
    for (int j = 0; j < 2; ++j) {
      EXPECT_EQ(step.error[static_cast<std::size_t>(j)], testing::synthetic_error(j, k));
      EXPECT_EQ(step.tau[static_cast<std::size_t>(j)], testing::synthetic_torque(j, k));
      EXPECT_NEAR(step.q[static_cast<std::size_t>(j)] + step.error[static_cast<std::size_t>(j)],
                  step.q_desired[static_cast<std::size_t>(j)], 1e-15);
    }
    EXPECT_DOUBLE_EQ(step.m_hat_norm, 4.0 + 0.001 * k);
  }
  ASSERT_EQ(s.truth.size(), static_cast<std::size_t>(run.steps));
  EXPECT_EQ(s.truth.back().g_norm, 32.0);
}

TEST(Series, StepsAtOrPastTheAnnouncedDurationAreLeftOut) {
  const std::string path = testing::fresh_test_dir() + "/short.mcap";
  SyntheticRun run;
  run.announced_duration = 150 * run.period;  // like sim: steps 0..149
  testing::write_synthetic_recording(path, run);
  const RunSeries s = build_series(load_recording(path));
  EXPECT_DOUBLE_EQ(s.duration, 1.5);
  ASSERT_EQ(s.steps.size(), 150u);
  EXPECT_EQ(s.steps.back().seq, 149u);
}

TEST(Series, ScenarioFallsBackToTheFileStem) {
  const std::string path = testing::fresh_test_dir() + "/no_start.mcap";
  SyntheticRun run;
  run.with_run_start = false;
  testing::write_synthetic_recording(path, run);
  EXPECT_EQ(build_series(load_recording(path)).scenario, "no_start");
}

TEST(Series, ResentCommandsCountOnceAndStatusesWithoutCommandAreReported) {
  DecodedRecording rec;
  rec.source = "/tmp/x.mcap";
  for (std::uint64_t k = 0; k < 4; ++k) {
    const double q_desired = 0.1 * static_cast<double>(k);
    if (k == 2) {
      add_step(rec, k, "pd_robust", q_desired, {});  // this step's command was lost
      continue;
    }
    add_step(rec, k, "pd_robust", q_desired, {static_cast<double>(k)});
    if (k == 1) {
      msg::JointCommand resent;  // a re-sent answer: the first one counts
      resent.state_seq = k;
      resent.tau = {99.0};
      rec.joint_commands.push_back(resent);
    }
  }
  const RunSeries s = build_series(rec);
  ASSERT_EQ(s.steps.size(), 3u);
  EXPECT_EQ(s.unmatched_statuses, 1u);
  EXPECT_EQ(s.steps[1].tau[0], 1.0);
  EXPECT_TRUE(std::isnan(s.steps[0].q[0]));  // no joint_state recorded
  EXPECT_DOUBLE_EQ(s.sample_period, 1e-3);
}

// SPEC §11: a run with an e-stop (or a state the controller refused) is a failed run; the report
// says so in its row and under the table, a completed run has no mark.
TEST(Series, AnEstoppedRunIsMarkedFailedInTheMetricsTable) {
  auto recording = [](bool with_estop) {
    DecodedRecording rec;
    rec.source = "/tmp/failed.mcap";
    for (std::uint64_t k = 0; k < 4; ++k) add_step(rec, k, "rbf_smc", 0.0, {1.0});
    if (with_estop) {
      msg::Event e;
      e.kind = msg::EventKind::kEstop;
      e.stamp_ns = 2'000'000;
      e.detail = "velocity limit on joint 1: |q̇| = 32 rad/s > 20 rad/s";
      rec.events.push_back(e);
    }
    return rec;
  };
  const RunSeries failed = build_series(recording(true));
  EXPECT_EQ(failed.failure, "e-stop at 0.002 s: velocity limit on joint 1: |q̇| = 32 rad/s > 20 rad/s");
  const metrics::RunMetrics m = compute_metrics(failed, 0.0);
  EXPECT_EQ(m.failure, failed.failure);
  const std::string md = metrics::to_markdown({m});
  EXPECT_NE(md.find("| rbf_smc **FAILED** |"), std::string::npos) << md;
  EXPECT_NE(md.find("Failed runs"), std::string::npos) << md;
  EXPECT_NE(md.find(failed.failure), std::string::npos) << md;
  EXPECT_NE(metrics::to_csv({m}).find("," + failed.failure + "\n"), std::string::npos);  // the last column

  const RunSeries ok = build_series(recording(false));
  EXPECT_TRUE(ok.failure.empty());
  const std::string ok_md = metrics::to_markdown({compute_metrics(ok, 0.0)});
  EXPECT_EQ(ok_md.find("FAILED"), std::string::npos) << ok_md;
}

TEST(Markers, AcceptedChangesAndSafetyEventsBecomeMarkers) {
  const std::string path = testing::fresh_test_dir() + "/markers.mcap";
  const SyntheticRun run;
  testing::write_synthetic_recording(path, run);
  const RunSeries s = build_series(load_recording(path));
  // request 0 (current set) and the refused request 8 are no markers; 3 deadline misses are one.
  const struct {
    MarkerKind kind;
    int step;  // -1: not checked
    std::string label;
  } expected[] = {{MarkerKind::kParamChange, 50, "lambda = [8, 8]"},
                  {MarkerKind::kDisturbance, 80, "sine (d1)"},
                  {MarkerKind::kEstop, 100, "estop: joint 1 speed"},
                  {MarkerKind::kDeadlineMissed, 120, "deadline missed x3"},
                  {MarkerKind::kSafeModeEnter, -1, "safe_mode_enter: controller silent"}};
  ASSERT_EQ(s.markers.size(), std::size(expected));
  for (std::size_t i = 0; i < std::size(expected); ++i) {
    EXPECT_EQ(s.markers[i].kind, expected[i].kind) << "marker " << i;
    if (expected[i].step >= 0) {
      EXPECT_DOUBLE_EQ(s.markers[i].t, expected[i].step * run.period) << "marker " << i;
    }
    EXPECT_EQ(s.markers[i].label, expected[i].label) << "marker " << i;
  }
}

// A recording made before Parameter.units was added is still read: its own schema says its
// ParamEvents lack the field, so they decode by that layout (units empty), the markers unchanged.
TEST(Series, ARecordingOfAnOlderBuildWithoutParameterUnitsIsRead) {
  const std::string dir = testing::fresh_test_dir();
  SyntheticRun older;
  older.before_parameter_units = true;
  testing::write_synthetic_recording(dir + "/older.mcap", older);
  testing::write_synthetic_recording(dir + "/today.mcap", SyntheticRun{});
  const DecodedRecording old_rec = load_recording(dir + "/older.mcap");
  const DecodedRecording new_rec = load_recording(dir + "/today.mcap");
  ASSERT_EQ(old_rec.param_events.size(), 3u);
  ASSERT_EQ(new_rec.param_events.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    msg::ParamEvent expected = new_rec.param_events[i];
    ASSERT_EQ(expected.parameters.size(), 2u);
    EXPECT_EQ(expected.parameters[0].units, "1/s") << "today's recording carries the units";
    for (msg::Parameter& p : expected.parameters) p.units.clear();
    EXPECT_EQ(old_rec.param_events[i], expected) << "param_event " << i;
  }
  EXPECT_EQ(old_rec.joint_states.size(), new_rec.joint_states.size());
  const RunSeries old_series = build_series(old_rec), new_series = build_series(new_rec);
  ASSERT_EQ(old_series.markers.size(), new_series.markers.size());
  for (std::size_t i = 0; i < old_series.markers.size(); ++i) {
    EXPECT_EQ(old_series.markers[i].label, new_series.markers[i].label) << "marker " << i;
  }
}

TEST(Markers, ParamChangeWithoutItsStateUsesSeqTimesPeriod) {
  DecodedRecording rec;
  msg::ParamEvent p;
  p.request_id = 3;
  p.accepted = true;
  p.name = "k";
  p.applied_at_seq = 250;
  rec.param_events.push_back(p);
  const std::vector<Marker> markers = extract_markers(rec, 0.002);
  ASSERT_EQ(markers.size(), 1u);
  EXPECT_DOUBLE_EQ(markers[0].t, 0.5);
  EXPECT_EQ(markers[0].label, "k");
}

TEST(Metrics, EqualTheAccumulatorOverTheRecordedSamples) {
  const std::string path = testing::fresh_test_dir() + "/metrics.mcap";
  const SyntheticRun run;
  testing::write_synthetic_recording(path, run);
  const metrics::RunMetrics m = compute_metrics(build_series(load_recording(path)), 1.0);
  metrics::MetricsAccumulator expected_acc(2, run.period, 1.0);
  for (int k = 0; k < run.steps; ++k) {
    expected_acc.add(static_cast<double>(testing::synthetic_stamp(run, k)) / 1e9,
                     Eigen::Vector2d(testing::synthetic_error(0, k), testing::synthetic_error(1, k)),
                     Eigen::Vector2d(testing::synthetic_torque(0, k), testing::synthetic_torque(1, k)));
  }
  const metrics::RunMetrics expected = expected_acc.finish("rbf_smc", "synthetic");
  EXPECT_EQ(m.controller, "rbf_smc");
  EXPECT_EQ(m.scenario, "synthetic");
  EXPECT_EQ(m.samples, run.steps);
  ASSERT_EQ(m.joints.size(), 2u);
  for (std::size_t j = 0; j < 2; ++j) {
    EXPECT_EQ(m.joints[j].rms_error, expected.joints[j].rms_error);
    EXPECT_EQ(m.joints[j].rms_error_after, expected.joints[j].rms_error_after);
    EXPECT_EQ(m.joints[j].iae, expected.joints[j].iae);
    EXPECT_EQ(m.joints[j].torque_tv, expected.joints[j].torque_tv);
    EXPECT_EQ(m.joints[j].peak_torque, expected.joints[j].peak_torque);
  }
  EXPECT_NE(m.joints[0].rms_error_after, m.joints[0].rms_error);  // the window start is used
}

TEST(BadInput, CorruptFileGivesAClearError) {
  const std::string dir = testing::fresh_test_dir();
  const std::string garbage = dir + "/garbage.mcap";
  std::ofstream(garbage) << "this is not an MCAP file at all";
  try {
    load_recording(garbage);
    FAIL() << "no error for a non-MCAP file";
  } catch (const ReportError& e) {
    EXPECT_NE(std::string(e.what()).find(garbage), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not a readable MCAP recording"), std::string::npos) << e.what();
  }
  // A valid file with a flipped byte inside a chunk: indexed read fails its CRC, recovery stops there.
  const std::string flipped = dir + "/flipped.mcap";
  SyntheticRun run;
  run.compression = recorder::Compression::None;
  testing::write_synthetic_recording(flipped, run);
  {
    std::fstream f(flipped, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(std::filesystem::file_size(flipped) / 3));
    f.put('\x5a');
  }
  // The whole run sits in one chunk, so nothing is recoverable: refused, naming file and cause.
  ReportOptions options;
  options.output_dir = dir + "/out";
  options.plots = false;
  std::ostringstream log;
  try {
    write_report({flipped}, options, log);
    FAIL() << "no error for a corrupt chunk";
  } catch (const ReportError& e) {
    EXPECT_NE(std::string(e.what()).find(flipped), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("index unusable"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(options.output_dir + "/metrics.csv"));  // nothing written
}

TEST(Series, AOneStepRunIsAFailedRunWithoutMetrics) {
  DecodedRecording rec;
  rec.source = "/tmp/first_step.mcap";
  add_step(rec, 0, "rbf_smc", 0.1, {2.0});
  msg::Event e;
  e.kind = msg::EventKind::kEstop;
  e.stamp_ns = 0;
  e.detail = "velocity limit on joint 1";
  rec.events.push_back(e);
  const RunSeries series = build_series(rec);
  EXPECT_FALSE(series.has_sample_period());
  ASSERT_EQ(series.steps.size(), 1u);
  EXPECT_EQ(series.failure, "e-stop at 0.000 s: velocity limit on joint 1; 1 step recorded: no sample period, no metrics");
  const metrics::RunMetrics m = compute_metrics(series, 0.0);
  EXPECT_EQ(m.failure, series.failure);
  EXPECT_EQ(m.samples, 1);
  ASSERT_EQ(m.joints.size(), 1u);
  EXPECT_TRUE(std::isnan(m.joints[0].max_error) && std::isnan(m.joints[0].iae) && std::isnan(m.sample_period));
}

TEST(BadInput, RecordingWithoutControllerTopicsIsRefused) {
  DecodedRecording rec;
  rec.source = "only_states.mcap";
  rec.joint_states.resize(3);
  try {
    build_series(rec);
    FAIL() << "no error without controller_status";
  } catch (const ReportError& e) {
    EXPECT_NE(std::string(e.what()).find("controller_status"), std::string::npos) << e.what();
  }
}

/// `adaptarm report --no-plots` over synthetic runs, each written to DIR/<name>.mcap, into DIR/out.
struct SyntheticReport {
  ReportResult result;
  std::string csv, markdown;  ///< DIR/out/metrics.csv and metrics.md
};
SyntheticReport report_over(const std::vector<std::pair<std::string, SyntheticRun>>& runs) {
  const std::string dir = testing::fresh_test_dir();
  std::vector<std::string> files;
  for (const auto& run : runs) {
    files.push_back(dir + "/" + run.first + ".mcap");
    testing::write_synthetic_recording(files.back(), run.second);
  }
  ReportOptions options;
  options.output_dir = dir + "/out";
  options.plots = false;
  std::ostringstream log;
  SyntheticReport report{write_report(files, options, log), "", ""};
  const auto text = [&](const std::string& name) {
    std::ifstream in(options.output_dir + "/" + name);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  report.csv = text("metrics.csv");
  report.markdown = text("metrics.md");
  return report;
}

TEST(Report, WritesTheMetricsTablesOverAllFiles) {
  SyntheticRun b;
  b.controller = "wavelet";
  const SyntheticReport r = report_over({{"a", SyntheticRun{}}, {"b", b}});
  ASSERT_EQ(r.result.runs.size(), 2u);
  EXPECT_EQ(r.result.runs[1].controller, "wavelet");
  EXPECT_NE(r.csv.find("wavelet"), std::string::npos);
  EXPECT_FALSE(r.markdown.empty());
}

// A run that e-stopped at its first step (a one-step recording has no sample period) is a
// FAILED row with its reason, beside the other runs, not a refused file.
TEST(Report, AOneStepRecordingIsAFailedRowOfTheTable) {
  SyntheticRun one_step;
  one_step.steps = 1;
  one_step.controller = "wavelet";
  const SyntheticReport r = report_over({{"whole", SyntheticRun{}}, {"one_step", one_step}});
  ASSERT_EQ(r.result.runs.size(), 2u);
  EXPECT_EQ(r.result.runs[0].failure.find("no sample period"), std::string::npos) << r.result.runs[0].failure;
  EXPECT_EQ(r.result.runs[1].failure, "1 step recorded: no sample period, no metrics");
  // One row per joint of the synthetic 2-joint arm, and the reason under the table.
  EXPECT_NE(r.markdown.find("| synthetic | wavelet **FAILED** | 1 |"), std::string::npos) << r.markdown;
  EXPECT_NE(r.markdown.find("| synthetic | wavelet **FAILED** | 2 |"), std::string::npos) << r.markdown;
  EXPECT_NE(r.markdown.find("- synthetic × wavelet: 1 step recorded: no sample period, no metrics"), std::string::npos)
      << r.markdown;
  EXPECT_NE(r.csv.find("wavelet,synthetic,2,nan,"), std::string::npos) << r.csv;
}

}  // namespace
}  // namespace adaptarm::report
