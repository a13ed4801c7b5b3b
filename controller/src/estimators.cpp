#include "adaptarm/controller/estimators.hpp"
#include <algorithm>
#include "adaptarm/detail/validation.hpp"

namespace adaptarm::controller {

RbfGlobal::RbfGlobal(int dof, const RbfGlobalConfig& config, const ArmScales& arm)
    : Estimator(dof), config_(config) {
  visit_rbf_global_parameters(valid_parameters(config, "rbf_global"));
  Eigen::MatrixXd centres = build_centres(config.layout, kInputs, "rbf_global.layout");
  Eigen::VectorXd widths = build_widths(config.layout, static_cast<int>(centres.cols()), "rbf_global.layout");
  layer_ = GaussianLayer(std::move(centres), std::move(widths));
  add_weight_set("global", layer_.nodes(), dof, config.initial_weight, config.gain);
  if (config.scale_by_inertia && arm.known()) set_row_gains(0, arm.effective_inertia, 1);
  input_ = Eigen::VectorXd::Zero(kInputs);
  node_basis_ = Eigen::VectorXd::Zero(layer_.nodes());
  basis_ = Eigen::MatrixXd::Zero(layer_.nodes(), dof);
}

void RbfGlobal::estimate(const FrameSignals& signals, Eigen::VectorXd& f_hat) {
  for (int i = 0; i < dof(); ++i) {
    input_ << signals.e[i], signals.ed[i], signals.q_d[i], signals.qd_d[i], signals.qdd_d[i];
    layer_.evaluate(input_, node_basis_);
    basis_.col(i) = node_basis_;
    f_hat[i] = weight_sets_[0].weights.col(i).dot(node_basis_);
  }
}

void RbfGlobal::adapt(const FrameSignals& signals, double dt) {
  integrate_joint_weights(0, basis_, signals.s_adapt, config_.leakage * signals.s_adapt.norm(), dt);
}

void RbfGlobal::declare_parameters(common::ParameterRegistry& registry) {
  visit_rbf_global_parameters(live_parameters(registry, config_, {&RbfGlobalConfig::gain}));
}

// ---------------------------------------------------------------------------------------------
AdaptiveFuzzy::AdaptiveFuzzy(int dof, const FuzzyConfig& config, const ArmScales& arm)
    : Estimator(dof), config_(config) {
  visit_fuzzy_parameters(valid_parameters(config, "fuzzy"));
  CentreLayout grid{CentreLayout::Kind::Grid, config.levels, {}, {config.width}};
  Eigen::MatrixXd centres = build_centres(grid, 2, "fuzzy");
  Eigen::VectorXd widths = build_widths(grid, static_cast<int>(centres.cols()), "fuzzy");
  // Product of 1-D memberships exp(−(x_k − c_k)²/(2d²)) = one 2-D Gaussian of width d.
  rule_layer_ = GaussianLayer(std::move(centres), std::move(widths));
  add_weight_set("fuzzy", rule_layer_.nodes(), dof, 0.0, config.gain);
  if (config.scale_by_inertia && arm.known()) set_row_gains(0, arm.effective_inertia, 1);
  input_ = Eigen::VectorXd::Zero(2);
  rule_strength_ = Eigen::VectorXd::Zero(rule_layer_.nodes());
  basis_ = Eigen::MatrixXd::Zero(rule_layer_.nodes(), dof);
}

void AdaptiveFuzzy::estimate(const FrameSignals& signals, Eigen::VectorXd& f_hat) {
  // Floor on Σ strengths: far outside the grid every rule underflows; avoids 0/0 there.
  constexpr double kMinTotalStrength = 1e-300;
  for (int i = 0; i < dof(); ++i) {
    input_ << signals.q[i], signals.qd[i];
    rule_layer_.evaluate(input_, rule_strength_);
    basis_.col(i) = rule_strength_ / std::max(rule_strength_.sum(), kMinTotalStrength);
    f_hat[i] = weight_sets_[0].weights.col(i).dot(basis_.col(i));
  }
}

void AdaptiveFuzzy::adapt(const FrameSignals& signals, double dt) {
  integrate_joint_weights(0, basis_, signals.s_adapt, config_.leakage, dt);
}

void AdaptiveFuzzy::declare_parameters(common::ParameterRegistry& registry) {
  visit_fuzzy_parameters(live_parameters(registry, config_, {&FuzzyConfig::gain}));
}

// ---------------------------------------------------------------------------------------------
WaveletNetwork::WaveletNetwork(int dof, const WaveletConfig& config, const ArmScales& arm)
    : Estimator(dof), config_(config) {
  visit_wavelet_parameters(valid_parameters(config, "wavelet"));
  CentreLayout diagonal{CentreLayout::Kind::Diagonal, config.levels, {}, {config.dilation}};
  Eigen::MatrixXd translations = build_centres(diagonal, 2, "wavelet");
  const auto m = translations.cols();
  box_low_ = translations.rowwise().minCoeff().array() - config.translation_margin;
  box_high_ = translations.rowwise().maxCoeff().array() + config.translation_margin;
  const WaveletLayer initial(translations, Eigen::MatrixXd::Constant(2, m, config.dilation));
  layers_.assign(dof, initial);
  initial_layers_ = layers_;
  add_weight_set("wavelet", static_cast<int>(m), dof, 0.0, config.gain);
  if (config.scale_by_inertia && arm.known()) set_row_gains(0, arm.effective_inertia, 1);
  input_ = Eigen::VectorXd::Zero(2);
  node_basis_ = Eigen::VectorXd::Zero(m);
  node_gain_ = Eigen::VectorXd::Zero(m);
  basis_ = Eigen::MatrixXd::Zero(m, dof);
  inputs_ = Eigen::MatrixXd::Zero(2, dof);
  d_translations_ = Eigen::MatrixXd::Zero(2, m);
  d_dilations_ = Eigen::MatrixXd::Zero(2, m);
}

void WaveletNetwork::estimate(const FrameSignals& signals, Eigen::VectorXd& f_hat) {
  for (int i = 0; i < dof(); ++i) {
    inputs_.col(i) << signals.q[i], signals.qd[i];
    input_ = inputs_.col(i);
    layers_[i].evaluate(input_, node_basis_);
    basis_.col(i) = node_basis_;
    f_hat[i] = weight_sets_[0].weights.col(i).dot(node_basis_);
  }
}

void WaveletNetwork::adapt(const FrameSignals& signals, double dt) {
  const double dilation_rate = config_.dilation_rate, translation_rate = config_.translation_rate;
  const bool adapt_shape = translation_rate > 0 || dilation_rate > 0;
  for (int i = 0; i < dof() && adapt_shape; ++i) {
    // Gradient of s_i f̂_i w.r.t. joint i's translations and dilations, with the old weights.
    node_gain_ = weight_sets_[0].weights.col(i) * signals.s_adapt[i];
    input_ = inputs_.col(i);
    layers_[i].output_gradient(input_, node_gain_, d_translations_, d_dilations_);
    layers_[i].apply_gradient(d_translations_, d_dilations_, translation_rate, dilation_rate, dt,
                              config_.dilation_min, box_low_, box_high_);
  }
  integrate_joint_weights(0, basis_, signals.s_adapt, config_.leakage * signals.s_adapt.norm(), dt);
}

void WaveletNetwork::reset() {
  Estimator::reset();
  layers_ = initial_layers_;
}

void WaveletNetwork::declare_parameters(common::ParameterRegistry& registry) {
  visit_wavelet_parameters(live_parameters(registry, config_, {&WaveletConfig::gain}));
}

// ---------------------------------------------------------------------------------------------
void NoEstimate::estimate(const FrameSignals&, Eigen::VectorXd& f_hat) { f_hat.setZero(); }

namespace {
const plant::ArmModel& non_null(const std::shared_ptr<const plant::ArmModel>& model) {
  if (!model) detail::fail("computed_torque.model", "null", "needs the arm model");
  return *model;
}
}  // namespace

ExactModel::ExactModel(std::shared_ptr<const plant::ArmModel> model, const plant::FrictionModel& friction)
    : Estimator(non_null(model).dof()), model_(std::move(model)), data_(model_->make_data()), friction_(friction) {
  const int n = model_->dof();
  if (!friction.joints().empty() && friction.joints().size() != static_cast<std::size_t>(n))
    detail::fail("computed_torque.friction.joints", friction.joints().size(), "must be 0 or dof " + std::to_string(n));
  mass_ = Eigen::MatrixXd::Zero(n, n);
  coriolis_ = Eigen::MatrixXd::Zero(n, n);
  gravity_ = Eigen::VectorXd::Zero(n);
  friction_torque_ = Eigen::VectorXd::Zero(n);
}

void ExactModel::estimate(const FrameSignals& signals, Eigen::VectorXd& f_hat) {
  model_->mass_matrix(data_, signals.q, mass_);
  model_->coriolis_matrix(data_, signals.q, signals.qd, coriolis_);
  model_->gravity(data_, signals.q, gravity_);
  friction_.evaluate(signals.qd, friction_torque_);
  f_hat = gravity_ + friction_torque_;
  f_hat.noalias() += mass_ * signals.qdd_r;
  f_hat.noalias() += coriolis_ * signals.qd_r;
}

ModelNorms ExactModel::model_norms() const {
  return {mass_.norm(), coriolis_.norm(), gravity_.norm(), friction_torque_.norm()};
}

}  // namespace adaptarm::controller
