#pragma once
/// @file
/// Joint friction F(q̇), per joint i (sgn(0) = 0, so a joint at rest feels no friction):
/// @f[ F_i = \big(f_{c,i} + f_{s,i}\, e^{-(\dot q_i / v_{s,i})^2}\big)\operatorname{sgn}(\dot q_i)
///          + f_{v,i}\,\dot q_i @f]
/// The paper's arm uses f_c = 0.5 N·m on both joints.

#include <Eigen/Core>
#include <vector>

namespace adaptarm::plant {

struct JointFriction {
  double coulomb = 0;              ///< f_c, Coulomb torque [N·m], ≥ 0
  double viscous = 0;              ///< f_v, viscous coefficient [N·m·s/rad], ≥ 0
  double stribeck = 0;             ///< f_s, extra static torque near zero speed [N·m], ≥ 0; 0 = off
  double stribeck_velocity = 0.1;  ///< v_s, speed where the Stribeck term decays by 1/e [rad/s], > 0
};

class FrictionModel {
 public:
  /// No friction on any joint (evaluate() gives zeros of the size of q̇).
  FrictionModel() = default;
  /// One entry per joint. Throws std::invalid_argument naming joint and field on a negative or
  /// non-finite coefficient or a non-positive stribeck_velocity.
  explicit FrictionModel(std::vector<JointFriction> joints);

  /// The same friction on each of `dof` joints.
  static FrictionModel uniform(int dof, const JointFriction& joint);

  /// F(q̇), resized to q̇'s size. Precondition: joints() is empty or has q̇'s size.
  void evaluate(const Eigen::VectorXd& qd, Eigen::VectorXd& F) const;

  /// Per-joint coefficients; empty means frictionless.
  const std::vector<JointFriction>& joints() const { return joints_; }

 private:
  std::vector<JointFriction> joints_;
};

}  // namespace adaptarm::plant
