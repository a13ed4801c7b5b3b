#include "adaptarm/controller/config.hpp"

#include <limits>

#include "adaptarm/detail/validation.hpp"

namespace adaptarm::controller {

Eigen::VectorXd broadcast(const std::vector<double>& values, int dof, const std::string& field) {
  if (values.size() == 1) return Eigen::VectorXd::Constant(dof, values.front());
  if (values.size() != static_cast<std::size_t>(dof))
    detail::fail(field + ".size", values.size(), "must be 1 or dof " + std::to_string(dof));
  return Eigen::Map<const Eigen::VectorXd>(values.data(), dof);
}

namespace {
Eigen::VectorXd given(const std::vector<double>& values, int dof, const std::string& field) {
  if (values.empty())
    detail::fail(field, "(not given)", "no value and no arm to derive it from (resolve_for_arm)");
  return broadcast(values, dof, field);
}

std::vector<double> as_std(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }
}  // namespace

FrameGains make_frame_gains(const FrameConfig& config, int dof) {
  if (dof < 1) detail::fail("dof", dof, "must be >= 1");
  FrameGains gains;
  gains.lambda = given(config.lambda, dof, "frame.lambda");
  gains.K = given(config.K, dof, "frame.K");
  gains.Ks = given(config.Ks, dof, "frame.Ks");
  gains.boundary_layer = config.boundary_layer;
  gains.phi = config.phi;
  gains.dead_zone = config.dead_zone;
  gains.start_blend = config.start_blend;
  gains.gravity_feedforward = config.gravity_feedforward;
  gains.effort_limit = config.effort_limit.empty()
                           ? Eigen::VectorXd::Constant(dof, std::numeric_limits<double>::infinity())
                           : broadcast(config.effort_limit, dof, "frame.effort_limit");
  return gains;
}

ControllerConfig resolve_for_arm(ControllerConfig config, const plant::ArmModel& model,
                                 const plant::FrictionModel* friction, double period) {
  const int n = model.dof();
  detail::require_positive("control_period", period);
  if (!config.arm.known()) config.arm = sample_arm(model, friction);
  if (config.arm.dof() != n) detail::fail("arm.dof", config.arm.dof(), "must equal dof " + std::to_string(n));
  FrameConfig& f = config.frame;
  if (f.effort_limit.empty()) {
    const Eigen::VectorXd& effort = model.limits().effort;
    if (effort.allFinite()) f.effort_limit = as_std(effort);
  }
  // Derive only what the file left out; an explicit value is kept as written.
  FrameGains base;
  base.boundary_layer = f.boundary_layer;
  base.phi = f.phi;
  const FrameGains derived = derive_frame_gains(config.arm, period, base);
  if (f.lambda.empty()) f.lambda = as_std(derived.lambda);
  if (f.K.empty()) f.K = as_std(derived.K);
  if (f.Ks.empty()) f.Ks = as_std(broadcast(f.K, n, "frame.K") * f.phi);  // slope K_s/φ = K
  check_discrete_gains(make_frame_gains(f, n), config.arm, period);
  return config;
}

}  // namespace adaptarm::controller
