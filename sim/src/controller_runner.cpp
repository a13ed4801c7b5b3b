#include "adaptarm/sim/controller_runner.hpp"

#include <stdexcept>

namespace adaptarm::sim {

ControllerRunner::ControllerRunner(const config::RobotConfig& robot, const controller::ControllerConfig& controller,
                                   const config::TrajectoryConfig& trajectory, double control_period)
    : model_(config::make_arm_model(robot)),
      friction_(config::make_friction(robot)),
      trajectory_(config::make_trajectory(trajectory, model_->dof())),
      reference_(model_->dof()),
      period_(control_period) {
  if (!(control_period > 0)) {
    throw std::invalid_argument("ControllerRunner: control_period must be > 0, got " + std::to_string(control_period));
  }
  // Gains derived for this robot and period where the file gives none (a no-op for a run file's
  // controller, already resolved at load).
  const controller::ControllerConfig cfg = config::controller_for_robot(controller, robot, control_period);
  controller_ = controller::make_controller(cfg, model_->dof(), model_, &friction_);
  controller_->set_lyapunov_model(model_);
}

controller::StepStatus ControllerRunner::step(std::uint64_t seq, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                           Eigen::VectorXd& tau) {
  const double t = static_cast<double>(seq) * period_;
  trajectory_->evaluate(t, reference_);
  return controller_->step(t, q, qd, reference_, period_, tau);
}

}  // namespace adaptarm::sim
