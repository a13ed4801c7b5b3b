#pragma once
/// @file
/// Fixed-step simulation of paper eq 3,
/// @f[ M(q)\ddot q + C(q,\dot q)\dot q + G(q) + F(\dot q) = \tau - T_d(t), @f]
/// with classical RK4 sub-steps and a zero-order hold on τ over each control period.

#include "adaptarm/plant/arm_model.hpp"
#include "adaptarm/plant/disturbance.hpp"
#include "adaptarm/plant/friction.hpp"
#include "adaptarm/plant/plant_simulator.hpp"

#include <memory>

namespace adaptarm::plant {

struct SimulatorOptions {
  double substep = 1e-4;  ///< RK4 step [s], > 0
};

/// The largest h·ω a derived RK4 sub-step allows for the arm's fastest mode ω: RK4's error on a
/// mode e^{−ωt} is ≈ (hω)⁵/120 per step, ≈ (hω)⁴/120 = 1.3e-5 of it over its decay at 0.2, and
/// the stability limit is hω ≈ 2.8 (docs/plant.md, "Sub-step").
inline constexpr double kSubstepRate = 0.2;

/// The RK4 sub-step for a control `period` [s] and the arm's fastest mode `fastest_rate` [1/s]:
/// period / k for the least whole k ≥ 1 with (period / k)·fastest_rate ≤ kSubstepRate. Throws
/// std::invalid_argument on a non-positive period or a negative or non-finite rate.
double substep_for_rate(double fastest_rate, double period);

/// Not thread-safe (one simulator per thread). It shares the immutable model; its own ArmData
/// holds the payloads and the model's scratch space.
class ArmSimulator final : public PlantSimulator {
 public:
  /// Throws std::invalid_argument if `model` is null, friction has joints but not dof() of
  /// them, or options.substep is not positive and finite. State starts at q = q̇ = 0, t = 0,
  /// without payload.
  ArmSimulator(std::shared_ptr<const ArmModel> model, FrictionModel friction,
               SimulatorOptions options = {});

  /// Sets the state. Throws std::invalid_argument on a wrong size or non-finite value.
  void reset(const Eigen::VectorXd& q0, const Eigen::VectorXd& qd0, double t0 = 0) override;

  /// Advances by `period` [s] holding `tau` (size dof) constant. If period is a whole multiple
  /// of the substep (within 1e-9 relative) it is split into equal sub-steps; otherwise into
  /// full sub-steps followed by one shortened last sub-step. No allocation, no exceptions:
  /// preconditions (tau size dof, period > 0) are checked by assert only.
  void step(const Eigen::VectorXd& tau, double period) override;

  const Eigen::VectorXd& q() const override { return q_; }
  const Eigen::VectorXd& qd() const override { return qd_; }
  /// q̈ at the current state under the last held τ (zero τ after reset()).
  const Eigen::VectorXd& qdd() const { return qdd_; }
  double time() const override { return t_; }

  DisturbanceSet& disturbances() override { return disturbances_; }
  const DisturbanceSet& disturbances() const { return disturbances_; }
  const FrictionModel& friction() const { return friction_; }
  /// ArmModel::set_payload on the simulator's data; the state (q, q̇) is kept, q̈ is recomputed.
  void set_payload(int link, double mass_kg) override;
  /// The payload currently on `link` [kg] (ArmData::payload).
  double payload(int link) const override { return data_.payload(link); }

  const ArmModel& model() const override { return *model_; }
  const SimulatorOptions& options() const { return options_; }

  /// Kinetic + potential energy at the current state [J].
  double energy() const override;
  /// Norms of M, C, G, energy, T_d(time()) and F(q̇) at the current state.
  void read_truth(PlantTruth& truth) const override;

 private:
  /// q̈ = M⁻¹(τ − T_d(t) − C q̇ − G − F) into `qdd`, using the workspaces:
  /// evaluate_terms() then solve_acceleration().
  void acceleration(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                    const Eigen::VectorXd& tau, Eigen::VectorXd& qdd);
  /// M (factored when n > 2), C q̇, G, F and T_d at (t, q, q̇) into the workspaces.
  void evaluate_terms(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd);
  void factor_mass();
  /// q̈ for `tau` from the terms of the last evaluate_terms().
  void solve_acceleration(const Eigen::VectorXd& tau, Eigen::VectorXd& qdd);
  void rk4_substep(double h, const Eigen::VectorXd& tau);

  std::shared_ptr<const ArmModel> model_;
  // mutable: the const diagnostics (energy, truth) use its scratch space too; the payloads in
  // it change only through set_payload().
  mutable ArmData data_;
  FrictionModel friction_;
  SimulatorOptions options_;
  DisturbanceSet disturbances_;

  double t_ = 0;
  Eigen::VectorXd q_, qd_, qdd_, tau_held_;

  // Workspaces sized at construction (step() never allocates).
  Eigen::MatrixXd mass_;  // M, or its Cholesky factor in the lower triangle when n > 2
  Eigen::VectorXd inverse_pivot_;  // 1 / L_ii
  bool terms_at_state_ = false;    // the workspaces hold the terms at (t_, q_, q̇_)
  Eigen::VectorXd rhs_, cqd_, gravity_, friction_torque_, disturbance_;
  Eigen::VectorXd k1q_, k1v_, k2q_, k2v_, k3q_, k3v_, k4q_, k4v_, q_stage_, qd_stage_;
  mutable Eigen::MatrixXd scratch_matrix_;  // for energy() and truth()
  mutable Eigen::VectorXd scratch_vector_;
};

}  // namespace adaptarm::plant
