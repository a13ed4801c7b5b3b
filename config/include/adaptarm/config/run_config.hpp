#pragma once
// A whole run: robot + controller + scenario + timing. `adaptarm sim CONFIG` reads one; the
// distributed processes read the same parts from their own flags/stack.
#include <string>

#include "adaptarm/config/controller_config.hpp"
#include "adaptarm/config/robot_config.hpp"
#include "adaptarm/config/scenario_config.hpp"

namespace adaptarm::config {

struct RunConfig {
  std::string source_file;
  RobotConfig robot;
  control::ControllerConfig controller;
  std::string controller_file;
  ScenarioConfig scenario;
  double control_period = 1e-3;  ///< s; controller rate and ZOH period
  double plant_substep = 1e-4;   ///< s; RK4 step inside a control period
};

/// Loads a run file whose `robot`, `controller`, `scenario` entries are paths relative to it.
RunConfig load_run_config(const std::string& path);
/// Assembles a run from the three files directly (CLI overrides).
RunConfig make_run_config(const std::string& robot_file, const std::string& controller_file,
                          const std::string& scenario_file, double control_period = 1e-3,
                          double plant_substep = 1e-4);

}  // namespace adaptarm::config
