#include "adaptarm/controller/estimator.hpp"

#include "validation.hpp"

namespace adaptarm::control {

Estimator::Estimator(int dof) : dof_(dof) {
  if (dof < 1) detail::fail("dof", dof, "must be >= 1");
}

void Estimator::reset() {
  for (auto& set : weight_sets_) set.weights = set.initial;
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
}

void Estimator::set_reference_weights(int index, const Eigen::MatrixXd& reference) {
  check_shape(weight_set(index), reference, "reference");
  weight_sets_[index].reference = reference;
}

double Estimator::weight_lyapunov() const {
  double total = 0;
  for (const auto& set : weight_sets_)
    if (set.gain > 0) total += (set.reference - set.weights).squaredNorm() / set.gain;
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
  weight_sets_.push_back(std::move(set));
  return static_cast<int>(weight_sets_.size()) - 1;
}

void Estimator::integrate_weights(int index, const Eigen::VectorXd& basis,
                                  const Eigen::VectorXd& grad, double leak, double dt) {
  WeightSet& set = weight_sets_[index];
  const double rate = dt * set.gain;
  if (rate == 0) return;
  if (leak > 0) set.weights *= 1 - rate * leak;
  set.weights.noalias() += rate * basis * grad.transpose();
}

void Estimator::integrate_joint_weights(int index, const Eigen::MatrixXd& basis,
                                        const Eigen::VectorXd& s, double leak, double dt) {
  WeightSet& set = weight_sets_[index];
  const double rate = dt * set.gain;
  if (rate == 0) return;
  if (leak > 0) set.weights *= 1 - rate * leak;
  set.weights.noalias() += rate * basis * s.asDiagonal();
}

}  // namespace adaptarm::control
