#include "adaptarm/plant/arm_model.hpp"

#include "adaptarm/detail/validation.hpp"

#include <limits>
#include <utility>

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

namespace {
void require_link(int link, Eigen::Index dof) {
  if (link >= 0 && link < dof) return;  // the message is built only for a refusal: payload() is per step
  detail::require(false, "link", link, "must be in [0, " + std::to_string(dof) + ")");
}
}  // namespace

ArmData::ArmData(const ArmModel& model, std::unique_ptr<Workspace> workspace)
    : model_(&model), payload_(Eigen::VectorXd::Zero(model.dof())), workspace_(std::move(workspace)) {}

double ArmData::payload(int link) const {
  require_link(link, payload_.size());
  return payload_[link];
}

ArmData ArmModel::make_data() const { return ArmData(*this, make_workspace()); }

void ArmModel::set_payload(ArmData& data, int link, double mass_kg) const {
  assert(data.model_ == this && "ArmData of another model");
  require_link(link, data.payload_.size());
  detail::require_non_negative("payload mass_kg", mass_kg);
  data.payload_[link] = mass_kg;
  payload_changed(data, link);
}

void ArmModel::payload_changed(ArmData&, int) const {}

void ArmModel::coriolis_vector(ArmData& data, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                               Eigen::VectorXd& cqd) const {
  Eigen::MatrixXd C;
  coriolis_matrix(data, q, qd, C);
  cqd.noalias() = C * qd;
}

void ArmModel::dynamics_terms(ArmData& data, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                              Eigen::MatrixXd& M, Eigen::VectorXd& cqd, Eigen::VectorXd& G) const {
  mass_matrix(data, q, M);
  coriolis_vector(data, q, qd, cqd);
  gravity(data, q, G);
}

double ArmModel::kinetic_energy(ArmData& data, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                Eigen::MatrixXd& M) const {
  mass_matrix(data, q, M);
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
