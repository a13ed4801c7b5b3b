// adaptarm demo: the main job. Every controller × the shipped cases (run files: the paper's three
// on its two-link arm, three on the 7-DOF arm and the 7-DOF arm on the MuJoCo plant by default) as a distributed lockstep DDS run (recorder, supervisor,
// plant, controller processes), then `adaptarm report` over the recordings: results/metrics.{md,csv},
// plots, recordings. A failed run (e-stop, divergence) is said so, and its recording is reported
// (marked) when it is readable. The folder stays small (SPEC §12: ≤ 50 MB by default): the
// per-step series CSVs the plots are drawn from are removed after the report unless --series
// (12 MB per 7-DOF run; `adaptarm report REC.mcap` re-creates them), and one recording per arm
// is kept: the first controller (the paper's RBF-SMC) on the arm's first case; it re-runs bit for
// bit with `sim --from` and opens in Foxglove, the arm in 3D at 50 Hz. --all-recordings keeps all
// (4 MB per 2-link run, 8 MB per 7-DOF run). The first arm's cases (the paper's table) run first
// and their table is printed before the 7-DOF runs start; --jobs stacks run side by side.
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <set>
#include <string_view>
#include <thread>

#include <sys/resource.h>

#include "adaptarm/config/run_config.hpp"
#include "adaptarm/metrics/tables.hpp"
#include "adaptarm/nodes/node_support.hpp"
#include "adaptarm/report/recording_series.hpp"
#include "adaptarm/report/report.hpp"
#include "commands.hpp"
#include "launch_stack.hpp"

namespace adaptarm::cli {
namespace {

namespace fs = std::filesystem;

// A name from the shipped folder (config/<folder>/<name>.yaml) or a path to a file.
std::string shipped_or_path(const std::string& cfg, const std::string& folder, const std::string& name) {
  if (name.find('/') != std::string::npos || fs::path(name).extension() == ".yaml") return fs::absolute(name).string();
  return cfg + "/" + folder + "/" + name + ".yaml";
}

// The report's per-step NAME_series.csv and NAME_truth.csv files in `dir`; says how much that freed.
void remove_series_csvs(const fs::path& dir) {
  std::uintmax_t bytes = 0;
  std::size_t files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    const auto ends_with = [&](std::string_view suffix) {
      return name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
    };
    if (!entry.is_regular_file() || !(ends_with("_series.csv") || ends_with("_truth.csv"))) continue;
    bytes += entry.file_size();
    fs::remove(entry.path());
    ++files;
  }
  if (files > 0) {
    std::cout << "[demo] removed " << files << " per-step series CSVs (" << bytes / 1000000
              << " MB; --series keeps them, `adaptarm report REC.mcap` re-creates one)\n";
  }
}

// Removes every recording in `dir` but those named in `keep`; says what it kept.
void remove_recordings_except(const fs::path& dir, const std::set<std::string>& keep) {
  std::size_t removed = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".mcap" || keep.count(entry.path().string()) != 0) continue;
    fs::remove(entry.path());
    ++removed;
  }
  if (removed > 0) {
    std::cout << "[demo] kept " << keep.size() << " recordings (the first controller on each arm's first case), removed "
              << removed << " (reported above; --all-recordings keeps them)\n";
  }
}

// CPU time (user + sys) of this process and of the children it has waited for: every finished
// stack, the report, and (getrusage keeps them across exec) what the shell that exec'd it ran
// before, e.g. tools/demo.sh's build.
double cpu_seconds() {
  double cpu = 0;
  for (const int who : {RUSAGE_SELF, RUSAGE_CHILDREN}) {
    rusage usage{};
    ::getrusage(who, &usage);
    for (const timeval& t : {usage.ru_utime, usage.ru_stime}) cpu += static_cast<double>(t.tv_sec) + t.tv_usec * 1e-6;
  }
  return cpu;
}

