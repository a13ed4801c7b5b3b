#include "adaptarm/plant/friction.hpp"

#include "adaptarm/detail/validation.hpp"

#include <cmath>
#include <string>
#include <utility>

namespace adaptarm::plant {

namespace {
// sgn with sgn(0) = 0: a joint at rest feels no Coulomb torque.
double sign(double x) { return static_cast<double>((x > 0) - (x < 0)); }
}  // namespace

FrictionModel::FrictionModel(std::vector<JointFriction> joints) : joints_(std::move(joints)) {
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    const std::string prefix = "friction[" + std::to_string(i) + "].";
    detail::require_non_negative(prefix + "coulomb", joints_[i].coulomb);
    detail::require_non_negative(prefix + "viscous", joints_[i].viscous);
    detail::require_non_negative(prefix + "stribeck", joints_[i].stribeck);
    detail::require_positive(prefix + "stribeck_velocity", joints_[i].stribeck_velocity);
  }
}

FrictionModel FrictionModel::uniform(int dof, const JointFriction& joint) {
  detail::require(dof >= 1, "dof", dof, "must be >= 1");
  return FrictionModel(std::vector<JointFriction>(static_cast<std::size_t>(dof), joint));
}

void FrictionModel::evaluate(const Eigen::VectorXd& qd, Eigen::VectorXd& F) const {
  F.resize(qd.size());
  if (joints_.empty()) {
    F.setZero();
    return;
  }
  for (Eigen::Index i = 0; i < qd.size(); ++i) {
    const JointFriction& joint = joints_[static_cast<std::size_t>(i)];
    const double v = qd[i];
    double breakaway = joint.coulomb;
    if (joint.stribeck > 0) {
      const double ratio = v / joint.stribeck_velocity;
      breakaway += joint.stribeck * std::exp(-ratio * ratio);
    }
    F[i] = breakaway * sign(v) + joint.viscous * v;
  }
}

}  // namespace adaptarm::plant
