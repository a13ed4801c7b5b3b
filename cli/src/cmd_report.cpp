// adaptarm report FILE.mcap… -o DIR: the metrics table of `adaptarm sim` and Fig. 4-style plots
// from recordings.
#include <iostream>

#include "adaptarm/metrics/tables.hpp"
#include "adaptarm/report/recording_series.hpp"
#include "adaptarm/report/report.hpp"
#include "commands.hpp"

namespace adaptarm::cli {

void register_report(CLI::App& app, std::function<int()>& run) {
  struct Options {
    std::vector<std::string> files;
    report::ReportOptions report;
    bool no_plots = false;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("report", "Metrics (metrics.csv, metrics.md) and PNG figures from MCAP recordings");
  cmd->add_option("files", o->files, "Recordings (.mcap)")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", o->report.output_dir, "Output directory")->capture_default_str();
  cmd->add_option("--window-start", o->report.window_start, "Start of the steady-state metrics window [s]")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_flag("--no-plots", o->no_plots, "Metrics only (no gnuplot needed)");
  cmd->callback([o, &run] {
    run = [o] {
      o->report.plots = !o->no_plots;
      try {
        const report::ReportResult result = report::write_report(o->files, o->report, std::cerr);
        std::cout << metrics::to_markdown(result.runs);
        // result.files: metrics.csv, metrics.md, then the PNGs (each beside its data and gnuplot script).
        const std::size_t figures = result.files.size() - 2;
        std::cerr << "wrote metrics.csv, metrics.md" << (figures ? " and " + std::to_string(figures) + " PNG figures (with "
                                                                   "their data and gnuplot scripts)" : std::string())
                  << " to " << o->report.output_dir << '\n';
        return 0;
      } catch (const report::ReportError& e) {
        std::cerr << "adaptarm report: " << e.what() << '\n';
        return 1;
      }
    };
  });
}

}  // namespace adaptarm::cli
