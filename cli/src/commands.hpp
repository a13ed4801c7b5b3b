#pragma once
// Each `adaptarm <verb>` lives in its own cmd_<verb>.cpp and registers itself here; main() only
// builds the CLI11 app from this list and runs the chosen verb.
#include <CLI/CLI.hpp>
#include <functional>

namespace adaptarm::cli {

/// Adds the verb's subcommand to `app`; the callback it installs sets `run` to the verb's body,
/// whose return value is the process exit code.
using Register = void (*)(CLI::App& app, std::function<int()>& run);

void register_sim(CLI::App& app, std::function<int()>& run);

}  // namespace adaptarm::cli
