#pragma once
// The plant side of one control period, shared by `adaptarm sim` and the plant process so a
// lockstep DDS run and the in-process run execute the very same arithmetic (bit-identical).
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "adaptarm/config/robot_config.hpp"
#include "adaptarm/config/scenario_config.hpp"
#include "adaptarm/plant/plant_simulator.hpp"

namespace adaptarm::sim {

/// The robot's plant simulator (make_plant_simulator: RK4 or MuJoCo) on a fixed control period
/// with scheduled payload changes.
/// Step k integrates [t_k, t_{k+1}] with t_k = k·period under the zero-order-held torque τ_k.
class PlantRunner {
 public:
  /// The plant's own disturbances (robot file) are installed; scenario events are added with
  /// add_disturbance()/add_payload_event() (the supervisor sends them in a distributed run).
  PlantRunner(const config::RobotConfig& robot, double control_period, double substep,
              const Eigen::VectorXd& q0, const Eigen::VectorXd& qd0);

  /// A torque profile on its own [start, end) window (replaces one with the same id).
  void add_disturbance(const plant::DisturbanceProfile& profile);
  bool remove_disturbance(const std::string& id);
  /// Sets link's extra mass at the first step boundary t_k ≥ at (immediately if that is now).
  void add_payload_event(const config::PayloadEvent& event);
  /// All scheduled events of a scenario at once (what `sim` does; the supervisor sends the same).
  void add_scenario(const config::ScenarioConfig& scenario);

  /// Integrates one period with `tau`, then applies the payload events due at the new t_{k+1}
  /// (so state k+1 already carries them). No allocation unless a payload event fires.
  void step(const Eigen::VectorXd& tau);

  /// One period with the brakes engaged (the "hold" safe mode): q stays, q̇ = 0, time advances.
  void step_held();
  /// τ clamped to the model's effort limits (what the plant applies of a command).
  void clamp_to_effort(Eigen::VectorXd& tau) const;

  std::uint64_t seq() const { return seq_; }  ///< k of the current state
  double time() const;                        ///< t_k = k·period [s]
  double period() const { return period_; }
  const Eigen::VectorXd& q() const { return sim_->q(); }
  const Eigen::VectorXd& qd() const { return sim_->qd(); }
  const Eigen::VectorXd& applied_torque() const { return applied_tau_; }  ///< τ of the last step
  plant::PlantTruth truth() const { return sim_->truth(); }
  void read_truth(plant::PlantTruth& out) const { sim_->read_truth(out); }
  std::vector<double> payloads() const;
  /// Payload mass per link [kg] into `out` (its capacity reused).
  void read_payloads(std::vector<double>& out) const;
  int dof() const { return sim_->model().dof(); }
  const plant::ArmModel& model() const { return sim_->model(); }

 private:
  void apply_due_payloads();

  std::unique_ptr<plant::PlantSimulator> sim_;
  double period_;
  std::uint64_t seq_ = 0;
  Eigen::VectorXd applied_tau_;
  Eigen::VectorXd held_q_;
  std::vector<config::PayloadEvent> pending_payloads_;  // sorted by time
};

}  // namespace adaptarm::sim
