#include "adaptarm/sim/plant_backend.hpp"

#include "adaptarm/config/config_error.hpp"
#include "adaptarm/plant/simulator.hpp"

namespace adaptarm::sim {

plant::MujocoPlantOptions mujoco_options(const config::RobotConfig& robot, double substep) {
  const config::PlantConfig& p = robot.plant;
  plant::MujocoPlantOptions options;
  options.substep = substep;
  options.integrator = p.integrator == "rk4"        ? plant::MujocoIntegrator::RK4
                       : p.integrator == "implicit" ? plant::MujocoIntegrator::Implicit
                                                    : plant::MujocoIntegrator::Euler;
  options.damping = p.damping;
  options.frictionloss = p.frictionloss;
  options.armature = p.armature;
  if (!p.mjcf_file.empty()) {
    options.mjcf_file = p.mjcf_file;
    options.tip = p.tip.empty() ? robot.tip_link : p.tip;
    return options;
  }
  const plant::UrdfArm arm = config::load_urdf_arm(robot);
  options.urdf_text = arm.chain_urdf;
  options.payload_sites = arm.payload_sites;
  options.gravity = Eigen::Vector3d(robot.gravity[0], robot.gravity[1], robot.gravity[2]);
  // The same arm on both plants: the plant's friction (the robot's, or its own plant.friction)
  // becomes MuJoCo's damping (viscous) and frictionloss (Coulomb) unless plant: sets them.
  if (options.damping.empty()) {
    for (const plant::JointFriction& f : config::plant_friction(robot)) options.damping.push_back(f.viscous);
  }
  if (options.frictionloss.empty()) {
    for (const plant::JointFriction& f : config::plant_friction(robot)) options.frictionloss.push_back(f.coulomb);
  }
  return options;
}

std::unique_ptr<plant::PlantSimulator> make_plant_simulator(const config::RobotConfig& robot, double substep) {
  std::shared_ptr<const plant::ArmModel> model = config::make_arm_model(robot);
  if (robot.plant.backend != "mujoco") {
    return std::make_unique<plant::ArmSimulator>(std::move(model), plant::FrictionModel(config::plant_friction(robot)),
                                                 plant::SimulatorOptions{substep});
  }
  try {
    return std::make_unique<plant::MujocoSimulator>(std::move(model), mujoco_options(robot, substep));
  } catch (const std::exception& e) {
    throw config::ConfigError(robot.source_file + ": plant backend mujoco: " + e.what());
  }
}

}  // namespace adaptarm::sim
