#pragma once
// Each `adaptarm <verb>` lives in its own cmd_<verb>.cpp and registers itself here; main() only
// builds the CLI11 app from this list and runs the chosen verb.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <functional>
#include <thread>

namespace adaptarm::cli {

/// Adds the verb's subcommand to `app`; the callback it installs sets `run` to the verb's body,
/// whose return value is the process exit code.
using Register = void (*)(CLI::App& app, std::function<int()>& run);

void register_sim(CLI::App& app, std::function<int()>& run);
void register_plant(CLI::App& app, std::function<int()>& run);
void register_controller(CLI::App& app, std::function<int()>& run);
void register_supervisor(CLI::App& app, std::function<int()>& run);
void register_recorder(CLI::App& app, std::function<int()>& run);
void register_launch(CLI::App& app, std::function<int()>& run);
void register_param(CLI::App& app, std::function<int()>& run);
void register_info(CLI::App& app, std::function<int()>& run);
void register_replay(CLI::App& app, std::function<int()>& run);
void register_report(CLI::App& app, std::function<int()>& run);
void register_demo(CLI::App& app, std::function<int()>& run);
void register_bridge(CLI::App& app, std::function<int()>& run);
void register_tune(CLI::App& app, std::function<int()>& run);
void register_campaign(CLI::App& app, std::function<int()>& run);

/// -j,--jobs N of the in-process verbs (tune, campaign): parallel runs, every core by default.
inline CLI::Option* add_jobs_option(CLI::App& cmd, int& jobs) {
  jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return cmd.add_option("-j,--jobs", jobs, "Parallel runs (default: all cores)")->check(CLI::PositiveNumber)->capture_default_str();
}

/// Every verb, in --help order.
inline constexpr Register kAllVerbs[] = {register_sim, register_plant, register_controller, register_supervisor,
                                         register_recorder, register_launch, register_param, register_bridge, register_demo,
                                         register_tune, register_campaign,
                                         register_info, register_replay, register_report};

}  // namespace adaptarm::cli
