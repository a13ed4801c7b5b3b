// adaptarm tune RUN.yaml [--controller C.yaml] [--grid G.yaml] [-j N] -o OUT/: a declared grid of
// controller gains, every point run in-process (the `adaptarm sim` loop) on the run's arm and
// scenario, ranked by the worst joint's RMS e after the metrics window. Writes OUT/<controller>.yaml
// (the winner, a controller file), OUT/tune.csv and OUT/tune.md (everything tried), OUT/points/.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "adaptarm/config/config_error.hpp"
#include "adaptarm/config/run_config.hpp"
#include "adaptarm/config/tune_grid.hpp"
#include "adaptarm/launch/process_group.hpp"
#include "adaptarm/sim/tune.hpp"
#include "commands.hpp"
#include "launch_stack.hpp"

namespace adaptarm::cli {
namespace {

namespace fs = std::filesystem;

std::string stem(const std::string& path) { return fs::path(path).stem().string(); }

// "[#########-----------] 12/27  44%  3.1 s elapsed, ETA 4.0 s" on one refreshed line.
class ProgressBar {
 public:
  explicit ProgressBar(std::ostream& out) : out_(out), tty_(::isatty(STDERR_FILENO) != 0) {}
  void operator()(std::size_t done, std::size_t total) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const int percent = total ? static_cast<int>(100 * done / total) : 100;
    // Without a terminal one line per 10 % (a log file has no carriage return).
    if (!tty_ && done != total && percent / 10 == last_decile_) return;
    last_decile_ = percent / 10;
    constexpr int kWidth = 30;
    const int filled = total ? static_cast<int>(kWidth * done / total) : kWidth;
    char line[160];
    const double eta = done ? elapsed / static_cast<double>(done) * static_cast<double>(total - done) : 0.0;
    std::snprintf(line, sizeof line, "[tune] [%s%s] %zu/%zu %3d%%  %.1f s elapsed, ETA %s",
                  std::string(static_cast<std::size_t>(filled), '#').c_str(),
                  std::string(static_cast<std::size_t>(kWidth - filled), '-').c_str(), done, total, percent, elapsed,
                  done ? (std::to_string(static_cast<long>(std::lround(eta))) + " s").c_str() : "?");
    out_ << (tty_ ? "\r" : "") << line << (tty_ && done != total ? "" : "\n") << std::flush;
  }
  double elapsed() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }

 private:
  std::ostream& out_;
  bool tty_;
  int last_decile_ = -1;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

std::string settings_text(const std::vector<config::ControllerSetting>& settings) {
  std::string out;
  for (const auto& s : settings) out += (out.empty() ? "" : ", ") + s.key + " = " + s.value;
  return out;
}

}  // namespace

