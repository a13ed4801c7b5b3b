#pragma once
// `adaptarm report FILE.mcap… -o DIR`: metrics table over all recordings and figures per run
// and per scenario.
#include <ostream>
#include <string>
#include <vector>

#include "adaptarm/metrics/run_metrics.hpp"

namespace adaptarm::report {

struct ReportOptions {
  std::string output_dir = "report";
  double window_start = 5.0;  ///< s; start of the "after" window of the metrics
  bool plots = true;          ///< false: metrics only (no gnuplot needed)
};

struct ReportResult {
  std::vector<metrics::RunMetrics> runs;  ///< in the order of the files
  std::vector<std::string> files;         ///< everything written (metrics.csv, metrics.md, PNGs)
};

/// Reads every recording (throws ReportError naming the first unusable file, before writing
/// anything), writes DIR/metrics.csv and DIR/metrics.md, and with plots the figures; progress
/// lines go to `log`. Checks for gnuplot first when plots are wanted.
ReportResult write_report(const std::vector<std::string>& recordings, const ReportOptions& options, std::ostream& log);

}  // namespace adaptarm::report
