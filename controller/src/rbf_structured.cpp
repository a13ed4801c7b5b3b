#include "adaptarm/controller/estimators.hpp"
#include "validation.hpp"

namespace adaptarm::control {

namespace {
constexpr const char* kPartNames[4] = {"mass", "coriolis", "gravity", "friction"};
}

RbfStructured::RbfStructured(int dof, const RbfStructuredConfig& config)
    : Estimator(dof), config_(config) {
  const int n = dof;
  const CentreLayout* layouts[4] = {&config.mass, &config.coriolis, &config.gravity, &config.friction};
  const int inputs[4] = {n, 2 * n, n, n};
  const int outputs[4] = {n * n, n * n, n, n};
  const double gains[4] = {config.gain_mass, config.gain_coriolis, config.gain_gravity, config.gain_friction};
  detail::require_non_negative("rbf_structured.leakage", config.leakage);
  detail::require_finite("rbf_structured.initial_weight", config.initial_weight);
  detail::require_non_negative("rbf_structured.centre_rate", config.centre_rate);
  detail::require_non_negative("rbf_structured.width_rate", config.width_rate);
  detail::require_positive("rbf_structured.width_min", config.width_min);
  detail::require_non_negative("rbf_structured.centre_margin", config.centre_margin);
  for (int p = 0; p < 4; ++p) {
    const std::string field = std::string("rbf_structured.") + kPartNames[p];
    detail::require_non_negative("rbf_structured.gain_" + std::string(kPartNames[p]), gains[p]);
    Eigen::MatrixXd centres = build_centres(*layouts[p], inputs[p], field);
    Eigen::VectorXd widths = build_widths(*layouts[p], static_cast<int>(centres.cols()), field);
    const int m = static_cast<int>(centres.cols());
    box_low_[p] = centres.rowwise().minCoeff().array() - config.centre_margin;
    box_high_[p] = centres.rowwise().maxCoeff().array() + config.centre_margin;
    layers_[p] = GaussianLayer(std::move(centres), std::move(widths));
    initial_layers_[p] = layers_[p];
    add_weight_set(kPartNames[p], m, outputs[p], config.initial_weight, gains[p]);
    input_[p] = Eigen::VectorXd::Zero(inputs[p]);
    basis_[p] = Eigen::VectorXd::Zero(m);
    output_grad_[p] = Eigen::VectorXd::Zero(outputs[p]);
    node_gain_[p] = Eigen::VectorXd::Zero(m);
    d_widths_[p] = Eigen::VectorXd::Zero(m);
    d_centres_[p] = Eigen::MatrixXd::Zero(inputs[p], m);
  }
  mass_hat_ = Eigen::MatrixXd::Zero(n, n);
  coriolis_hat_ = Eigen::MatrixXd::Zero(n, n);
  gravity_hat_ = Eigen::VectorXd::Zero(n);
  friction_hat_ = Eigen::VectorXd::Zero(n);
  elements_ = Eigen::VectorXd::Zero(n * n);
}

void RbfStructured::estimate(const FrameSignals& signals, Eigen::VectorXd& f_hat) {
  const int n = dof();
  input_[kMass] = signals.q;
  input_[kCoriolis] << signals.q, signals.qd;
  input_[kGravity] = signals.q;
  input_[kFriction] = signals.qd;
  for (int p = 0; p < 4; ++p) layers_[p].evaluate(input_[p], basis_[p]);

  // Element (k, l) of M̂ and Ĉ is column k n + l of its weight set.
  elements_.noalias() = weight_sets_[kMass].weights.transpose() * basis_[kMass];
  for (int k = 0; k < n; ++k)
    for (int l = 0; l < n; ++l) mass_hat_(k, l) = elements_[k * n + l];
  elements_.noalias() = weight_sets_[kCoriolis].weights.transpose() * basis_[kCoriolis];
  for (int k = 0; k < n; ++k)
    for (int l = 0; l < n; ++l) coriolis_hat_(k, l) = elements_[k * n + l];
  gravity_hat_.noalias() = weight_sets_[kGravity].weights.transpose() * basis_[kGravity];
  friction_hat_.noalias() = weight_sets_[kFriction].weights.transpose() * basis_[kFriction];

  f_hat = gravity_hat_ + friction_hat_;
  f_hat.noalias() += mass_hat_ * signals.qdd_r;
  f_hat.noalias() += coriolis_hat_ * signals.qd_r;
}

void RbfStructured::adapt(const FrameSignals& signals, double dt) {
  const int n = dof();
  // ∂(sᵀ f̂)/∂(column k n + l): s_k q̈_r,l for M̂, s_k q̇_r,l for Ĉ, s_k for Ĝ and F̂.
  for (int k = 0; k < n; ++k)
    for (int l = 0; l < n; ++l) {
      output_grad_[kMass][k * n + l] = signals.s[k] * signals.qdd_r[l];
      output_grad_[kCoriolis][k * n + l] = signals.s[k] * signals.qd_r[l];
    }
  output_grad_[kGravity] = signals.s;
  output_grad_[kFriction] = signals.s;

  const double s_norm = signals.s.norm();
  for (int p = 0; p < 4; ++p) {
    if (config_.adapt_centres) {  // gradient of sᵀ f̂ w.r.t. centres/widths, with the old Ŵ
      node_gain_[p].noalias() = weight_sets_[p].weights * output_grad_[p];
      layers_[p].output_gradient(input_[p], basis_[p], node_gain_[p], d_centres_[p], d_widths_[p]);
    }
    integrate_weights(p, basis_[p], output_grad_[p], config_.leakage * s_norm, dt);
    if (config_.adapt_centres)
      layers_[p].apply_gradient(d_centres_[p], d_widths_[p], config_.centre_rate,
                                config_.width_rate, dt, config_.width_min, box_low_[p],
                                box_high_[p]);
  }
}

void RbfStructured::reset() {
  Estimator::reset();
  for (int p = 0; p < 4; ++p) layers_[p] = initial_layers_[p];
}

ModelNorms RbfStructured::model_norms() const {
  return {mass_hat_.norm(), coriolis_hat_.norm(), gravity_hat_.norm(), friction_hat_.norm()};
}

std::vector<ParameterSpec> RbfStructured::parameter_specs() const {
  return {{"gain_mass", Constraint::NonNegative, false},
          {"gain_coriolis", Constraint::NonNegative, false},
          {"gain_gravity", Constraint::NonNegative, false},
          {"gain_friction", Constraint::NonNegative, false},
          {"leakage", Constraint::NonNegative, false},
          {"adapt_centres", Constraint::Boolean, false},
          {"centre_rate", Constraint::NonNegative, false},
          {"width_rate", Constraint::NonNegative, false},
          {"width_min", Constraint::Positive, false}};
}

std::vector<ParameterValue> RbfStructured::parameter_values() const {
  return {{"gain_mass", {weight_sets_[kMass].gain}},
          {"gain_coriolis", {weight_sets_[kCoriolis].gain}},
          {"gain_gravity", {weight_sets_[kGravity].gain}},
          {"gain_friction", {weight_sets_[kFriction].gain}},
          {"leakage", {config_.leakage}},
          {"adapt_centres", {config_.adapt_centres ? 1.0 : 0.0}},
          {"centre_rate", {config_.centre_rate}},
          {"width_rate", {config_.width_rate}},
          {"width_min", {config_.width_min}}};
}

void RbfStructured::apply_parameter(std::string_view name, const std::vector<double>& values) {
  const double value = values.front();
  for (int p = 0; p < 4; ++p)
    if (name == "gain_" + std::string(kPartNames[p])) weight_sets_[p].gain = value;
  if (name == "leakage") config_.leakage = value;
  if (name == "adapt_centres") config_.adapt_centres = value != 0;
  if (name == "centre_rate") config_.centre_rate = value;
  if (name == "width_rate") config_.width_rate = value;
  if (name == "width_min") config_.width_min = value;
}

}  // namespace adaptarm::control
