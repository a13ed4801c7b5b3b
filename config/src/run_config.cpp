#include "adaptarm/config/run_config.hpp"

#include "adaptarm/config/config_error.hpp"
#include "yaml_reader.hpp"

namespace adaptarm::config {

RunConfig make_run_config(const std::string& robot_file, const std::string& controller_file,
                          const std::string& scenario_file, double control_period, double plant_substep) {
  RunConfig run;
  run.robot = load_robot_config(robot_file);
  run.controller_file = controller_file;
  run.controller = load_controller_config(controller_file, run.robot.dof);
  run.scenario = bind_scenario(load_scenario_config(scenario_file), run.robot.dof);
  run.control_period = control_period;
  run.plant_substep = plant_substep;
  return run;
}

RunConfig load_run_config(const std::string& path) {
  using detail::Bound;
  detail::MapReader r(detail::load_yaml_file(path), path, "");
  const std::string robot = r.resolve_path(r.string("robot"));
  const std::string controller = r.resolve_path(r.string("controller"));
  const std::string scenario = r.resolve_path(r.string("scenario"));
  const double period = r.number_or("control_period", 1e-3, Bound::Positive);
  const double substep = r.number_or("plant_substep", 1e-4, Bound::Positive);
  if (substep > period) r.fail_value("plant_substep", "expected plant_substep <= control_period", std::to_string(substep));
  r.finish();
  RunConfig run = make_run_config(robot, controller, scenario, period, substep);
  run.source_file = path;
  return run;
}

}  // namespace adaptarm::config