// A phase's time: what a clock shows and the CPU it took ("12.3 s (CPU 20.1 s)"); on a machine
// shared with other work the CPU figure is the one that does not depend on the load.
struct Stopwatch {
  std::chrono::steady_clock::time_point wall = std::chrono::steady_clock::now();
  double cpu = cpu_seconds();
  std::string since() const {
    char text[64];
    std::snprintf(text, sizeof text, "%.1f s (CPU %.1f s)",
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - wall).count(), cpu_seconds() - cpu);
    return text;
  }
};

std::uintmax_t folder_bytes(const fs::path& dir) {
  std::uintmax_t bytes = 0;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file()) bytes += entry.file_size();
  }
  return bytes;
}

}  // namespace

void register_demo(CLI::App& app, std::function<int()>& run) {
  struct Options {
    std::string output = "results";
    std::vector<std::string> controllers{"rbf_smc", "adaptive_fuzzy", "wavelet", "pd_robust", "computed_torque"};
    std::vector<std::string> runs{"paper_nominal",     "paper_payload",     "paper_disturbance",
                                  "seven_dof_nominal", "seven_dof_payload", "seven_dof_disturbance",
                                  "seven_dof_mujoco"};  // the 7-DOF arm on the MuJoCo plant
    std::string plant_dds = "cyclonedds", controller_dds = "cyclonedds";
    // Domains 50..84 for the default 35 runs. Both vendors put domain d on UDP ports 7400 + 250·d
    // + …; above domain 101 those lie in Linux's ephemeral range (32768–60999), where any other
    // socket may hold one (seen: "failed to bind to ANY:40651: address in use", domain 133).
    int domain_base = 50;
    bool series = false;
    bool all_recordings = false;
    int jobs = 1;  // add_jobs_option: every core
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand(
      "demo", "Every controller × the shipped cases (run files; default the paper's 2-link and the 7-DOF cases, one "
              "of them on the MuJoCo plant) as "
              "multi-process DDS runs → results/. "
              "Exit 2 when a run failed (e-stop, divergence), 1 on any other failure");
  cmd->add_option("-o,--output", o->output, "Results directory")->capture_default_str();
  cmd->add_option("--controllers", o->controllers, "Controller files (config/controllers/<name>.yaml, or paths)")
      ->capture_default_str();
  cmd->add_option("--runs", o->runs,
                  "Cases: run files (config/runs/<name>.yaml, or paths) whose robot, scenario and timing are used "
                  "with every controller")
      ->capture_default_str();
  cmd->add_option("--plant-dds", o->plant_dds, "Vendor of plant, supervisor and recorder")
      ->check(CLI::IsMember({"fastdds", "cyclonedds"}))->capture_default_str();
  cmd->add_option("--controller-dds", o->controller_dds, "Vendor of the controller")
      ->check(CLI::IsMember({"fastdds", "cyclonedds"}))->capture_default_str();
  cmd->add_option("--domain-base", o->domain_base, "First DDS domain id (one per run)")->check(CLI::Range(0, 200))
      ->capture_default_str();
  add_jobs_option(*cmd, o->jobs);
  cmd->add_flag("--series", o->series,
                "Keep the per-step series CSVs the plots are drawn from (<run>_series.csv, <run>_truth.csv)");
  cmd->add_flag("--all-recordings", o->all_recordings,
                "Keep every run's recording (default: one per arm, the first controller on its first case)");
  cmd->callback([o, &run] {
    run = [o]() -> int {
      stack::ShutdownFlag::install();
      const std::string cfg = config_root();
      const fs::path out = fs::absolute(o->output);
      for (const char* d : {"recordings", "runs", "logs"}) fs::create_directories(out / d);
      // Every case and controller file is checked before the first run starts.
      std::vector<config::RunConfig> cases;
      for (const auto& r : o->runs) cases.push_back(config::load_run_config(shipped_or_path(cfg, "runs", r)));
      std::vector<std::string> controller_files;
      for (const auto& c : o->controllers) {
        controller_files.push_back(shipped_or_path(cfg, "controllers", c));
        for (const auto& k : cases) {
          (void)config::load_run_config(k.source_file, {"", controller_files.back(), ""});
        }
      }
      // Every run, in the table's order: the cases in turn, each with every controller.
      struct DemoRun {
        std::string label;  // "case × controller"
        std::string mcap;
        config::StackConfig stack;
        StackOutcome outcome;
        double seconds = 0;
      };
      std::vector<DemoRun> runs;
      std::set<std::string> kept_recordings, arms_kept;  // one per arm: the first controller, its first case
      std::size_t first_arm_runs = 0;  // the leading cases on the first case's arm (the paper's two-link arm)
      bool first_arm_ended = false;
      for (const config::RunConfig& c : cases) {
        const std::string case_name = fs::path(c.source_file).stem().string();
        first_arm_ended = first_arm_ended || c.robot.source_file != cases.front().robot.source_file;
        for (std::size_t j = 0; j < controller_files.size(); ++j) {
          const std::string controller = fs::path(controller_files[j]).stem().string();
          const std::string name = case_name + "__" + controller;
          const fs::path run_file = out / "runs" / (name + ".yaml");
          // The case's run file with this controller: its robot, scenario, timing and the
          // controller_overrides the case is reported with (the paper's gains) all carry over.
          std::ofstream(run_file) << "extends: " << fs::absolute(c.source_file).string() << "\n"
                                  << "controller: " << controller_files[j] << "\n";
          DemoRun r;
          r.label = case_name + " × " + controller;
          r.mcap = (out / "recordings" / (name + ".mcap")).string();
          if (j == 0 && arms_kept.insert(c.robot.source_file).second) kept_recordings.insert(r.mcap);
          r.stack.name = name;
          // A domain per run: runs side by side (--jobs) never see each other.
          r.stack.defaults = {{"run", run_file.string()},
                              {"domain", std::to_string(o->domain_base + static_cast<int>(runs.size() % 100))},
                              {"mode", "lockstep"}};
          const std::map<std::string, std::string> plant_env{{"ADAPTARM_DDS", o->plant_dds}};
          r.stack.processes = {
              // tf for 3D viewers at 50 Hz: smooth to look at, 2 % of the file instead of 45 %.
              {"recorder", "record", {"--output", r.mcap, "--overwrite", "--frames-period", "0.02"}, plant_env, false},
              {"supervisor", "supervisor", {}, plant_env, true},
              {"plant", "plant", {"--wait-for-supervisor"}, plant_env, false},
              {"controller", "controller", {}, {{"ADAPTARM_DDS", o->controller_dds}}, false},
          };
          runs.push_back(std::move(r));
          if (!first_arm_ended) first_arm_runs = runs.size();
        }
      }
      const Stopwatch t0;
      const std::size_t total = runs.size();
      // Runs [begin, end) with up to --jobs stacks at a time. A lockstep run's results do not
      // depend on its timing, and one mostly waits on its round trips, so two share 2 cores
      // well. Each line is printed when its run ends.
      std::mutex print_mutex;
      const auto run_all = [&](std::size_t begin, std::size_t end) {
        std::atomic<std::size_t> next{begin};
        const auto worker = [&] {
          while (!stack::ShutdownFlag::requested()) {
            const std::size_t i = next++;
            if (i >= end) return;
            DemoRun& r = runs[i];
            const auto start = std::chrono::steady_clock::now();
            const fs::path log_file = out / "logs" / (r.stack.name + ".log");
            std::ofstream log(log_file);
            r.outcome = run_stack(stack_processes(r.stack, {}), log, 5.0);
            r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            const std::lock_guard<std::mutex> lock(print_mutex);
            std::cout << "[demo " << i + 1 << "/" << total << "] " << r.label << ": ";
            if (r.outcome.exit_code == 0) {
              std::cout << "done in " << r.seconds << " s\n" << std::flush;
            } else {
              std::cout << "FAILED in " << r.seconds << " s: " << r.outcome.failure << " (log: " << log_file.string()
                        << ")\n" << std::flush;
            }
          }
        };
        // The stacks' processes are forked from these threads, which outlive them (launch's
        // children stop when the thread that forked them ends).
        std::vector<std::thread> workers;
        for (int w = 1; w < o->jobs && begin + static_cast<std::size_t>(w) < end; ++w) workers.emplace_back(worker);
        worker();
        for (auto& t : workers) t.join();
      };
      // The reportable recordings of runs [0, end), in the table's order.
      std::vector<std::string> failed_runs, broken_runs;
      const auto recordings_of = [&](std::size_t end, bool note_failures) {
        std::vector<std::string> recordings;
        for (std::size_t i = 0; i < end; ++i) {
          const DemoRun& r = runs[i];
          if (r.outcome.exit_code == 0) {
            recordings.push_back(r.mcap);
            continue;
          }
          if (note_failures) {
            (r.outcome.exit_code == launch::kRunFailedExitCode ? failed_runs : broken_runs)
                .push_back(r.label + ": " + r.outcome.failure);
          }
          // A failed run is reported too (its table row marked), if its recording can be read.
          try {
            (void)report::build_series(report::load_recording(r.mcap));
            recordings.push_back(r.mcap);
          } catch (const std::exception& e) {
            if (note_failures) std::cout << "[demo] " << r.label << " not in the report: " << e.what() << '\n';
          }
        }
        return recordings;
      };

      // The first arm's cases (the paper's table) first: their table is printed (and written to
      // metrics.md) before the longer 7-DOF and MuJoCo runs start.
      run_all(0, first_arm_runs);
      if (stack::ShutdownFlag::requested()) return 130;
      if (first_arm_runs < total) {
        const std::vector<std::string> first = recordings_of(first_arm_runs, false);
        if (!first.empty()) {
          report::ReportOptions table;
          table.output_dir = out.string();
          table.plots = false;  // the final report draws every figure once
          std::ofstream log(out / "logs" / "first_table.log");
          try {
            const report::ReportResult result = report::write_report(first, table, log);
            std::cout << "[demo] first table (" << first.size() << " runs, " << t0.since() << "; " << total - first_arm_runs
                      << " runs to go, then every run's table and plots):\n"
                      << metrics::to_markdown(result.runs) << std::flush;
          } catch (const std::exception& e) {
            std::cout << "[demo] no first table: " << e.what() << '\n';
          }
        }
      }
      run_all(first_arm_runs, total);
      if (stack::ShutdownFlag::requested()) return 130;
      const std::vector<std::string> recordings = recordings_of(total, true);
      std::cout << "[demo] " << total << " runs in " << t0.since() << "; report over " << recordings.size()
                << " recordings ...\n" << std::flush;
      int report_rc = 0;
      if (!recordings.empty()) {
        std::vector<std::string> argv{self_executable(), "report", "-o", out.string()};
        argv.insert(argv.end(), recordings.begin(), recordings.end());
        launch::ProcessSpec report{"report", argv, {}, true};
        report_rc = run_stack({report}, std::cout, 60.0).exit_code;
      }
      if (!o->series) remove_series_csvs(out);
      if (!o->all_recordings) remove_recordings_except(out / "recordings", kept_recordings);
      std::cout << "[demo] " << out.string() << ": " << folder_bytes(out) / 1000000 << " MB\n";
      const std::size_t failures = failed_runs.size() + broken_runs.size();
      std::cout << "[demo] " << total - failures << "/" << total << " runs succeeded in " << t0.since() << "; results in "
                << out.string() << " (metrics.md, metrics.csv, plots, recordings/)\n";
      if (fs::exists(out / "metrics.md")) std::cout << std::ifstream(out / "metrics.md").rdbuf();
      for (const auto& f : failed_runs) std::cout << "[demo] run failed: " << f << '\n';
      for (const auto& f : broken_runs) std::cout << "[demo] FAILED: " << f << '\n';
      if (!broken_runs.empty() || report_rc != 0) return 1;
      return failed_runs.empty() ? 0 : launch::kRunFailedExitCode;
    };
  });
}

}  // namespace adaptarm::cli
