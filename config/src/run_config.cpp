#include "adaptarm/config/run_config.hpp"

#include <optional>
#include <stdexcept>

#include "adaptarm/config/config_error.hpp"
#include "controller_reader.hpp"
#include "friction_reader.hpp"

namespace adaptarm::config {
namespace {

using detail::Bound;

// What a run file (and the files it extends) says, before anything is loaded.
struct RunSource {
  std::string robot, controller, scenario;
  double period = RunConfig{}.control_period;
  std::optional<double> substep;  // none: derived from the arm (derive_plant_substep)
  ArmParameters plant;
  std::vector<std::pair<YAML::Node, std::string>> overrides;  // (controller_overrides, its file), base first
  // (the run file's mapping, its path) of the last file of the chain with plant_friction: read once the arm's dof is known
  std::optional<std::pair<YAML::Node, std::string>> plant_friction;
  std::vector<std::string> chain;  // the run file, then the file each one extends, in turn
};

constexpr int kMaxExtendsDepth = 8;

/// Reads `path` and, first, the file it extends: `given[depth + 1]` when the chain is given (the
/// files a recording carries; the `extends:` value then only has to be there), else the path the
/// value names.
void read_run_file(const std::string& path, RunSource& source, int depth, const std::vector<std::string>& given) {
  const YAML::Node document = detail::load_yaml_file(path);
  detail::MapReader r(document, path, "");
  source.chain.push_back(path);
  if (r.has("extends")) {
    if (depth >= kMaxExtendsDepth) r.fail("extends", "more than " + std::to_string(kMaxExtendsDepth) + " levels (a cycle?)");
    const std::string extends = r.string("extends");
    if (given.empty()) {
      read_run_file(r.resolve_path(extends), source, depth + 1, given);
    } else if (static_cast<std::size_t>(depth) + 1 < given.size()) {
      read_run_file(given[depth + 1], source, depth + 1, given);
    } else {
      r.fail_value("extends", "names a file the given chain does not hold", extends);
    }
  } else if (!given.empty() && static_cast<std::size_t>(depth) + 1 < given.size()) {
    throw ConfigError(path + ": has no 'extends' but the chain given continues with " + given[depth + 1]);
  }
  if (r.has("robot")) source.robot = r.resolve_path(r.string("robot"));
  if (r.has("controller")) source.controller = r.resolve_path(r.string("controller"));
  if (r.has("scenario")) source.scenario = r.resolve_path(r.string("scenario"));
  for (const char* key : {"robot", "controller", "scenario"}) {
    const std::string& value = key[0] == 'r' ? source.robot : key[0] == 'c' ? source.controller : source.scenario;
    if (value.empty()) r.fail(key, "is required but missing");
  }
  source.period = r.number_or("control_period", source.period, Bound::Positive);
  if (r.has("plant_substep")) source.substep = r.number("plant_substep", Bound::Positive);
  if (source.substep && *source.substep > source.period)
    r.fail_value("plant_substep", "expected plant_substep <= control_period", std::to_string(*source.substep));
  visit_arm_parameters([&](const common::ParameterSpec& spec, auto member) {
    detail::read_parameter(r, spec, source.plant.*member, 1);
  });
  if (r.has("controller_overrides")) {
    r.map("controller_overrides");  // must be a mapping; read once the controller type is known
    source.overrides.emplace_back(r.raw("controller_overrides"), path);
  }
  if (r.has("plant_friction")) {
    const YAML::Node friction = r.raw("plant_friction");
    if (!friction.IsMap() && !friction.IsSequence())
      r.fail_value("plant_friction", "expected a mapping (every joint) or a list (one per joint), as a robot file's friction",
                   friction.IsScalar() ? friction.Scalar() : "?");
    source.plant_friction.emplace(document, path);
  }
  r.finish();
}

RunConfig assemble(const std::string& robot_file, const std::string& controller_file,
                   const std::string& scenario_file, double control_period, std::optional<double> plant_substep,
                   const std::vector<std::pair<YAML::Node, std::string>>& overrides,
                   const std::optional<std::pair<YAML::Node, std::string>>& plant_friction = std::nullopt,
                   bool controller_over_overrides = false) {
  RunConfig run;
  run.robot = load_robot_config(robot_file);
  if (plant_friction) {  // the plant's own friction; the controllers below keep the robot file's as their nominal
    detail::MapReader r(plant_friction->first, plant_friction->second, "");
    std::vector<plant::JointFriction> friction =
        detail::read_joint_frictions(r, "plant_friction", static_cast<std::size_t>(run.robot.dof));
    try {
      set_plant_friction(run.robot, std::move(friction));
    } catch (const ConfigError& e) {
      throw ConfigError(plant_friction->second + ": key 'plant_friction' on robot " + robot_file + ": " + e.what());
    }
  }
  run.controller_file = controller_file;
  run.controller = load_controller_config(controller_file, run.robot.dof);
  for (const auto& [node, file] : overrides) {
    detail::MapReader r(node, file, "controller_overrides");
    detail::read_controller_sections(r, run.controller, run.robot.dof, true);
    r.finish();
  }
  if (controller_over_overrides && !overrides.empty()) {  // the file's own keys once more, on top
    detail::MapReader r(detail::load_yaml_file(controller_file), controller_file, "");
    detail::read_controller_sections(r, run.controller, run.robot.dof, false);
    for (const char* key : {"type", "name", "description"}) r.allow(key);
    r.finish();
  }
  try {
    run.controller = controller_for_robot(run.controller, run.robot, control_period);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(controller_file + (overrides.empty() ? "" : " (with the run's controller_overrides)") +
                      " on robot " + robot_file + ": " + e.what());
  }
  run.scenario = bind_scenario(load_scenario_config(scenario_file), run.robot.dof);
  run.control_period = control_period;
  run.plant_substep_origin = plant_substep ? explicit_plant_substep(*plant_substep, control_period)
                                           : derive_plant_substep(run.robot, &run.controller, control_period);
  run.plant_substep = run.plant_substep_origin.substep;
  return run;
}

RunConfig load_chain(const std::string& path, const RunFiles& replace, const std::vector<std::string>& given) {
  RunSource source;
  read_run_file(path, source, 0, given);
  RunConfig run = assemble(replace.robot.empty() ? source.robot : replace.robot,
                           replace.controller.empty() ? source.controller : replace.controller,
                           replace.scenario.empty() ? source.scenario : replace.scenario, source.period,
                           source.substep, source.overrides, source.plant_friction, replace.controller_over_overrides);
  run.plant = source.plant;
  run.source_file = path;
  run.run_chain = source.chain;
  for (const auto& [node, file] : source.overrides) run.controller_overrides_from.push_back(file);
  return run;
}

}  // namespace

controller::ControllerConfig controller_for_robot(const controller::ControllerConfig& controller,
                                               const RobotConfig& robot, double control_period) {
  controller::ControllerConfig cfg = controller;
  // The robot's effort limits clamp the command unless the controller file sets its own.
  if (cfg.frame.effort_limit.empty() && !robot.effort_limit.empty()) cfg.frame.effort_limit = robot.effort_limit;
  const auto model = make_arm_model(robot);
  const plant::FrictionModel friction = make_friction(robot);
  return controller::resolve_for_arm(std::move(cfg), *model, &friction, control_period);
}

RunConfig make_run_config(const std::string& robot_file, const std::string& controller_file,
                          const std::string& scenario_file, double control_period, double plant_substep) {
  return assemble(robot_file, controller_file, scenario_file, control_period, plant_substep, {});
}

RunConfig load_run_config(const std::string& path, const RunFiles& replace) { return load_chain(path, replace, {}); }

RunConfig load_run_chain(const std::vector<std::string>& chain, const RunFiles& replace) {
  if (chain.empty()) throw ConfigError("load_run_chain: no run file given");
  return load_chain(chain.front(), replace, chain);
}

std::string run_extends(const std::string& path) {
  detail::MapReader r(detail::load_yaml_file(path), path, "");
  return r.has("extends") ? r.string("extends") : std::string();
}

}  // namespace adaptarm::config
