#include "adaptarm/report/report.hpp"

#include <filesystem>
#include <fstream>
#include <map>

#include "adaptarm/metrics/tables.hpp"
#include "adaptarm/report/plots.hpp"
#include "adaptarm/report/recording_series.hpp"

namespace adaptarm::report {

ReportResult write_report(const std::vector<std::string>& recordings, const ReportOptions& options, std::ostream& log) {
  namespace fs = std::filesystem;
  if (recordings.empty()) throw ReportError("no recordings given");
  const std::string gnuplot = options.plots ? find_gnuplot() : "";

  std::vector<RunSeries> series;
  std::map<std::string, int> name_uses;
  for (const std::string& path : recordings) {
    log << "reading " << path << "\n" << std::flush;
    series.push_back(build_series(load_recording(path)));
    RunSeries& s = series.back();
    // Two files with the same stem (a.mcap in two folders) must not overwrite each other's figures.
    if (const int uses = name_uses[s.name]++; uses > 0) s.name += "_" + std::to_string(uses + 1);
    if (const std::string gaps = describe_control_gaps(s); !gaps.empty()) log << "  " << gaps << "\n";
    if (s.unmatched_statuses > 0) {
      log << "  " << s.unmatched_statuses << " controller_status messages have no joint_command of the same state_seq "
          << "(not in the metrics)\n";
    }
  }

  ReportResult result;
  for (const RunSeries& s : series) result.runs.push_back(compute_metrics(s, options.window_start));
  fs::create_directories(options.output_dir);
  const fs::path csv = fs::path(options.output_dir) / "metrics.csv";
  const fs::path md = fs::path(options.output_dir) / "metrics.md";
  std::ofstream(csv) << metrics::to_csv(result.runs);
  std::ofstream(md) << metrics::to_markdown(result.runs);
  result.files = {csv.string(), md.string()};
  if (!options.plots) return result;

  std::map<std::string, std::vector<const RunSeries*>> by_scenario;
  for (const RunSeries& s : series) {
    if (!s.has_sample_period()) {
      log << "not plotting " << s.name << ": " << s.failure << "\n";
      continue;
    }
    log << "plotting " << s.name << " (" << s.controller << ", " << s.scenario << ", " << s.steps.size() << " steps, "
        << s.markers.size() << " markers)\n" << std::flush;
    for (const std::string& png : write_run_figures(s, options.output_dir, gnuplot)) result.files.push_back(png);
    by_scenario[s.scenario].push_back(&s);
  }
  for (const auto& [scenario, runs] : by_scenario) {
    log << "plotting scenario " << scenario << " (" << runs.size() << " runs)\n" << std::flush;
    for (const std::string& png : write_scenario_overlay(scenario, runs, options.output_dir, gnuplot)) {
      result.files.push_back(png);
    }
  }
  return result;
}

}  // namespace adaptarm::report
