#include "adaptarm/controller/estimator.hpp"

#include <cmath>

#include "adaptarm/detail/validation.hpp"
#include "weight_kernels.hpp"

namespace adaptarm::controller {

Estimator::Estimator(int dof) : dof_(dof) {
  if (dof < 1) detail::fail("dof", dof, "must be >= 1");
}

void Estimator::reset() {
  for (auto& set : weight_sets_) {
    set.weights = set.initial;
    refresh_norms(set);
  }
}

void Estimator::refresh_norms(WeightSet& set) {
  set.column_norm2 = set.weights.colwise().squaredNorm().transpose();
  set.steps_since_refresh = 0;
}

const WeightSet& Estimator::weight_set(int index) const {
  if (index < 0 || index >= weight_set_count()) detail::fail("weight_set.index", index, "out of range");
  return weight_sets_[index];
}

namespace {
void check_shape(const WeightSet& set, const Eigen::MatrixXd& m, const char* what) {
  if (m.rows() != set.weights.rows() || m.cols() != set.weights.cols())
    detail::fail(set.name + "." + what + ".shape", std::to_string(m.rows()) + "x" + std::to_string(m.cols()),
                 "must be " + std::to_string(set.weights.rows()) + "x" + std::to_string(set.weights.cols()));
  detail::require_finite(set.name + "." + what, m);
}
}  // namespace

void Estimator::set_weights(int index, const Eigen::MatrixXd& weights) {
  check_shape(weight_set(index), weights, "weights");
  weight_sets_[index].weights = weights;
  refresh_norms(weight_sets_[index]);
}

void Estimator::set_reference_weights(int index, const Eigen::MatrixXd& reference) {
  check_shape(weight_set(index), reference, "reference");
  weight_sets_[index].reference = reference;
  weight_sets_[index].reference_is_zero = reference.isZero(0);
}

double Estimator::weight_lyapunov() const {
  double total = 0;
  for (const auto& set : weight_sets_) {
    if (!(set.gain > 0)) continue;
    if (set.reference_is_zero) {
      total += set.column_norm2.cwiseQuotient(set.column_gain).sum() / set.gain;
      continue;
    }
    for (Eigen::Index c = 0; c < set.weights.cols(); ++c)
      total += (set.reference.col(c) - set.weights.col(c)).squaredNorm() / (set.gain * set.column_gain[c]);
  }
  return 0.5 * total;
}

double Estimator::weight_norm(int index) const { return std::sqrt(weight_set(index).column_norm2.sum()); }

int Estimator::add_weight_set(std::string name, int nodes, int outputs, double initial,
                              double gain) {
  detail::require_finite(name + ".initial_weight", initial);
  detail::require_non_negative(name + ".gain", gain);
  WeightSet set;
  set.name = std::move(name);
  set.initial = Eigen::MatrixXd::Constant(nodes, outputs, initial);
  set.weights = set.initial;
  set.reference = Eigen::MatrixXd::Zero(nodes, outputs);
  set.gain = gain;
  set.column_gain = Eigen::VectorXd::Ones(outputs);
  set.column_bound = Eigen::VectorXd::Constant(outputs, INFINITY);
  refresh_norms(set);
  weight_sets_.push_back(std::move(set));
  if (column_step_.size() < outputs) {  // integrate_weights' per-column workspaces
    column_step_ = Eigen::VectorXd::Zero(outputs);
    column_shrink_ = Eigen::VectorXd::Zero(outputs);
  }
  return static_cast<int>(weight_sets_.size()) - 1;
}

void Estimator::set_row_gains(int index, const Eigen::VectorXd& joint_gain, int columns_per_joint) {
  WeightSet& set = weight_sets_[index];
  for (Eigen::Index c = 0; c < set.column_gain.size(); ++c) {
    const double mu = joint_gain[c / columns_per_joint];
    detail::require_positive(set.name + ".column_gain[" + std::to_string(c) + "]", mu);
    set.column_gain[c] = mu;
  }
}

void Estimator::bound_columns(WeightSet& set) {
  for (Eigen::Index c = 0; c < set.weights.cols(); ++c) {
    const double norm2 = set.weights.col(c).squaredNorm();
    const double bound = set.column_bound[c];
    if (norm2 > bound * bound) {
      set.weights.col(c) *= bound / std::sqrt(norm2);
      set.column_norm2[c] = bound * bound;
    } else {
      set.column_norm2[c] = norm2;
    }
  }
  set.steps_since_refresh = 0;
}

void Estimator::integrate_weights(int index, const Eigen::VectorXd& basis,
                                  const Eigen::VectorXd& grad, const Eigen::VectorXd& projection,
                                  double leak, double dt, double rate_scale) {
  WeightSet& set = weight_sets_[index];
  const double rate = dt * set.gain * rate_scale;
  if (rate == 0) return;
  const double basis2 = basis.squaredNorm();
  const bool refresh = ++set.steps_since_refresh >= kNormRefreshSteps;
  const auto columns = static_cast<int>(set.weights.cols());
  for (int c = 0; c < columns; ++c) {
    const double column_rate = rate * set.column_gain[c];
    // Gradient explicit; leakage implicit, Ŵ_{k+1} = (Ŵ_k + dt Φ h g)/(1 + dt Φ leak): a
    // contraction for every dt Φ leak ≥ 0, where the explicit factor 1 − dt Φ leak flips the
    // sign of the weights past 1 and amplifies them.
    column_step_[c] = column_rate * grad[c];
    column_shrink_[c] = 1 / (1 + column_rate * leak);
  }
  kernels::rank_one_step(set.weights.data(), static_cast<int>(set.weights.rows()), columns, basis.data(),
                         column_step_.data(), column_shrink_.data());
  for (int c = 0; c < columns; ++c) {
    const double step = column_step_[c], shrink = column_shrink_[c];
    // ‖shrink (w + step h)‖² = shrink² (‖w‖² + 2 step wᵀh + step² ‖h‖²), wᵀh = projection_c.
    double& norm2 = set.column_norm2[c];
    norm2 = std::max(0.0, shrink * shrink * (norm2 + step * (2 * projection[c] + step * basis2)));
    // The kept norm is exact to ≲ kNormRefreshSteps·4ε relative: a column it places within
    // 1e-9 of its ball's edge gets the exact norm and, if outside, the projection.
    const double bound2 = set.column_bound[c] * set.column_bound[c];
    if (!refresh && !(norm2 > bound2 * (1 - 1e-9))) continue;
    auto column = set.weights.col(c);
    norm2 = column.squaredNorm();
    if (norm2 > bound2) {
      column *= set.column_bound[c] / std::sqrt(norm2);
      norm2 = bound2;
    }
  }
  if (refresh) set.steps_since_refresh = 0;
}

void Estimator::integrate_joint_weights(int index, const Eigen::MatrixXd& basis,
                                        const Eigen::VectorXd& s, double leak, double dt) {
  WeightSet& set = weight_sets_[index];
  const double rate = dt * set.gain;
  if (rate == 0) return;
  for (Eigen::Index c = 0; c < set.weights.cols(); ++c) {
    const double column_rate = rate * set.column_gain[c];
    set.weights.col(c) += (column_rate * s[c]) * basis.col(c);
    if (leak > 0) set.weights.col(c) /= 1 + column_rate * leak;  // implicit, as above
  }
  bound_columns(set);
}

}  // namespace adaptarm::controller
