// Figures: produced (exist, non-empty PNG) when gnuplot is present; a clear error when it is not.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "adaptarm/report/plots.hpp"
#include "adaptarm/report/report.hpp"
#include "synthetic_recording.hpp"

namespace adaptarm::report {
namespace {

namespace fs = std::filesystem;

bool is_png(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[8] = {};
  in.read(magic, 8);
  return in && std::string(magic + 1, 3) == "PNG";
}

TEST(Plots, RunFiguresAndScenarioOverlayAreWritten) {
  try {
    find_gnuplot();
  } catch (const ReportError& e) {
    FAIL() << "gnuplot is part of the set-up (tools/setup.sh): " << e.what();
  }
  const std::string dir = testing::fresh_test_dir();
  testing::SyntheticRun rbf, wn;
  wn.controller = "wavelet";
  wn.weight_sets = 0;  // no weights recorded: no weights figure
  testing::write_synthetic_recording(dir + "/rbf.mcap", rbf);
  testing::write_synthetic_recording(dir + "/wn.mcap", wn);
  ReportOptions options;
  options.output_dir = dir + "/out";
  std::ostringstream log;
  const ReportResult r = write_report({dir + "/rbf.mcap", dir + "/wn.mcap"}, options, log);
  for (const std::string name : {"rbf_positions", "rbf_errors", "rbf_torques", "rbf_norms", "wn_norms", "rbf_sliding",
                                 "rbf_robust", "rbf_weights", "rbf_lyapunov", "wn_sliding", "wn_lyapunov",
                                 "synthetic_compare_errors", "synthetic_compare_log_errors", "synthetic_compare_torques"}) {
    const std::string png = options.output_dir + "/" + name + ".png";
    ASSERT_TRUE(fs::exists(png)) << png;
    EXPECT_GT(fs::file_size(png), 10'000u) << png;
    EXPECT_TRUE(is_png(png)) << png;
  }
  EXPECT_FALSE(fs::exists(options.output_dir + "/wn_weights.png"));
  EXPECT_TRUE(fs::exists(options.output_dir + "/rbf_series.csv"));
  EXPECT_TRUE(fs::exists(options.output_dir + "/rbf.gp"));
  EXPECT_EQ(r.files.size(), 2u + 8u + 7u + 3u);  // tables, two figure sets (wn without weights), one overlay
}

/// Column `name` of a CSV file with a header row.
std::vector<double> csv_column(const std::string& path, const std::string& name) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  std::stringstream h(line);
  for (std::string cell; std::getline(h, cell, ',');) header.push_back(cell);
  const auto at = std::find(header.begin(), header.end(), name);
  if (at == header.end()) return {};
  const auto index = static_cast<std::size_t>(at - header.begin());
  std::vector<double> values;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string cell;
    for (std::size_t i = 0; i <= index && std::getline(row, cell, ','); ++i) {
    }
    values.push_back(std::stod(cell));
  }
  return values;
}

TEST(Plots, AdaptiveControlFiguresPlotTheRecordedTelemetry) {
  const std::string dir = testing::fresh_test_dir();
  testing::SyntheticRun run;
  testing::write_synthetic_recording(dir + "/rbf.mcap", run);
  ReportOptions options;
  options.output_dir = dir + "/out";
  std::ostringstream log;
  write_report({dir + "/rbf.mcap"}, options, log);
  // The series the figures are drawn from carry the recorded values, step by step.
  const std::string csv = options.output_dir + "/rbf_series.csv";
  const auto s2 = csv_column(csv, "s2"), robust1 = csv_column(csv, "robust1"), v = csv_column(csv, "lyapunov"),
             w3 = csv_column(csv, "weight_norm3");
  ASSERT_EQ(s2.size(), static_cast<std::size_t>(run.steps));
  ASSERT_EQ(robust1.size(), s2.size());
  ASSERT_EQ(v.size(), s2.size());
  ASSERT_EQ(w3.size(), s2.size());
  for (int k : {0, 7, 123, run.steps - 1}) {
    const auto i = static_cast<std::size_t>(k);
    EXPECT_DOUBLE_EQ(s2[i], testing::synthetic_sliding(1, k));
    EXPECT_DOUBLE_EQ(robust1[i], testing::synthetic_robust(0, k));
    EXPECT_DOUBLE_EQ(v[i], testing::synthetic_lyapunov(k));
    EXPECT_DOUBLE_EQ(w3[i], testing::synthetic_weight_norm(2, k));
  }
  // V and the error overlay on log axes, |e| taken; the script stays re-runnable beside its CSV.
  const std::string gp = [&] {
    std::ifstream in(options.output_dir + "/rbf.gp");
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  }();
  const auto lyapunov_at = gp.find("rbf_lyapunov.png");
  ASSERT_NE(lyapunov_at, std::string::npos);
  EXPECT_NE(gp.find("set logscale y", lyapunov_at), std::string::npos);
  std::ifstream overlay_in(options.output_dir + "/synthetic_compare.gp");
  std::stringstream overlay;
  overlay << overlay_in.rdbuf();
  EXPECT_NE(overlay.str().find("using 1:(abs($"), std::string::npos) << overlay.str();
  const std::string gnuplot = find_gnuplot();
  fs::remove(options.output_dir + "/rbf_lyapunov.png");
  run_gnuplot(gnuplot, options.output_dir, "rbf.gp");
  EXPECT_GT(fs::file_size(options.output_dir + "/rbf_lyapunov.png"), 10'000u);
}

TEST(Plots, MissingGnuplotIsAClearError) {
  const char* old_path = std::getenv("PATH");
  const std::string saved = old_path != nullptr ? old_path : "";
  ::setenv("PATH", testing::fresh_test_dir().c_str(), 1);  // an empty directory: no gnuplot
  std::string message;
  try {
    find_gnuplot();
  } catch (const ReportError& e) {
    message = e.what();
  }
  ::setenv("PATH", saved.c_str(), 1);
  EXPECT_NE(message.find("gnuplot not found on PATH"), std::string::npos) << message;
}

TEST(Plots, GnuplotErrorsAreReportedWithItsOutput) {
  std::string gnuplot;
  try {
    gnuplot = find_gnuplot();
  } catch (const ReportError& e) {
    FAIL() << "gnuplot is part of the set-up (tools/setup.sh): " << e.what();
  }
  const std::string dir = testing::fresh_test_dir();
  std::ofstream(dir + "/bad.gp") << "this_is_not_a_gnuplot_command\n";
  try {
    run_gnuplot(gnuplot, dir, "bad.gp");
    FAIL() << "no error for a bad script";
  } catch (const ReportError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.gp"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("this_is_not_a_gnuplot_command"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace adaptarm::report
