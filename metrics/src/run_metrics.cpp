#include "adaptarm/metrics/run_metrics.hpp"

#include <cmath>
#include <stdexcept>

namespace adaptarm::metrics {

MetricsAccumulator::MetricsAccumulator(int dof, double sample_period, double window_start)
    : dof_(dof), sample_period_(sample_period), window_start_(window_start) {
  if (dof < 1) throw std::invalid_argument("MetricsAccumulator: dof must be >= 1, got " + std::to_string(dof));
  if (!(sample_period > 0)) {
    throw std::invalid_argument("MetricsAccumulator: sample_period must be > 0, got " +
                                std::to_string(sample_period));
  }
  for (Eigen::VectorXd* v : {&sum_e2_, &sum_e2_after_, &max_e_, &max_e_after_, &sum_abs_e_, &sum_tau2_,
                             &tv_, &peak_tau_, &last_tau_}) {
    v->setZero(dof);
  }
}

void MetricsAccumulator::add(double t, const Eigen::VectorXd& error, const Eigen::VectorXd& torque) {
  if (error.size() != dof_ || torque.size() != dof_) {
    throw std::invalid_argument("MetricsAccumulator::add: expected " + std::to_string(dof_) +
                                " joints, got error " + std::to_string(error.size()) + ", torque " +
                                std::to_string(torque.size()));
  }
  const Eigen::ArrayXd abs_e = error.array().abs();
  if (n_ == 0) {
    t_first_ = t;
  } else {
    tv_.array() += (torque - last_tau_).array().abs();
  }
  t_last_ = t;
  last_tau_ = torque;
  ++n_;
  sum_e2_.array() += abs_e.square();
  sum_abs_e_.array() += abs_e;
  max_e_ = max_e_.cwiseMax(abs_e.matrix());
  sum_tau2_.array() += torque.array().square();
  peak_tau_ = peak_tau_.cwiseMax(torque.cwiseAbs());
  // A small tolerance so t = 5.000000000001 from accumulated steps still counts as "after 5 s".
  if (t >= window_start_ - 1e-9) {
    ++n_after_;
    sum_e2_after_.array() += abs_e.square();
    max_e_after_ = max_e_after_.cwiseMax(abs_e.matrix());
  }
}

RunMetrics MetricsAccumulator::finish(std::string controller, std::string scenario) const {
  RunMetrics m;
  m.controller = std::move(controller);
  m.scenario = std::move(scenario);
  m.sample_period = sample_period_;
  m.window_start = window_start_;
  m.duration = t_last_ - t_first_;
  m.samples = n_;
  const double n = std::max<long>(n_, 1);
  const double n_after = std::max<long>(n_after_, 1);
  // TV per second of run; a single-sample run has no variation.
  const double tv_time = m.duration > 0 ? m.duration : 1.0;
  for (int i = 0; i < dof_; ++i) {
    JointMetrics j;
    j.rms_error = std::sqrt(sum_e2_[i] / n);
    j.rms_error_after = n_after_ ? std::sqrt(sum_e2_after_[i] / n_after) : 0.0;
    j.max_error = max_e_[i];
    j.max_error_after = max_e_after_[i];
    j.iae = sum_abs_e_[i] * sample_period_;
    j.rms_torque = std::sqrt(sum_tau2_[i] / n);
    j.torque_tv = tv_[i] / tv_time;
    j.peak_torque = peak_tau_[i];
    m.joints.push_back(j);
  }
  return m;
}

}  // namespace adaptarm::metrics
