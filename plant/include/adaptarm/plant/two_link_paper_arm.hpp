#pragma once
/// @file
/// The two-link arm of the paper §5.1: point masses m1, m2 at the link tips, links of length
/// l1, l2 in a vertical plane, q1 measured from the horizontal, q2 relative to link 1.
/// With c_i = cos q_i, s_2 = sin q_2, c_12 = cos(q1 + q2), h = m2 l1 l2 s2:
/// @f[ M = \begin{bmatrix} (m_1+m_2)l_1^2 + m_2 l_2^2 + 2 m_2 l_1 l_2 c_2 & m_2 l_2^2 + m_2 l_1 l_2 c_2
///                        \\ m_2 l_2^2 + m_2 l_1 l_2 c_2 & m_2 l_2^2 \end{bmatrix},\quad
///     C = \begin{bmatrix} -h\dot q_2 & -h(\dot q_1+\dot q_2) \\ h\dot q_1 & 0\end{bmatrix} @f]
/// @f[ G = \begin{bmatrix} (m_1+m_2) g l_1 c_1 + m_2 g l_2 c_{12} \\ m_2 g l_2 c_{12}\end{bmatrix} @f]
/// The paper prints c_2 in the first term of G1; the Lagrangian gives c_1 (see docs/plant.md).

#include "adaptarm/plant/arm_model.hpp"

namespace adaptarm::plant {

struct TwoLinkParams {
  double m1 = 3;    ///< tip mass of link 1 [kg], > 0
  double m2 = 2;    ///< tip mass of link 2 [kg], > 0
  double l1 = 0.8;  ///< length of link 1 [m], > 0
  double l2 = 1.0;  ///< length of link 2 [m], > 0
  double g = 10;    ///< gravitational acceleration [m/s²], ≥ 0 (0: horizontal plane)
  /// true: G1 uses cos(q2) as printed in the paper (not a gradient of the potential energy;
  /// energy is then not conserved). false (default): the physically correct cos(q1).
  bool paper_typo_g1 = false;
};

/// The paper's arm. A payload on link i (ArmModel::set_payload) adds to the tip mass m_{i+1}.
class TwoLinkPaperArm final : public ArmModel {
 public:
  /// Throws std::invalid_argument naming the field and value if a parameter is out of range.
  explicit TwoLinkPaperArm(const TwoLinkParams& params);

  int dof() const override { return 2; }
  void mass_matrix(ArmData& data, const Eigen::VectorXd& q, Eigen::MatrixXd& M) const override;
  void coriolis_matrix(ArmData& data, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                       Eigen::MatrixXd& C) const override;
  void coriolis_vector(ArmData& data, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                       Eigen::VectorXd& cqd) const override;
  void gravity(ArmData& data, const Eigen::VectorXd& q, Eigen::VectorXd& G) const override;
  void dynamics_terms(ArmData& data, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                      Eigen::MatrixXd& M, Eigen::VectorXd& cqd, Eigen::VectorXd& G) const override;
  /// m1 g l1 s1 + m2 g (l1 s1 + l2 s12) with the payloads included; always the physical one.
  double potential_energy(ArmData& data, const Eigen::VectorXd& q) const override;
  const JointLimits& limits() const override { return limits_; }

  /// The parameters (payloads are in ArmData).
  const TwoLinkParams& params() const { return params_; }

 private:
  /// The tip masses with `data`'s payloads: m1 + payload 0, m2 + payload 1 [kg].
  struct TipMasses {
    double m1, m2;
  };
  TipMasses tip_masses(const ArmData& data) const {
    const Eigen::VectorXd& payload = payloads(data);
    return {params_.m1 + payload[0], params_.m2 + payload[1]};
  }
  void mass_from(const TipMasses& m, double c2, Eigen::MatrixXd& M) const;
  void gravity_from(const TipMasses& m, double s1, double c1, double s2, double c2, Eigen::VectorXd& G) const;

  TwoLinkParams params_;
  JointLimits limits_;
};

}  // namespace adaptarm::plant
