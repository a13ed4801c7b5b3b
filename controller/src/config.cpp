#include "adaptarm/controller/config.hpp"

#include <limits>

#include "validation.hpp"

namespace adaptarm::control {

Eigen::VectorXd broadcast(const std::vector<double>& values, int dof, const std::string& field) {
  if (values.size() == 1) return Eigen::VectorXd::Constant(dof, values.front());
  if (values.size() != static_cast<std::size_t>(dof))
    detail::fail(field + ".size", values.size(), "must be 1 or dof " + std::to_string(dof));
  return Eigen::Map<const Eigen::VectorXd>(values.data(), dof);
}

FrameGains make_frame_gains(const FrameConfig& config, int dof) {
  if (dof < 1) detail::fail("dof", dof, "must be >= 1");
  FrameGains gains;
  gains.lambda = broadcast(config.lambda, dof, "frame.lambda");
  gains.K = broadcast(config.K, dof, "frame.K");
  gains.Ks = broadcast(config.Ks, dof, "frame.Ks");
  gains.boundary_layer = config.boundary_layer;
  gains.phi = config.phi;
  gains.effort_limit = config.effort_limit.empty()
                           ? Eigen::VectorXd::Constant(dof, std::numeric_limits<double>::infinity())
                           : broadcast(config.effort_limit, dof, "frame.effort_limit");
  return gains;
}

}  // namespace adaptarm::control
