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

void Estimator::seed_columns(int index, const Eigen::Ref<const Eigen::MatrixXd>& basis, const Eigen::VectorXd& target) {
  WeightSet& set = weight_sets_[index];
  for (Eigen::Index i = 0; i < set.weights.cols(); ++i) {
    const auto h = basis.col(basis.cols() == 1 ? 0 : i);
    const double h2 = h.squaredNorm();
    if (!(h2 > 0)) continue;  // the input is outside every unit: nothing to move
    set.weights.col(i) += h * ((target[i] - set.weights.col(i).dot(h)) / h2);
  }
  refresh_norms(set);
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

double Estimator::weight_norm(int index) const { return std::sqrt(weight_set(index).column_norm2.sum()); }

double Estimator::weight_telemetry(double* norms) const {
  // One pass over the kept column norms for both figures, four chains of adds per sum (Eigen's
  // sum() and dot() on short dynamic vectors cost more than the adds).
  double total = 0;
  for (std::size_t i = 0; i < weight_sets_.size(); ++i) {
    const WeightSet& set = weight_sets_[i];
    const double* __restrict norm2 = set.column_norm2.data();
    const double* __restrict gain_inverse = set.column_gain_inverse.data();
    const auto columns = set.column_norm2.size();
    double s0 = 0, s1 = 0, s2 = 0, s3 = 0, w0 = 0, w1 = 0, w2 = 0, w3 = 0;  // (locals: kept in registers)
    Eigen::Index c = 0;
    for (; c + 4 <= columns; c += 4) {
      s0 += norm2[c], s1 += norm2[c + 1], s2 += norm2[c + 2], s3 += norm2[c + 3];
      w0 += norm2[c] * gain_inverse[c], w1 += norm2[c + 1] * gain_inverse[c + 1];
      w2 += norm2[c + 2] * gain_inverse[c + 2], w3 += norm2[c + 3] * gain_inverse[c + 3];
    }
    for (; c < columns; ++c) {
      s0 += norm2[c];
      w0 += norm2[c] * gain_inverse[c];
    }
    norms[i] = std::sqrt((s0 + s1) + (s2 + s3));
    const double weighted_total = (w0 + w1) + (w2 + w3);
    if (!(set.gain > 0)) continue;
    if (set.reference_is_zero) {
      total += weighted_total / set.gain;
      continue;
    }
    for (Eigen::Index column = 0; column < set.weights.cols(); ++column)
      total += (set.reference.col(column) - set.weights.col(column)).squaredNorm() /
               (set.gain * set.column_gain[column]);
  }
  return 0.5 * total;
}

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
  set.column_gain = set.column_gain_inverse = Eigen::VectorXd::Ones(outputs);
  set.column_bound = Eigen::VectorXd::Constant(outputs, INFINITY);
  refresh_norms(set);
  weight_sets_.push_back(std::move(set));
  if (column_step_.size() < outputs) {  // integrate_weights' per-column workspaces
    column_step_ = Eigen::VectorXd::Zero(outputs);
    column_scale_ = Eigen::VectorXd::Zero(outputs);
  }
  return static_cast<int>(weight_sets_.size()) - 1;
}

void Estimator::set_row_gains(int index, const Eigen::VectorXd& joint_gain, int columns_per_joint) {
  WeightSet& set = weight_sets_[index];
  for (Eigen::Index c = 0; c < set.column_gain.size(); ++c) {
    const double mu = joint_gain[c / columns_per_joint];
    detail::require_positive(set.name + ".column_gain[" + std::to_string(c) + "]", mu);
    set.column_gain[c] = mu;
    set.column_gain_inverse[c] = 1 / mu;
  }
}

void Estimator::bound_columns(WeightSet& set) {
  const bool single_row = set.weights.rows() == 1;  // (‖w‖² = w·w: Eigen's reduction of one element)
  for (Eigen::Index c = 0; c < set.weights.cols(); ++c) {
    const double norm2 = single_row ? set.weights(0, c) * set.weights(0, c) : set.weights.col(c).squaredNorm();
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

void Estimator::integrate_weights(int index, const Eigen::VectorXd& basis, double basis2,
                                  const Eigen::VectorXd& grad, const Eigen::VectorXd& projection,
                                  double leak, double dt, double rate_scale, const double* extra_step) {
  WeightSet& set = weight_sets_[index];
  const double rate = dt * set.gain * rate_scale;
  if (rate == 0 && extra_step == nullptr) return;
  const auto rows = static_cast<int>(set.weights.rows()), columns = static_cast<int>(set.weights.cols());
  // Per column: the step, the leakage and (where the kept norm leaves the ball) the rescale onto
  // it, all from O(1) figures; then one pass over the weights.
  kernels::step_coefficients(columns, rate, set.column_gain.data(), grad.data(), extra_step, leak, projection.data(),
                             basis2, set.column_bound.data(), set.column_norm2.data(),
                             column_step_.data(), column_scale_.data());
  kernels::rank_one_step(set.weights.data(), rows, columns, basis.data(), column_step_.data(), column_scale_.data());
  if (++set.steps_since_refresh < kNormRefreshSteps) return;
  // Every kNormRefreshSteps steps the exact norms replace the kept ones (whose error grows by a
  // few ε per step), and a column the kept norm had placed just inside its ball is put on it.
  kernels::column_squared_norms(set.weights.data(), rows, columns, set.column_norm2.data());
  for (int c = 0; c < columns; ++c) {
    const double bound = set.column_bound[c];
    if (set.column_norm2[c] > bound * bound) {
      set.weights.col(c) *= bound / std::sqrt(set.column_norm2[c]);
      set.column_norm2[c] = bound * bound;
    }
  }
  set.steps_since_refresh = 0;
}

void Estimator::integrate_joint_weights(int index, const Eigen::MatrixXd& basis,
                                        const Eigen::VectorXd& s, double leak, double dt) {
  WeightSet& set = weight_sets_[index];
  const double rate = dt * set.gain;
  if (rate == 0) return;
  // Plain loops, each weight w + (rate μ_c s_c) h then / (1 + rate μ_c leak), as the column
  // expressions were (one weight per column for the Coulomb feature: Eigen's per-column set-up cost more).
  const Eigen::Index rows = set.weights.rows();
  for (Eigen::Index c = 0; c < set.weights.cols(); ++c) {
    const double column_rate = rate * set.column_gain[c];
    const double step = column_rate * s[c];
    double* w = set.weights.col(c).data();
    const double* h = basis.col(c).data();
    for (Eigen::Index j = 0; j < rows; ++j) w[j] += step * h[j];
    if (leak > 0) {  // implicit, as above
      const double divisor = 1 + column_rate * leak;
      for (Eigen::Index j = 0; j < rows; ++j) w[j] /= divisor;
    }
  }
  bound_columns(set);
}

}  // namespace adaptarm::controller
