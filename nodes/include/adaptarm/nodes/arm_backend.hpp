#pragma once
// The seam between the arm node and an arm: the simulator (SimArm) is one implementation, a real
// arm's driver is another (docs/arm-driver.md, arm_driver_template.hpp). Like ros2_control's
// hardware_interface, cut down to what one control period needs: read the state, apply a torque
// or brake for one period, and tell the time of the state.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "adaptarm/config/scenario_config.hpp"
#include "adaptarm/plant/disturbance.hpp"
#include "adaptarm/plant/simulator.hpp"

namespace adaptarm::nodes {

class ArmBackend {
 public:
  virtual ~ArmBackend() = default;

  /// For logs and error messages ("two_link_paper (simulated)").
  virtual std::string describe() const = 0;
  virtual int dof() const = 0;
  /// Joint names (URDF names; "joint_1".. by default), e.g. for ROS 2's joint_states.
  virtual std::vector<std::string> joint_names() const;

  // --- the current state k --------------------------------------------------------------------
  /// Period index k of the current state (0 at start, +1 per apply_torque/brake).
  virtual std::uint64_t seq() const = 0;
  /// Time of state k on the arm's clock [s] (the simulator: k·period).
  virtual double time_s() const = 0;
  virtual const Eigen::VectorXd& q() const = 0;
  virtual const Eigen::VectorXd& qd() const = 0;
  /// The torque applied over the period that ended at state k.
  virtual const Eigen::VectorXd& applied_torque() const = 0;

  // --- one period ------------------------------------------------------------------------------
  /// τ clamped to the arm's effort limits, in place (what apply_torque may be given).
  virtual void clamp_to_effort(Eigen::VectorXd& tau) const = 0;
  /// Applies τ (within the effort limits) for one period; afterwards the state is k+1.
  virtual void apply_torque(const Eigen::VectorXd& tau) = 0;
  /// One period with the brakes engaged (q held, q̇ = 0); afterwards the state is k+1.
  virtual void brake() = 0;

  // --- simulation only: a real arm keeps these defaults -----------------------------------------
  /// Ground truth of state k (plant_truth); false: the arm has none and no plant_truth is sent.
  virtual bool has_truth() const { return false; }
  virtual plant::PlantTruth truth() const;
  virtual std::vector<double> payloads() const { return {}; }
  /// Scheduled torque profiles and payload changes: only a simulated arm can apply them; the
  /// defaults throw std::invalid_argument (the node refuses the schedule item with that reason).
  virtual void add_disturbance(const plant::DisturbanceProfile& profile);
  virtual void remove_disturbance(const std::string& id);
  virtual void add_payload_event(const config::PayloadEvent& event);
};

}  // namespace adaptarm::nodes
