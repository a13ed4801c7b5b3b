// adaptarm demo: the main job. Every controller × the paper's three cases as a distributed
// lockstep DDS run (recorder, supervisor, plant, controller processes), then `adaptarm report`
// over the recordings: results/metrics.{md,csv}, plots, recordings.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "adaptarm/config/config_error.hpp"
#include "adaptarm/nodes/node_support.hpp"
#include "commands.hpp"
#include "launch_stack.hpp"

namespace adaptarm::cli {
namespace {

namespace fs = std::filesystem;

std::string config_root() {
  // The build tree does not copy config/: find it next to the sources (ADAPTARM_SOURCE_DIR), or
  // in the working directory, or installed beside the executable (docker image).
  for (const fs::path& p : {fs::path(ADAPTARM_SOURCE_DIR) / "config", fs::current_path() / "config",
                           fs::path(self_executable()).parent_path() / "../share/adaptarm/config"}) {
    if (fs::exists(p / "runs")) return fs::canonical(p).string();
  }
  throw config::ConfigError("adaptarm demo: cannot find the config/ directory (run from the repository root)");
}

}  // namespace

void register_demo(CLI::App& app, std::function<int()>& run) {
  struct Options {
    std::string output = "results";
    std::vector<std::string> controllers{"rbf_smc", "adaptive_fuzzy", "wavelet", "pd_robust", "computed_torque"};
    std::vector<std::string> scenarios{"paper_nominal", "paper_payload", "paper_disturbance"};
    std::string plant_dds = "cyclonedds", controller_dds = "cyclonedds";
    int domain_base = 100;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("demo", "The paper's scenarios × every controller as multi-process DDS runs → results/");
  cmd->add_option("-o,--output", o->output, "Results directory")->capture_default_str();
  cmd->add_option("--controllers", o->controllers, "Controller files (config/controllers/<name>.yaml)")->capture_default_str();
  cmd->add_option("--scenarios", o->scenarios, "Scenario files (config/scenarios/<name>.yaml)")->capture_default_str();
  cmd->add_option("--plant-dds", o->plant_dds, "Vendor of plant, supervisor and recorder")
      ->check(CLI::IsMember({"fastdds", "cyclonedds"}))->capture_default_str();
  cmd->add_option("--controller-dds", o->controller_dds, "Vendor of the controller")
      ->check(CLI::IsMember({"fastdds", "cyclonedds"}))->capture_default_str();
  cmd->add_option("--domain-base", o->domain_base, "First DDS domain id (one per run)")->check(CLI::Range(0, 200))
      ->capture_default_str();
  cmd->callback([o, &run] {
    run = [o]() -> int {
      nodes::ShutdownFlag::install();
      const std::string cfg = config_root();
      const fs::path out = fs::absolute(o->output);
      for (const char* d : {"recordings", "runs", "logs"}) fs::create_directories(out / d);
      const auto t0 = std::chrono::steady_clock::now();
      const std::size_t total = o->controllers.size() * o->scenarios.size();
      std::size_t index = 0;
      int failures = 0;
      std::vector<std::string> recordings;
      for (const auto& scenario : o->scenarios) {
        for (const auto& controller : o->controllers) {
          if (nodes::ShutdownFlag::requested()) return 130;
          const std::string name = scenario + "__" + controller;
          const fs::path run_file = out / "runs" / (name + ".yaml");
          std::ofstream(run_file) << "robot: " << cfg << "/robots/two_link_paper.yaml\n"
                                  << "controller: " << cfg << "/controllers/" << controller << ".yaml\n"
                                  << "scenario: " << cfg << "/scenarios/" << scenario << ".yaml\n";
          const std::string mcap = (out / "recordings" / (name + ".mcap")).string();
          config::StackConfig stack;
          stack.name = name;
          stack.defaults = {{"run", run_file.string()},
                            {"domain", std::to_string(o->domain_base + static_cast<int>(index % 100))},
                            {"mode", "lockstep"}};
          const std::map<std::string, std::string> plant_env{{"ADAPTARM_DDS", o->plant_dds}};
          stack.processes = {
              {"recorder", "record", {"--output", mcap}, plant_env, false},
              {"supervisor", "supervisor", {"--expect", "3"}, plant_env, true},
              {"plant", "plant", {"--wait-for-supervisor", "--wait-for-readers", "3", "--wait-for-truth-readers", "1"}, plant_env, false},
              {"controller", "controller", {"--wait-for-readers", "2", "--wait-for-status-readers", "2"},
               {{"ADAPTARM_DDS", o->controller_dds}}, false},
          };
          ++index;
          std::cout << "[demo " << index << "/" << total << "] " << scenario << " × " << controller << " ... " << std::flush;
          const auto start = std::chrono::steady_clock::now();
          std::ofstream log(out / "logs" / (name + ".log"));
          const int rc = run_stack(stack_processes(stack, {}), log, 5.0);
          const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          if (rc == 0) {
            std::cout << "done in " << secs << " s\n";
            recordings.push_back(mcap);
          } else {
            ++failures;
            std::cout << "FAILED (see " << (out / "logs" / (name + ".log")).string() << ")\n";
          }
        }
      }
      std::cout << "[demo] report over " << recordings.size() << " recordings ...\n" << std::flush;
      std::vector<std::string> argv{self_executable(), "report", "-o", out.string()};
      argv.insert(argv.end(), recordings.begin(), recordings.end());
      launch::ProcessSpec report{"report", argv, {}, true};
      const int report_rc = run_stack({report}, std::cout, 60.0);
      const double total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::cout << "[demo] " << index - failures << "/" << total << " runs succeeded in " << total_s << " s; results in "
                << out.string() << " (metrics.md, metrics.csv, plots, recordings/)\n";
      if (fs::exists(out / "metrics.md")) std::cout << std::ifstream(out / "metrics.md").rdbuf();
      return failures == 0 && report_rc == 0 ? 0 : 1;
    };
  });
}

}  // namespace adaptarm::cli
