#pragma once
// The simulator behind the arm seam: sim::PlantRunner (RK4 or MuJoCo, the robot file's backend;
// the very arithmetic `adaptarm sim` runs, so a lockstep DDS run stays bit-identical to it) as an
// ArmInterface and a SimulatedArm.
#include <string>
#include <vector>

#include "adaptarm/config/robot_config.hpp"
#include "adaptarm/nodes/arm_interface.hpp"
#include "adaptarm/nodes/simulated_arm.hpp"
#include "adaptarm/sim/plant_runner.hpp"

namespace adaptarm::nodes {

struct SimArmConfig {
  config::RobotConfig robot;
  std::vector<double> initial_q, initial_qd;  ///< empty: zeros
  double control_period = 1e-3;               ///< s
  double substep = 1e-4;                      ///< RK4 step [s]
};

class SimArm final : public ArmInterface, public SimulatedArm {
 public:
  explicit SimArm(const SimArmConfig& config);

  std::string describe() const override;
  int dof() const override { return runner_.dof(); }
  std::vector<std::string> joint_names() const override { return runner_.model().joint_names(); }
  const ArmLimits& limits() const override { return limits_; }
  std::uint64_t seq() const override { return runner_.seq(); }
  double time_s() const override { return runner_.time(); }
  const Eigen::VectorXd& q() const override { return runner_.q(); }
  const Eigen::VectorXd& qd() const override { return runner_.qd(); }
  const Eigen::VectorXd& applied_torque() const override { return runner_.applied_torque(); }
  void write_torque(const Eigen::VectorXd& tau) override { runner_.step(tau); }
  void brake() override { runner_.step_held(); }
  SimulatedArm* simulation() override { return this; }

  void read_truth(plant::PlantTruth& out) const override { runner_.read_truth(out); }
  void read_payloads(std::vector<double>& out) const override { runner_.read_payloads(out); }
  void add_disturbance(const plant::DisturbanceProfile& profile) override { runner_.add_disturbance(profile); }
  void remove_disturbance(const std::string& id) override { runner_.remove_disturbance(id); }
  void add_payload_event(const config::PayloadEvent& event) override { runner_.add_payload_event(event); }

 private:
  std::string robot_name_;
  double substep_;
  sim::PlantRunner runner_;
  ArmLimits limits_;
};

}  // namespace adaptarm::nodes
