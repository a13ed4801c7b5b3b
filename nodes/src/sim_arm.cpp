#include "adaptarm/nodes/sim_arm.hpp"

#include "adaptarm/nodes/node_support.hpp"

#include <limits>

namespace adaptarm::nodes {

SimArm::SimArm(const SimArmConfig& c)
    : robot_name_(c.robot.name),
      substep_(c.substep),
      runner_(c.robot, c.control_period, c.substep, to_eigen(c.initial_q), to_eigen(c.initial_qd)) {
  // The model's effort limits; a model without them clamps nothing (PlantRunner::clamp_to_effort).
  const Eigen::VectorXd& effort = runner_.model().limits().effort;
  limits_.effort = effort.size() == runner_.dof()
                       ? effort
                       : Eigen::VectorXd::Constant(runner_.dof(), std::numeric_limits<double>::infinity());
}

std::string SimArm::describe() const {
  return robot_name_ + " (simulated, RK4 sub-step " + std::to_string(substep_ * 1e3) + " ms)";
}

}  // namespace adaptarm::nodes
