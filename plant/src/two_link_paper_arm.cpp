#include "adaptarm/plant/two_link_paper_arm.hpp"

#include "adaptarm/detail/validation.hpp"

#include <cmath>

namespace adaptarm::plant {

TwoLinkPaperArm::TwoLinkPaperArm(const TwoLinkParams& params)
    : params_(params), limits_(JointLimits::unbounded(2)) {
  detail::require_positive("TwoLinkParams.m1", params.m1);
  detail::require_positive("TwoLinkParams.m2", params.m2);
  detail::require_positive("TwoLinkParams.l1", params.l1);
  detail::require_positive("TwoLinkParams.l2", params.l2);
  detail::require_non_negative("TwoLinkParams.g", params.g);
}

void TwoLinkPaperArm::mass_matrix(ArmData& data, const Eigen::VectorXd& q, Eigen::MatrixXd& M) const {
  mass_from(tip_masses(data), std::cos(q[1]), M);
}

void TwoLinkPaperArm::mass_from(const TipMasses& m, double c2, Eigen::MatrixXd& M) const {
  const double m1 = m.m1, m2 = m.m2, l1 = params_.l1, l2 = params_.l2;
  const double m12 = m2 * l2 * l2 + m2 * l1 * l2 * c2;
  M.resize(2, 2);
  M(0, 0) = (m1 + m2) * l1 * l1 + m2 * l2 * l2 + 2 * m2 * l1 * l2 * c2;
  M(0, 1) = m12;
  M(1, 0) = m12;
  M(1, 1) = m2 * l2 * l2;
}

void TwoLinkPaperArm::coriolis_matrix(ArmData& data, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                      Eigen::MatrixXd& C) const {
  const double h = tip_masses(data).m2 * params_.l1 * params_.l2 * std::sin(q[1]);
  C.resize(2, 2);
  C(0, 0) = -h * qd[1];
  C(0, 1) = -h * (qd[0] + qd[1]);
  C(1, 0) = h * qd[0];
  C(1, 1) = 0;
}

void TwoLinkPaperArm::coriolis_vector(ArmData& data, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                      Eigen::VectorXd& cqd) const {
  const double h = tip_masses(data).m2 * params_.l1 * params_.l2 * std::sin(q[1]);
  cqd.resize(2);
  cqd[0] = -h * (2 * qd[0] * qd[1] + qd[1] * qd[1]);
  cqd[1] = h * qd[0] * qd[0];
}

void TwoLinkPaperArm::gravity(ArmData& data, const Eigen::VectorXd& q, Eigen::VectorXd& G) const {
  double s1 = 0, c1 = 0, s2 = 0, c2 = 0;
  ::sincos(q[0], &s1, &c1);
  ::sincos(q[1], &s2, &c2);
  gravity_from(tip_masses(data), s1, c1, s2, c2, G);
}

// cos(q1 + q2) = c1 c2 − s1 s2: two sincos per evaluation instead of one sincos and two cos
// (dynamics_terms and gravity share this, so they agree bit for bit).
void TwoLinkPaperArm::gravity_from(const TipMasses& m, double s1, double c1, double s2, double c2,
                                   Eigen::VectorXd& G) const {
  const double m1 = m.m1, m2 = m.m2, l1 = params_.l1, l2 = params_.l2;
  const double g = params_.g;
  const double c12 = c1 * c2 - s1 * s2;
  // The paper prints cos(q2) here; the Lagrangian of the tip masses gives cos(q1).
  const double c_first = params_.paper_typo_g1 ? c2 : c1;
  G.resize(2);
  G[0] = (m1 + m2) * l1 * g * c_first + m2 * l2 * g * c12;
  G[1] = m2 * l2 * g * c12;
}

void TwoLinkPaperArm::dynamics_terms(ArmData& data, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                     Eigen::MatrixXd& M, Eigen::VectorXd& cqd, Eigen::VectorXd& G) const {
  // The formulas of mass_matrix, coriolis_vector and gravity, with sin q2 and cos q2 from one
  // sincos: trigonometry is most of the cost of a forward-dynamics stage (SPEC §10 sim speed).
  const TipMasses m = tip_masses(data);
  double s2 = 0, c2 = 0;
  ::sincos(q[1], &s2, &c2);
  mass_from(m, c2, M);
  const double h = m.m2 * params_.l1 * params_.l2 * s2;
  cqd.resize(2);
  cqd[0] = -h * (2 * qd[0] * qd[1] + qd[1] * qd[1]);
  cqd[1] = h * qd[0] * qd[0];
  double s1 = 0, c1 = 0;
  ::sincos(q[0], &s1, &c1);
  gravity_from(m, s1, c1, s2, c2, G);
}

double TwoLinkPaperArm::potential_energy(ArmData& data, const Eigen::VectorXd& q) const {
  const TipMasses m = tip_masses(data);
  const double height1 = params_.l1 * std::sin(q[0]);
  const double height2 = height1 + params_.l2 * std::sin(q[0] + q[1]);
  return params_.g * (m.m1 * height1 + m.m2 * height2);
}

}  // namespace adaptarm::plant
