#pragma once
// The controller side of one control period, shared by `adaptarm sim` and the controller process:
// reference at t_k = k·period, one Controller::step, the command. Same arithmetic in both, so a
// lockstep DDS run reproduces the in-process run bit for bit.
#include <Eigen/Core>
#include <cstdint>
#include <memory>

#include "adaptarm/config/robot_config.hpp"
#include "adaptarm/config/run_config.hpp"
#include "adaptarm/config/scenario_config.hpp"
#include "adaptarm/controller/controller.hpp"

namespace adaptarm::sim {

class ControllerRunner {
 public:
  /// The controller gets the *nominal* model of `robot` (computed torque, Lyapunov diagnostic):
  /// it never sees the plant's payload changes or disturbances.
  ControllerRunner(const config::RobotConfig& robot, const controller::ControllerConfig& controller,
                   const config::TrajectoryConfig& trajectory, double control_period);

  /// Torque for the state of step `seq` (time seq·period). On a bad state (NaN, wrong size) the
  /// status says why and `tau` is left untouched: the caller must not send anything.
  controller::StepStatus step(std::uint64_t seq, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                           Eigen::VectorXd& tau);

  controller::Controller& controller() { return *controller_; }
  const controller::Controller& controller() const { return *controller_; }
  const controller::Reference& reference() const { return reference_; }  ///< of the last step
  double period() const { return period_; }
  int dof() const { return controller_->dof(); }

 private:
  std::shared_ptr<const plant::ArmModel> model_;
  plant::FrictionModel friction_;
  std::unique_ptr<controller::Trajectory> trajectory_;
  std::unique_ptr<controller::Controller> controller_;
  controller::Reference reference_;
  double period_;
};

}  // namespace adaptarm::sim
