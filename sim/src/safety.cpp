#include "adaptarm/sim/safety.hpp"

#include <limits>

namespace adaptarm::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Eigen::VectorXd pick(const std::vector<double>& configured, const Eigen::VectorXd& model, double none, int n) {
  if (configured.size() == 1) return Eigen::VectorXd::Constant(n, configured[0]);
  if (configured.size() == static_cast<std::size_t>(n)) {
    return Eigen::Map<const Eigen::VectorXd>(configured.data(), n);
  }
  if (model.size() == n) return model;
  return Eigen::VectorXd::Constant(n, none);
}

}  // namespace

supervisor::SafetyLimits safety_limits_for(const config::RobotConfig& robot) {
  const auto model = config::make_arm_model(robot);
  const auto& m = model->limits();
  const int n = model->dof();
  supervisor::SafetyLimits l;
  l.torque = pick(robot.safety.torque, m.effort, kInf, n);
  l.position_min = pick(robot.safety.position_min, m.position_min, -kInf, n);
  l.position_max = pick(robot.safety.position_max, m.position_max, kInf, n);
  l.velocity = pick(robot.safety.velocity, m.velocity, kInf, n);
  l.tracking_error = pick(robot.safety.tracking_error, Eigen::VectorXd(), kInf, n);
  return l;
}

}  // namespace adaptarm::sim
