// Figures: produced (exist, non-empty PNG) when gnuplot is present; a clear error when it is not.
#include <gtest/gtest.h>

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
  testing::write_synthetic_recording(dir + "/rbf.mcap", rbf);
  testing::write_synthetic_recording(dir + "/wn.mcap", wn);
  ReportOptions options;
  options.output_dir = dir + "/out";
  std::ostringstream log;
  const ReportResult r = write_report({dir + "/rbf.mcap", dir + "/wn.mcap"}, options, log);
  for (const std::string name : {"rbf_positions", "rbf_errors", "rbf_torques", "rbf_norms", "wn_norms",
                                 "synthetic_compare_errors", "synthetic_compare_torques"}) {
    const std::string png = options.output_dir + "/" + name + ".png";
    ASSERT_TRUE(fs::exists(png)) << png;
    EXPECT_GT(fs::file_size(png), 10'000u) << png;
    EXPECT_TRUE(is_png(png)) << png;
  }
  EXPECT_TRUE(fs::exists(options.output_dir + "/rbf_series.csv"));
  EXPECT_TRUE(fs::exists(options.output_dir + "/rbf.gp"));
  EXPECT_EQ(r.files.size(), 2u + 4u + 4u + 2u);  // tables, two Fig. 4 sets, one overlay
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
