// Realtime recordings: CLOCK_MONOTONIC stamps become stack time from step 0, states nothing
// answered and safe-mode periods become shaded intervals, and `report` gives finite metrics and
// every figure — also for a recording cut short by a SIGKILLed recorder.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "adaptarm/recorder/mcap_reader.hpp"
#include "adaptarm/report/recording_series.hpp"
#include "adaptarm/report/report.hpp"
#include "synthetic_recording.hpp"

namespace adaptarm::report {
namespace {

namespace fs = std::filesystem;

// A 1 kHz realtime run 5 000 s after boot, wake-ups ±0.3 ms off the period.
testing::SyntheticRun realtime_run() {
  testing::SyntheticRun run;
  run.period = 1e-3;
  run.clock_origin_ns = 5'000'123'456'789;
  run.jitter_ns = 300'000;
  run.announced_duration = 0.2;  // the 200 steps
  return run;
}

TEST(RealtimeSeries, StampsCountFromStepZero) {
  const std::string path = testing::fresh_test_dir() + "/rt.mcap";
  const testing::SyntheticRun run = realtime_run();
  testing::write_synthetic_recording(path, run);
  const RunSeries s = build_series(load_recording(path));
  EXPECT_EQ(s.clock, StackClock::kMonotonic);
  EXPECT_EQ(s.origin_ns, static_cast<std::int64_t>(run.clock_origin_ns));
  EXPECT_NEAR(s.sample_period, run.period, 1e-9);
  // Every step is in, although the stamps are 5 000 s past the announced 0.2 s duration.
  ASSERT_EQ(s.steps.size(), 200u);
  for (int k : {0, 1, 2, 199}) {
    const double jitter = k == 0 ? 0 : (k % 2 ? 3e-4 : -3e-4);
    EXPECT_NEAR(s.steps[static_cast<std::size_t>(k)].t, k * run.period + jitter, 1e-9) << "step " << k;
  }
  ASSERT_EQ(s.markers.size(), 5u);
  EXPECT_NEAR(s.markers[0].t, 0.050 - 3e-4 * 0, 3.1e-4);  // param change applied at step 50
  EXPECT_NEAR(s.markers[2].t, 0.100, 3.1e-4);             // estop at step 100
  EXPECT_EQ(s.markers[3].label, "deadline missed x3");
  ASSERT_FALSE(s.truth.empty());
  EXPECT_NEAR(s.truth.front().t, 0.0, 1e-12);
  EXPECT_EQ(s.unanswered_states, 0u);
  EXPECT_TRUE(s.intervals.empty());
  EXPECT_EQ(describe_control_gaps(s),
            "realtime recording: 200 states, 0 unanswered (0 runs), 0 periods in safe mode (0 runs), 0 states not recorded");
}

TEST(RealtimeSeries, LockstepStampsKeepTheirOrigin) {
  const std::string path = testing::fresh_test_dir() + "/ls.mcap";
  testing::write_synthetic_recording(path, {});
  const RunSeries s = build_series(load_recording(path));
  EXPECT_EQ(s.clock, StackClock::kSimulated);
  EXPECT_EQ(s.origin_ns, 0);
  EXPECT_EQ(describe_control_gaps(s), "");
}

TEST(RealtimeSeries, UnansweredStatesAndSafeModeBecomeIntervals) {
  const std::string path = testing::fresh_test_dir() + "/gaps.mcap";
  testing::SyntheticRun run = realtime_run();
  run.unanswered = {10, 11, 12, 90};
  run.safe_from = 150;
  run.safe_to = 160;
  testing::write_synthetic_recording(path, run);
  const RunSeries s = build_series(load_recording(path));
  EXPECT_EQ(s.steps.size(), 196u);
  EXPECT_EQ(s.states, 200u);
  EXPECT_EQ(s.unanswered_states, 4u);
  EXPECT_EQ(s.safe_mode_periods, 10u);
  ASSERT_EQ(s.intervals.size(), 3u);
  EXPECT_EQ(s.intervals[0].kind, IntervalKind::kUnanswered);
  EXPECT_EQ(s.intervals[0].periods, 3u);
  EXPECT_NEAR(s.intervals[0].from, 0.010, 3.1e-4);
  EXPECT_NEAR(s.intervals[0].to, 0.013, 3.1e-4);
  EXPECT_EQ(s.intervals[1].periods, 1u);
  EXPECT_EQ(s.intervals[2].kind, IntervalKind::kSafeMode);
  EXPECT_EQ(s.intervals[2].periods, 10u);
  EXPECT_NEAR(s.intervals[2].from, 0.150, 3.1e-4);
  EXPECT_EQ(describe_control_gaps(s),
            "realtime recording: 200 states, 4 unanswered (2 runs), 10 periods in safe mode (1 runs), 0 states not recorded");
}

bool finite_metrics(const metrics::RunMetrics& m) {
  if (m.samples <= 0 || m.joints.empty()) return false;
  for (const auto& j : m.joints) {
    for (double v : {j.rms_error, j.rms_error_after, j.iae, j.torque_tv, j.peak_torque}) {
      if (!std::isfinite(v)) return false;
    }
  }
  return true;
}

void expect_every_figure(const ReportResult& r, const std::string& dir, const std::string& name) {
  for (const std::string figure :
       {"_positions", "_errors", "_torques", "_norms", "_sliding", "_robust", "_weights", "_lyapunov"}) {
    const std::string png = dir + "/" + name + figure + ".png";
    ASSERT_TRUE(fs::exists(png)) << png;
    EXPECT_GT(fs::file_size(png), 10'000u) << png;
  }
  EXPECT_EQ(r.files.size(), 2u + 8u + 3u);  // tables, one run's figures, the scenario overlays
}

TEST(RealtimeSeries, ReportGivesFiniteMetricsAndEveryFigure) {
  const std::string dir = testing::fresh_test_dir();
  testing::SyntheticRun run = realtime_run();
  run.unanswered = {10, 11, 12};
  run.safe_from = 150;
  run.safe_to = 160;
  testing::write_synthetic_recording(dir + "/rt.mcap", run);
  ReportOptions options;
  options.output_dir = dir + "/out";
  options.window_start = 0.1;
  std::ostringstream log;
  const ReportResult r = write_report({dir + "/rt.mcap"}, options, log);
  ASSERT_EQ(r.runs.size(), 1u);
  EXPECT_EQ(r.runs[0].samples, 197);
  EXPECT_TRUE(finite_metrics(r.runs[0]));
  expect_every_figure(r, options.output_dir, "rt");
  EXPECT_NE(log.str().find("realtime recording: 200 states, 3 unanswered"), std::string::npos) << log.str();
  std::stringstream script;
  script << std::ifstream(options.output_dir + "/rt.gp").rdbuf();
  EXPECT_NE(script.str().find("set object 1 rect from"), std::string::npos);  // the shading
  EXPECT_NE(script.str().find("orange = safe mode"), std::string::npos);
}

TEST(RealtimeSeries, RecordingOfAKilledRecorderStillReports) {
  const std::string dir = testing::fresh_test_dir();
  testing::SyntheticRun run = realtime_run();
  run.steps = 2000;
  run.announced_duration = 2.0;
  run.chunk_size = 32 * 1024;  // several chunks, so a cut keeps some of them
  testing::write_synthetic_recording(dir + "/whole.mcap", run);
  const recorder::McapReader complete = recorder::McapReader::open(dir + "/whole.mcap");
  ASSERT_GE(complete.chunk_indexes().size(), 4u);
  // Cut inside the fourth chunk, as a SIGKILL during its write leaves the file.
  const recorder::ChunkIndex& fourth = complete.chunk_indexes()[3];
  fs::copy_file(dir + "/whole.mcap", dir + "/killed.mcap");
  fs::resize_file(dir + "/killed.mcap", fourth.chunk_start_offset + fourth.chunk_length / 2);
  ReportOptions options;
  options.output_dir = dir + "/out";
  std::ostringstream log;
  const ReportResult r = write_report({dir + "/killed.mcap"}, options, log);
  ASSERT_EQ(r.runs.size(), 1u);
  EXPECT_GT(r.runs[0].samples, 100);
  EXPECT_LT(r.runs[0].samples, 2000);
  EXPECT_TRUE(finite_metrics(r.runs[0]));
  expect_every_figure(r, options.output_dir, "killed");
}

}  // namespace
}  // namespace adaptarm::report
