#include "adaptarm/nodes/sim_arm.hpp"

#include "adaptarm/nodes/node_support.hpp"

namespace adaptarm::nodes {

SimArm::SimArm(const SimArmConfig& c)
    : robot_name_(c.robot.name),
      substep_(c.substep),
      runner_(c.robot, c.control_period, c.substep, to_eigen(c.initial_q), to_eigen(c.initial_qd)) {}

std::string SimArm::describe() const {
  return robot_name_ + " (simulated, RK4 sub-step " + std::to_string(substep_ * 1e3) + " ms)";
}

}  // namespace adaptarm::nodes
