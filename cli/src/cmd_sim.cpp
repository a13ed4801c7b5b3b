// adaptarm sim CONFIG: the closed loop in one process (no DDS), metrics table and optional series.
// adaptarm sim --from REC.mcap [--controller C.yaml]: re-runs a recording's configuration from its
// attachments (or a what-if with another controller) and tabulates it beside the recording.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>

#include "adaptarm/config/run_config.hpp"
#include "adaptarm/metrics/tables.hpp"
#include "adaptarm/recorder/mcap_reader.hpp"
#include "adaptarm/report/rerun.hpp"
#include "adaptarm/sim/closed_loop.hpp"
#include "commands.hpp"
#include "series_writer.hpp"

namespace adaptarm::cli {
namespace {

/// `sim --from`: exit 0 when the re-run ran (and, re-running a lockstep recording with its own
/// controller, reproduced it bit for bit), 1 when that reproduction differs, 2 as a plain sim run.
/// The header's second line: which run files the re-run read and whose controller_overrides it
/// applied (to the what-if's controller too, as `sim RUN --controller C` does).
std::string run_files_line(const report::RecordedRun& recorded, bool what_if) {
  if (recorded.run_chain.empty()) return "run: robot, controller and scenario files only (no run file recorded)\n";
  std::string line = "run: " + recorded.run_chain.front();
  for (std::size_t k = 1; k < recorded.run_chain.size(); ++k) line += " extends " + recorded.run_chain[k];
  if (recorded.controller_overrides_from.empty()) return line + "; no controller_overrides\n";
  line += "; controller_overrides of ";
  for (std::size_t k = 0; k < recorded.controller_overrides_from.size(); ++k) {
    line += (k ? ", " : "") + recorded.controller_overrides_from[k];
  }
  return line + (what_if ? " applied to the what-if's controller, as the run applies them to any controller\n"
                         : " applied, as in the recorded run\n");
}

int run_from_recording(const std::string& path, const std::string& controller_file, const std::string& run_dir,
                       const std::string& output, bool with_series) {
  const recorder::McapReader reader = recorder::McapReader::open(path);
  const std::filesystem::path dir = output.empty() ? std::filesystem::temp_directory_path() /
                                                         ("adaptarm-from-" + std::to_string(::getpid()))
                                                   : std::filesystem::path(output) / "from_recording";
  const report::RecordedRun recorded = [&] {
    try {
      return report::load_recorded_run(reader, path, dir.string(), controller_file, run_dir);
    } catch (...) {
      if (output.empty()) std::filesystem::remove_all(dir);
      throw;
    }
  }();
  const report::DecodedRecording decoded = report::decode_recording(reader, path);
  const metrics::RunMetrics recorded_metrics =
      report::compute_metrics(report::build_series(decoded), recorded.run.scenario.metrics_window_start);
  std::vector<report::RerunStep> steps;
  std::unique_ptr<SeriesWriter> series;
  if (with_series) series = std::make_unique<SeriesWriter>(output + "/series.csv", recorded.run.robot.dof);
  const sim::RunResult result = report::rerun(recorded.run, steps, [&](const sim::StepView& v) {
    if (series) series->write(v);
  });
  if (output.empty()) std::filesystem::remove_all(dir);

  const bool what_if = !controller_file.empty();
  const std::string table = report::side_by_side(recorded_metrics, result.metrics, what_if ? "what-if" : "re-run");
  std::cout << path << ": " << recorded.mode << " recording of " << recorded.recorded_controller_file << ", "
            << recorded.run.scenario.name << "; " << (what_if ? "what-if with " + controller_file : std::string("re-run"))
            << "\n"
            << run_files_line(recorded, what_if) << "\n"
            << table;
  if (!output.empty()) {  // the re-run's own table, as `sim RUN -o DIR` writes it, and the comparison
    const std::vector<metrics::RunMetrics> runs{result.metrics};
    std::ofstream(output + "/metrics.csv") << metrics::to_csv(runs);
    std::ofstream(output + "/metrics.md") << metrics::to_markdown(runs);
    std::ofstream(output + "/comparison.md") << table;
  }
  if (result.failed()) {  // as a plain sim run: exit 2 (SPEC §11)
    std::cerr << "adaptarm sim: FAILED: " << (what_if ? "what-if" : "re-run") << " after " << result.steps
              << " steps: " << result.metrics.failure << '\n';
    return 2;
  }
  if (what_if) return 0;
  const report::RerunComparison c = report::compare_with_recording(decoded, steps);
  std::cout << "\nstep by step (q, qd, e, s, robust, weight norms, V, tau): " << c.identical << " of the re-run's "
            << c.rerun_steps << " steps recorded and bit-identical (" << c.recorded_steps << " recorded"
            << (c.past_end > 0 ? ", " + std::to_string(c.past_end) + " answered state(s) past the run's end not compared" : "")
            << ")" << (c.first_difference.empty() ? "" : "; first difference: " + c.first_difference) << "\n";
  if (recorded.mode != "lockstep") {
    std::cout << "(a " << recorded.mode << " recording: its timing is not reproduced, so differences are expected)\n";
    return 0;
  }
  if (!c.bit_identical()) {
    std::cerr << "adaptarm sim --from: the re-run does not reproduce the lockstep recording bit for bit\n";
    return 1;
  }
  return 0;
}

}  // namespace

void register_sim(CLI::App& app, std::function<int()>& run) {
  struct Options {
    std::string config, controller, scenario, robot, output, from, plant, run_dir;
    bool series = false;
    std::optional<double> substep;
  };
  auto opt = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("sim", "Run controller and plant in one process (no DDS): the reference run. Exit 2 when the run fails (diverged, or broke a safety limit: what the supervisor would e-stop on)");
  auto* config = cmd->add_option("config", opt->config, "Run file (config/runs/*.yaml)")->check(CLI::ExistingFile);
  auto* from = cmd->add_option("--from", opt->from,
                               "Re-run a recording's configuration from its attachments and compare (with "
                               "--controller: a what-if)")
                   ->check(CLI::ExistingFile)
                   ->excludes(config);
  cmd->add_option("--controller", opt->controller, "Controller file overriding the run file's")->check(CLI::ExistingFile);
  cmd->add_option("--scenario", opt->scenario, "Scenario file overriding the run file's")->check(CLI::ExistingFile);
  cmd->add_option("--robot", opt->robot, "Robot file overriding the run file's")->check(CLI::ExistingFile);
  cmd->add_option("--plant", opt->plant, "Plant backend overriding the robot file's plant.backend")
      ->check(CLI::IsMember({"rk4", "mujoco"}));
  cmd->add_option("--run-dir", opt->run_dir,
                  "With --from: a directory holding the run files a recording made before adaptarm attached "
                  "the extends: chain lacks (taken by file name)")
      ->check(CLI::ExistingDirectory)
      ->needs(from);
  cmd->add_option("-o,--output", opt->output,
                  "Directory for metrics.csv, metrics.md (and series.csv); with --from also comparison.md and the "
                  "extracted run files (from_recording/)");
  cmd->add_flag("--series", opt->series, "Also write the per-step time series (series.csv; needs -o)");
  cmd->add_option("--substep", opt->substep,
                  "Plant RK4 step [s] overriding the run file's plant_substep (default: the run's, else "
                  "derived from the arm's fastest mode)")
      ->check(CLI::PositiveNumber);
  from->excludes("--scenario")->excludes("--robot")->excludes("--plant")->excludes("--substep");
  cmd->callback([opt, &run] {
    run = [opt] {
      if (opt->series && opt->output.empty()) throw std::runtime_error("--series needs --output DIR");
      if (!opt->output.empty()) std::filesystem::create_directories(opt->output);
      if (!opt->from.empty()) return run_from_recording(opt->from, opt->controller, opt->run_dir, opt->output, opt->series);
      if (opt->config.empty()) throw std::runtime_error("sim: give a run file (CONFIG) or --from REC.mcap");
      // Replaced files keep the run's controller_overrides (e.g. the paper's gains).
      config::RunConfig cfg = config::load_run_config(opt->config, {opt->robot, opt->controller, opt->scenario});
      if (!opt->plant.empty()) {
        config::select_plant_backend(cfg.robot, opt->plant);
        if (cfg.plant_substep_origin.derived) {  // derived for the run's backend: again for this one
          cfg.plant_substep_origin = config::derive_plant_substep(cfg.robot, &cfg.controller, cfg.control_period);
          cfg.plant_substep = cfg.plant_substep_origin.substep;
        }
      }
      for (const std::string& note : cfg.robot.notes) std::cerr << "adaptarm sim: note: " << note << '\n';
      if (opt->substep) {
        if (*opt->substep > cfg.control_period) throw std::runtime_error("--substep: must be <= the control period");
        cfg.plant_substep_origin = config::explicit_plant_substep(*opt->substep, cfg.control_period);
        cfg.plant_substep = *opt->substep;
      }
      std::cerr << "adaptarm sim: plant " << cfg.plant_substep_origin.describe() << '\n';
      std::unique_ptr<SeriesWriter> series;
      if (opt->series) {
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
