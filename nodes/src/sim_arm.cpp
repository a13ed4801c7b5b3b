#include "adaptarm/nodes/sim_arm.hpp"

#include "adaptarm/nodes/node_support.hpp"

namespace adaptarm::nodes {

SimArm::SimArm(const SimArmConfig& c)
    : robot_name_(c.robot.name),
      runner_(c.robot, c.control_period, c.substep, to_eigen(c.initial_q), to_eigen(c.initial_qd)) {}

std::string SimArm::describe() const { return robot_name_ + " (simulated)"; }

}  // namespace adaptarm::nodes
