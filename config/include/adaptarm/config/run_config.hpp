#pragma once
// A whole run: robot + controller + scenario + timing. `adaptarm sim CONFIG` reads one; the
// distributed processes read the same parts from their own flags/stack.
#include <string>
#include <vector>

#include "adaptarm/config/arm_parameters.hpp"
#include "adaptarm/config/controller_config.hpp"
#include "adaptarm/config/plant_substep.hpp"
#include "adaptarm/config/robot_config.hpp"
#include "adaptarm/config/scenario_config.hpp"

namespace adaptarm::config {

struct RunConfig {
  std::string source_file;
  /// The files the run was read from: the run file, then the file it `extends:`, and so on
  /// (what a recording attaches so it re-runs from itself alone). Empty: no run file.
  std::vector<std::string> run_chain;
  /// The files of the chain whose `controller_overrides` were applied, base first.
  std::vector<std::string> controller_overrides_from;
  RobotConfig robot;
  controller::ControllerConfig controller;
  std::string controller_file;
  ScenarioConfig scenario;
  double control_period = 1e-3;  ///< s; controller rate and ZOH period
  double plant_substep = 1e-4;   ///< s; RK4 step inside a control period
  /// Where plant_substep comes from: the run file's `plant_substep`, else derived from the arm.
  PlantSubstep plant_substep_origin;
  /// The plant process's safe mode and deadline grace: the run file's top-level keys of the arm
  /// node's table (damping, safe_mode, deadline_grace), else its defaults.
  ArmParameters plant;
};

/// Files that replace a run file's own (empty = keep the run's), e.g. `sim --controller`.
struct RunFiles {
  std::string robot, controller, scenario;
  /// The controller file's own keys win over the run's controller_overrides (what `tune` needs:
  /// a grid point's gains must not be overridden by the case's).
  bool controller_over_overrides = false;
};

/// Loads a run file whose `robot`, `controller`, `scenario` entries are paths relative to it.
/// A run may `extends: other_run.yaml` (its keys replace the other's) and carry
/// `controller_overrides:` — a `frame:` and per-type sections (`rbf_smc:`, `wavelet:`, …) applied
/// on top of whichever controller file the run uses (the section of its type only; the others
/// are checked and ignored), so e.g. the paper's gains stay with the paper runs. The controller
/// is then resolved for the robot (controller_for_robot). `plant_friction:` (a robot file's
/// `friction:` format: one mapping for every joint or a list of one per joint) is the friction the
/// plant steps with (robot.plant.friction, a model error like a payload): the controllers keep the
/// robot file's friction as their nominal. Without `plant_substep` the RK4 sub-step
/// is derived from the arm and the resolved controller (derive_plant_substep). `replace` swaps
/// the run's files; the overrides still apply.
RunConfig load_run_config(const std::string& path, const RunFiles& replace = {});
/// load_run_config() of a chain given file by file (a recording's copies): `chain[0]` is the run
/// file and `chain[k + 1]` stands for the file `chain[k]` extends, whatever its `extends:` value
/// says. Throws ConfigError when a file extends one the chain does not hold, or the chain holds
/// a file nothing extends.
RunConfig load_run_chain(const std::vector<std::string>& chain, const RunFiles& replace = {});
/// The `extends:` value of a run file as written ("" when it extends nothing).
std::string run_extends(const std::string& path);
/// Assembles a run from the three files directly (no run file, so no overrides).
RunConfig make_run_config(const std::string& robot_file, const std::string& controller_file,
                          const std::string& scenario_file, double control_period = 1e-3,
                          double plant_substep = 1e-4);

/// The controller configuration made concrete for `robot` at `control_period`: the robot's effort
/// limits (if the controller gives none), gains the file leaves out derived from the robot's
/// nominal model, explicit ones checked (controller::resolve_for_arm; throws std::invalid_argument).
controller::ControllerConfig controller_for_robot(const controller::ControllerConfig& controller,
                                               const RobotConfig& robot, double control_period);

}  // namespace adaptarm::config