void register_tune(CLI::App& app, std::function<int()>& run) {
  struct Options {
    std::string run_file, controller, grid, output;
    std::vector<std::string> held_out;
    int jobs = 1;  // add_jobs_option: every core
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand(
      "tune",
      "Search a controller's gains on a declared grid, in-process (no DDS), for the run's arm and scenario. "
      "Objective: the worst joint's RMS tracking error over t >= the scenario's metrics window (5 s in the "
      "shipped ones); a failed point (diverged, e-stop limit, refused gains) ranks last. Writes OUT/<controller>.yaml "
      "(the winner), OUT/tune.csv, OUT/tune.md. Exit 2 when no point completed");
  cmd->add_option("run", o->run_file, "Run file (config/runs/*.yaml): arm, scenario, timing, and the controller to tune")
      ->required()->check(CLI::ExistingFile);
  cmd->add_option("--controller", o->controller, "Controller file to tune instead of the run file's")->check(CLI::ExistingFile);
  cmd->add_option("--grid", o->grid,
                  "Grid file (default: config/tune/<controller type>.yaml here if it exists, else the installed "
                  "or source tree's)")->check(CLI::ExistingFile);
  cmd->add_option("--held-out", o->held_out, "More run files to evaluate every point on (reported, not ranked on)")
      ->check(CLI::ExistingFile);
  add_jobs_option(*cmd, o->jobs);
  cmd->add_option("-o,--output", o->output, "Output directory")->required();
  cmd->callback([o, &run] {
    run = [o]() -> int {
      const config::RunConfig base = config::load_run_config(o->run_file);
      const std::string controller_file = fs::absolute(o->controller.empty() ? base.controller_file : o->controller).string();
      const controller::ControllerConfig controller = config::load_controller_config(controller_file, base.robot.dof);
      std::string grid_file = o->grid;
      if (grid_file.empty()) {
        // The user's working copy first (an edited config/tune/ is what they mean), then the
        // installed or source tree's.
        const std::string name = "tune/" + controller.type + ".yaml";
        const std::string local = "config/" + name, shipped = config_root() + "/" + name;
        grid_file = fs::exists(local) ? local : shipped;
        if (!fs::exists(grid_file)) {
          throw config::ConfigError("no default grid for controller type '" + controller.type + "' (neither " + local +
                                    " nor " + shipped + "): give --grid G.yaml");
        }
      }
      std::cerr << "adaptarm tune: grid " << fs::absolute(grid_file).lexically_normal().string()
                << (o->grid.empty() ? " (the default for " + controller.type + ")" : std::string()) << "\n";
      const config::TuneGrid grid = config::load_tune_grid(grid_file);

      // The cases: the tuning run first, then the grid's held-out cases, then --held-out runs.
      const std::vector<config::TuneCase> cases = config::tune_cases(grid, o->run_file, o->held_out);
      std::vector<std::string> case_names;
      for (const auto& c : cases) case_names.push_back(c.name);

      // Every point as a controller file (what the strict loader checks, and what the winner is).
      const fs::path out = o->output;
      fs::create_directories(out / "points");
      const std::size_t n = config::grid_size(grid);
      std::vector<std::vector<config::RunConfig>> runs(n);
      std::vector<std::string> point_files(n);
      for (std::size_t p = 0; p < n; ++p) {
        const auto settings = config::grid_point(grid, p);
        char file[32];
        std::snprintf(file, sizeof file, "point_%04zu.yaml", p + 1);
        point_files[p] = (out / "points" / file).string();
        std::ofstream(point_files[p]) << "# adaptarm tune, point " << p + 1 << " of " << grid.source_file << ": "
                                      << settings_text(settings) << "\n# on top of " << controller_file << "\n"
                                      << config::controller_yaml_with(controller_file, settings);
        for (const config::TuneCase& c : cases) {
          try {
            runs[p].push_back(config::load_tune_run(c, point_files[p]));
          } catch (const config::ConfigError& e) {
            throw config::ConfigError(grid.source_file + ": point " + std::to_string(p + 1) + " (" + settings_text(settings) +
                                      ") on case '" + c.name + "': " + e.what());
          }
        }
      }

      std::cerr << "[tune] " << controller.type << " (" << controller_file << ") on " << o->run_file << ": " << n
                << " points x " << cases.size() << " case(s) = " << n * cases.size() << " runs on " << o->jobs
                << " threads\n";
      ProgressBar bar(std::cerr);
      const auto results = sim::evaluate_grid(runs, case_names, o->jobs, std::ref(bar));
      const double wall = bar.elapsed();
      const auto ranking = sim::rank_points(grid, results);

      std::ofstream(out / "tune.csv") << sim::tune_table_csv(grid, results, ranking);
      const sim::TunePoint& best = results[ranking.front()];
      const bool have_winner = !best.tuning().failed();
      std::ostringstream summary;
      summary << "# adaptarm tune\n\n"
              << "- run: " << o->run_file << " (" << base.robot.name << ", " << base.scenario.name << ")\n"
              << "- controller: " << controller_file << " (" << controller.type << ")\n"
              << "- grid: " << grid.source_file << ", " << n << " points x " << cases.size() << " case(s), "
              << o->jobs << " threads, " << wall << " s wall\n"
              << "- objective: worst joint's RMS e over t >= " << base.scenario.metrics_window_start
              << " s of the tuning run (lower is better); failed points rank last\n";
      if (grid.robustness.enabled) {
        std::size_t robust = 0;
        for (std::size_t p = 0; p < n; ++p) robust += sim::robustness_failure(grid, results, p).empty() ? 1 : 0;
        std::string margin;
        for (const auto& k : grid.robustness.margin) margin += (margin.empty() ? "" : ", ") + k;
        summary << "- robustness pass: every case completes, held-out worst RMS e <= " << grid.robustness.held_out_limit
                << " rad" << (margin.empty() ? "" : ", and so does the next larger " + margin) << ": " << robust << " of "
                << n << " points robust; robust points rank first\n";
        if (const std::string why = sim::robustness_failure(grid, results, ranking.front()); !why.empty())
          summary << "- no robust point: the winner below does not pass (" << why << "): extend or change the grid\n";
        // The point the tuning score alone would pick, when the pass set it aside.
        const auto by_score = sim::rank_points(results);
        if (by_score.front() != ranking.front() && !results[by_score.front()].tuning().failed()) {
          summary << "- set aside by the robustness pass: point " << by_score.front() + 1 << ": "
                  << settings_text(config::grid_point(grid, by_score.front())) << ": worst-joint RMS e "
                  << results[by_score.front()].tuning().worst_rms_after << " rad, but "
                  << sim::robustness_failure(grid, results, by_score.front()) << "\n";
        }
      }
      if (have_winner) {
        summary << "- winner: point " << best.index + 1 << ": " << settings_text(config::grid_point(grid, best.index))
                << ": worst-joint RMS e " << best.tuning().worst_rms_after << " rad (joint " << best.tuning().worst_joint + 1
                << ")";
        summary << "\n";
        for (std::size_t c = 1; c < best.cases.size(); ++c) {
          const sim::TuneScore& h = best.cases[c];
          summary << "- held out " << h.case_name << ": "
                  << (h.failed() ? "FAILED: " + h.failure : std::to_string(h.worst_rms_after) + " rad (joint " +
                                                                std::to_string(h.worst_joint + 1) + ")")
                  << "\n";
        }
        for (const auto& note : sim::grid_edge_notes(grid, best.index)) summary << "- note: " << note << "\n";
      } else {
        summary << "- no winner: every point failed\n";
      }
      std::size_t failed = 0;
      for (const auto& r : results) failed += r.tuning().failed() ? 1 : 0;
      summary << "- failed points: " << failed << " of " << n << "\n";
      std::ofstream(out / "tune.md") << summary.str() << "\n" << sim::tune_table_markdown(grid, results, ranking);
      std::cout << summary.str();
      if (!have_winner) {
        std::cerr << "adaptarm tune: " << launch::kRunFailedMarker << "every point failed (see " << (out / "tune.md").string()
                  << ")\n";
        return launch::kRunFailedExitCode;
      }
      const fs::path winner = out / (stem(controller_file) + ".yaml");
      std::ifstream point(point_files[best.index]);
      std::ofstream(winner) << "# adaptarm tune winner: point " << best.index + 1 << " of " << n << ", worst-joint RMS e "
                            << best.tuning().worst_rms_after << " rad on " << o->run_file << "\n"
                            << point.rdbuf();
      std::cout << "- wrote " << winner.string() << ", " << (out / "tune.csv").string() << ", "
                << (out / "tune.md").string() << "\n";
      return 0;
    };
  });
}

}  // namespace adaptarm::cli
