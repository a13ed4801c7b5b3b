#pragma once
// The seam between the arm node and an arm, in the style of ros2_control's
// hardware_interface::SystemInterface: a lifecycle (configure, activate, deactivate), read the
// state, write one period's command (torque or brakes), the limits. Nothing from config/ or
// plant/: a real arm's driver needs Eigen and this header (docs/arm-driver.md,
// arm_driver_template.hpp). What only a simulated arm has — ground truth, scheduled disturbances
// and payload changes — is the separate SimulatedArm (simulated_arm.hpp); an arm without it
// (simulation() == nullptr) has every schedule item refused before the run starts.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace adaptarm::nodes {

class SimulatedArm;

/// What the arm enforces. The node clamps every command to it before write_torque().
struct ArmLimits {
  Eigen::VectorXd effort;  ///< |τ_i| ≤ effort[i] [N·m] per joint; +inf: no limit
};

class ArmInterface {
 public:
  virtual ~ArmInterface() = default;

  /// For logs and error messages ("two_link_paper (simulated)").
  virtual std::string describe() const = 0;
  virtual int dof() const = 0;
  /// Joint names (URDF names; "joint_1".. by default), e.g. for ROS 2's joint_states.
  virtual std::vector<std::string> joint_names() const;
  virtual const ArmLimits& limits() const = 0;

  // --- lifecycle (hardware_interface's on_configure, on_activate, on_deactivate) ---------------
  // The node calls configure() once, before anything else; activate() when the run starts,
  // before the first period; deactivate() when it ends (also after a stop). Each may throw
  // (std::runtime_error naming what failed): configure/activate then refuse the start.
  /// Connect, read the first state; stay on the brakes.
  virtual void configure() {}
  /// Torque control on: the brakes are released by the first write_torque().
  virtual void activate() {}
  /// Brakes on, torque control off.
  virtual void deactivate() {}

  // --- read: the current state k ----------------------------------------------------------------
  /// Period index k of the current state (0 at start, +1 per write_torque/brake).
  virtual std::uint64_t seq() const = 0;
  /// Time of state k on the arm's clock [s] (the simulator: k·period).
  virtual double time_s() const = 0;
  virtual const Eigen::VectorXd& q() const = 0;
  virtual const Eigen::VectorXd& qd() const = 0;
  /// The torque applied over the period that ended at state k.
  virtual const Eigen::VectorXd& applied_torque() const = 0;

  // --- write: one period ------------------------------------------------------------------------
  /// Applies τ (within limits()) for one period; afterwards the state is k+1.
  virtual void write_torque(const Eigen::VectorXd& tau) = 0;
  /// One period with the brakes engaged (q held, q̇ = 0); afterwards the state is k+1.
  virtual void brake() = 0;

  /// The simulated arm's other side; nullptr for a real arm.
  virtual SimulatedArm* simulation() { return nullptr; }
  const SimulatedArm* simulation() const { return const_cast<ArmInterface*>(this)->simulation(); }
};

}  // namespace adaptarm::nodes
