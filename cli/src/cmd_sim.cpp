// adaptarm sim CONFIG: the closed loop in one process (no DDS), metrics table and optional series.
#include <filesystem>
#include <fstream>
#include <iostream>

#include "adaptarm/config/run_config.hpp"
#include "adaptarm/metrics/tables.hpp"
#include "adaptarm/sim/closed_loop.hpp"
#include "commands.hpp"
#include "series_writer.hpp"

namespace adaptarm::cli {

void register_sim(CLI::App& app, std::function<int()>& run) {
  struct Options {
    std::string config, controller, scenario, robot, output;
    bool series = false;
  };
  auto opt = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("sim", "Run controller and plant in one process (no DDS): the reference run. Exit 2 when the run fails (diverged, or broke a safety limit: what the supervisor would e-stop on)");
  cmd->add_option("config", opt->config, "Run file (config/runs/*.yaml)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--controller", opt->controller, "Controller file overriding the run file's")->check(CLI::ExistingFile);
  cmd->add_option("--scenario", opt->scenario, "Scenario file overriding the run file's")->check(CLI::ExistingFile);
  cmd->add_option("--robot", opt->robot, "Robot file overriding the run file's")->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", opt->output, "Directory for metrics.csv, metrics.md (and series.csv)");
  cmd->add_flag("--series", opt->series, "Also write the per-step time series (series.csv)");
  cmd->callback([opt, &run] {
    run = [opt] {
      config::RunConfig cfg = config::load_run_config(opt->config);
      if (!opt->robot.empty() || !opt->controller.empty() || !opt->scenario.empty()) {
        cfg = config::make_run_config(opt->robot.empty() ? cfg.robot.source_file : opt->robot,
                                      opt->controller.empty() ? cfg.controller_file : opt->controller,
                                      opt->scenario.empty() ? cfg.scenario.source_file : opt->scenario,
                                      cfg.control_period, cfg.plant_substep);
      }
      std::unique_ptr<SeriesWriter> series;
      if (opt->series) {
        if (opt->output.empty()) throw std::runtime_error("--series needs --output DIR");
        std::filesystem::create_directories(opt->output);
        series = std::make_unique<SeriesWriter>(opt->output + "/series.csv", cfg.robot.dof);
      }
      const sim::RunResult result = sim::run_closed_loop(cfg, [&](const sim::StepView& v) {
        if (series) series->write(v);
      });
      const std::vector<metrics::RunMetrics> runs{result.metrics};
      std::cout << metrics::to_markdown(runs);
      if (result.failed()) {
        std::cerr << "adaptarm sim: FAILED: " << cfg.controller.type << " on " << cfg.scenario.name << " ("
                  << cfg.robot.name << "): " << result.metrics.failure << '\n';
      }
      if (!opt->output.empty()) {
        std::filesystem::create_directories(opt->output);
        std::ofstream(opt->output + "/metrics.csv") << metrics::to_csv(runs);
        std::ofstream(opt->output + "/metrics.md") << metrics::to_markdown(runs);
      }
      return result.failed() ? 2 : 0;  // SPEC §11: a diverged or e-stopped run is a failed run
    };
  });
}

}  // namespace adaptarm::cli
