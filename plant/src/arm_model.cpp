#include "adaptarm/plant/arm_model.hpp"

#include <limits>

namespace adaptarm::plant {

JointLimits JointLimits::unbounded(int dof) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  JointLimits limits;
  limits.effort = Eigen::VectorXd::Constant(dof, kInf);
  limits.position_min = Eigen::VectorXd::Constant(dof, -kInf);
  limits.position_max = Eigen::VectorXd::Constant(dof, kInf);
  limits.velocity = Eigen::VectorXd::Constant(dof, kInf);
  return limits;
}

void ArmModel::coriolis_vector(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                               Eigen::VectorXd& cqd) const {
  Eigen::MatrixXd C;
  coriolis_matrix(q, qd, C);
  cqd.noalias() = C * qd;
}

void ArmModel::dynamics_terms(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, Eigen::MatrixXd& M,
                              Eigen::VectorXd& cqd, Eigen::VectorXd& G) const {
  mass_matrix(q, M);
  coriolis_vector(q, qd, cqd);
  gravity(q, G);
}

double ArmModel::kinetic_energy(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                Eigen::MatrixXd& M) const {
  mass_matrix(q, M);
  double twice_energy = 0;  // column by column: q̇ᵀ M q̇ without a temporary vector
  for (Eigen::Index j = 0; j < qd.size(); ++j) twice_energy += qd[j] * M.col(j).dot(qd);
  return 0.5 * twice_energy;
}

std::vector<std::string> ArmModel::joint_names() const {
  std::vector<std::string> names;
  for (int i = 1; i <= dof(); ++i) names.push_back("joint_" + std::to_string(i));
  return names;
}

}  // namespace adaptarm::plant
