#pragma once
// Which simulator steps a robot: the robot file's `plant:` (or `--plant`) made into a
// plant::PlantSimulator. The one place a plant backend is chosen, for `sim`, the plant process,
// `launch` and `demo` alike (they all step through PlantRunner).
#include <memory>

#include "adaptarm/config/robot_config.hpp"
#include "adaptarm/plant/mujoco_simulator.hpp"
#include "adaptarm/plant/plant_simulator.hpp"

namespace adaptarm::sim {

/// rk4: plant::ArmSimulator on the robot's model and the plant's friction (config::plant_friction:
/// plant.friction, else the robot file's), RK4 at `substep`. mujoco: plant::MujocoSimulator of the
/// URDF chain (or plant.mjcf) with timestep `substep`, its damping and frictionloss the plant's
/// friction (viscous, Coulomb) unless plant: gives them.
std::unique_ptr<plant::PlantSimulator> make_plant_simulator(const config::RobotConfig& robot, double substep);

/// The MuJoCo options make_plant_simulator uses for a robot (also what the agreement tests load).
plant::MujocoPlantOptions mujoco_options(const config::RobotConfig& robot, double substep);

}  // namespace adaptarm::sim
