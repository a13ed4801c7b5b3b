#include "adaptarm/plant/simulator.hpp"

#include "adaptarm/detail/validation.hpp"

#include <cassert>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace adaptarm::plant {

namespace {
// Relative tolerance under which period / substep counts as a whole number (header contract).
constexpr double kWholeMultipleTolerance = 1e-9;

const ArmModel& checked(const std::shared_ptr<const ArmModel>& model) {
  if (!model) throw std::invalid_argument("ArmSimulator model: must not be null");
  return *model;
}
}  // namespace

double substep_for_rate(double fastest_rate, double period) {
  detail::require_positive("control period", period);
  detail::require(std::isfinite(fastest_rate) && fastest_rate >= 0, "fastest mode rate", fastest_rate,
                  "must be finite and >= 0");
  // k ≥ period·ω / kSubstepRate; the 1e-9 keeps a ratio that is a whole number in exact
  // arithmetic (e.g. 10 sub-steps of 0.1 ms) from rounding up to the next one.
  const double needed = period * fastest_rate / kSubstepRate;
  const double count = std::max(1.0, std::ceil(needed * (1 - 1e-9)));
  return period / count;
}

ArmSimulator::ArmSimulator(std::shared_ptr<const ArmModel> model, FrictionModel friction,
                           SimulatorOptions options)
    : model_(std::move(model)),
      data_(checked(model_).make_data()),
      friction_(std::move(friction)),
      options_(options),
      disturbances_(model_->dof()) {
  const int n = model_->dof();
  detail::require(friction_.joints().empty() || friction_.joints().size() == std::size_t(n),
                  "ArmSimulator friction.size", static_cast<double>(friction_.joints().size()),
                  "must be 0 or the arm's dof");
  detail::require_positive("SimulatorOptions.substep", options_.substep);

  mass_.setZero(n, n);
  scratch_matrix_.setZero(n, n);
  for (Eigen::VectorXd* v : {&q_, &qd_, &qdd_, &tau_held_, &rhs_, &cqd_, &gravity_,
                             &friction_torque_, &disturbance_, &inverse_pivot_, &k1q_, &k1v_, &k2q_, &k2v_, &k3q_,
                             &k3v_, &k4q_, &k4v_, &q_stage_, &qd_stage_, &scratch_vector_}) {
    v->setZero(n);
  }
  reset(q_, qd_, 0);
}

void ArmSimulator::reset(const Eigen::VectorXd& q0, const Eigen::VectorXd& qd0, double t0) {
  const int n = model_->dof();
  detail::require(q0.size() == n, "reset q0.size", static_cast<double>(q0.size()),
                  "must equal the arm's dof");
  detail::require(qd0.size() == n, "reset qd0.size", static_cast<double>(qd0.size()),
                  "must equal the arm's dof");
  detail::require(q0.allFinite(), "reset q0", q0.sum(), "must be finite");
  detail::require(qd0.allFinite(), "reset qd0", qd0.sum(), "must be finite");
  detail::require(std::isfinite(t0), "reset t0", t0, "must be finite");
  q_ = q0;
  qd_ = qd0;
  t_ = t0;
  tau_held_.setZero();
  acceleration(t_, q_, qd_, tau_held_, qdd_);
  terms_at_state_ = true;
}

void ArmSimulator::evaluate_terms(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  model_->dynamics_terms(data_, q, qd, mass_, cqd_, gravity_);
  friction_.evaluate(qd, friction_torque_);
  disturbances_.evaluate(t, disturbance_);
  if (mass_.rows() != 2) factor_mass();
}

void ArmSimulator::factor_mass() {
  // Cholesky–Banachiewicz in place (lower triangle), with plain loops: Eigen's dynamic-size LLT
  // costs more in blocking and bookkeeping than its arithmetic at n ≤ 16 (docs/performance.md).
  const Eigen::Index n = mass_.rows();
  for (Eigen::Index j = 0; j < n; ++j) {
    double pivot = mass_(j, j);
    for (Eigen::Index k = 0; k < j; ++k) pivot -= mass_(j, k) * mass_(j, k);
    // M is positive definite (the URDF loader checks it at q = 0): a pivot ≤ 0 is a broken
    // state, whose NaNs the plant's state check catches.
    const double root = std::sqrt(pivot);
    mass_(j, j) = root;
    inverse_pivot_[j] = 1.0 / root;
    for (Eigen::Index i = j + 1; i < n; ++i) {
      double x = mass_(i, j);
      for (Eigen::Index k = 0; k < j; ++k) x -= mass_(i, k) * mass_(j, k);
      mass_(i, j) = x * inverse_pivot_[j];
    }
  }
}

void ArmSimulator::solve_acceleration(const Eigen::VectorXd& tau, Eigen::VectorXd& qdd) {
  rhs_ = tau - disturbance_ - cqd_ - gravity_ - friction_torque_;
  qdd = rhs_;
  const Eigen::Index n = mass_.rows();
  if (n == 2) {
    // Two joints (the paper's arm): Cramer's rule on the SPD 2×2 M is exact enough (M is well
    // conditioned, det > 0) and several times cheaper than a Cholesky, which dominates the
    // in-process sim's cost (SPEC §10 real-time factor).
    const double det = mass_(0, 0) * mass_(1, 1) - mass_(0, 1) * mass_(1, 0);
    qdd[0] = (mass_(1, 1) * rhs_[0] - mass_(0, 1) * rhs_[1]) / det;
    qdd[1] = (mass_(0, 0) * rhs_[1] - mass_(1, 0) * rhs_[0]) / det;
    return;
  }
  for (Eigen::Index i = 0; i < n; ++i) {  // L y = rhs
    double x = qdd[i];
    for (Eigen::Index k = 0; k < i; ++k) x -= mass_(i, k) * qdd[k];
    qdd[i] = x * inverse_pivot_[i];
  }
  for (Eigen::Index i = n - 1; i >= 0; --i) {  // Lᵀ q̈ = y
    double x = qdd[i];
    for (Eigen::Index k = i + 1; k < n; ++k) x -= mass_(k, i) * qdd[k];
    qdd[i] = x * inverse_pivot_[i];
  }
}

void ArmSimulator::acceleration(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                const Eigen::VectorXd& tau, Eigen::VectorXd& qdd) {
  evaluate_terms(t, q, qd);
  solve_acceleration(tau, qdd);
}

void ArmSimulator::rk4_substep(double h, const Eigen::VectorXd& tau) {
  // State x = (q, q̇), ẋ = (q̇, q̈(t, q, q̇, τ)); the k*q_ are velocity slopes, k*v_ accelerations.
  k1q_ = qd_;
  // The arm's terms at (t, q, q̇) are those of step()'s closing q̈ (or reset's, set_payload's):
  // only τ differs, and the disturbances, which an event may have changed between the steps.
  if (terms_at_state_) {
    disturbances_.evaluate(t_, disturbance_);
    solve_acceleration(tau, k1v_);
  } else {
    acceleration(t_, q_, qd_, tau, k1v_);
  }
  terms_at_state_ = false;

  q_stage_ = q_ + 0.5 * h * k1q_;
  qd_stage_ = qd_ + 0.5 * h * k1v_;
  k2q_ = qd_stage_;
  acceleration(t_ + 0.5 * h, q_stage_, qd_stage_, tau, k2v_);

  q_stage_ = q_ + 0.5 * h * k2q_;
  qd_stage_ = qd_ + 0.5 * h * k2v_;
  k3q_ = qd_stage_;
  acceleration(t_ + 0.5 * h, q_stage_, qd_stage_, tau, k3v_);

  q_stage_ = q_ + h * k3q_;
  qd_stage_ = qd_ + h * k3v_;
  k4q_ = qd_stage_;
  acceleration(t_ + h, q_stage_, qd_stage_, tau, k4v_);
  terms_at_state_ = false;

  q_ += (h / 6.0) * (k1q_ + 2.0 * k2q_ + 2.0 * k3q_ + k4q_);
  qd_ += (h / 6.0) * (k1v_ + 2.0 * k2v_ + 2.0 * k3v_ + k4v_);
  t_ += h;
}

void ArmSimulator::step(const Eigen::VectorXd& tau, double period) {
  assert(tau.size() == model_->dof());
  assert(period > 0);
  tau_held_ = tau;
  const double t_end = t_ + period;
  const double ratio = period / options_.substep;
  const double whole = std::round(ratio);
  if (whole >= 1 && std::abs(ratio - whole) <= kWholeMultipleTolerance * ratio) {
    const int count = static_cast<int>(whole);
    const double h = period / count;
    for (int i = 0; i < count; ++i) rk4_substep(h, tau_held_);
  } else {
    const int full = static_cast<int>(std::floor(ratio));
    for (int i = 0; i < full; ++i) rk4_substep(options_.substep, tau_held_);
    rk4_substep(period - full * options_.substep, tau_held_);
  }
  t_ = t_end;  // the sub-step sum may differ from period in the last bits
  acceleration(t_, q_, qd_, tau_held_, qdd_);
  terms_at_state_ = true;  // the next step's first stage reuses them
}

void ArmSimulator::set_payload(int link, double mass_kg) {
  model_->set_payload(data_, link, mass_kg);
  acceleration(t_, q_, qd_, tau_held_, qdd_);
  terms_at_state_ = true;
}

double ArmSimulator::energy() const {
  return model_->kinetic_energy(data_, q_, qd_, scratch_matrix_) + model_->potential_energy(data_, q_);
}

void ArmSimulator::read_truth(PlantTruth& truth) const {
  truth.energy = model_->kinetic_energy(data_, q_, qd_, scratch_matrix_) + model_->potential_energy(data_, q_);
  truth.mass_norm = scratch_matrix_.norm();  // kinetic_energy() left M(q) in the workspace
  model_->coriolis_matrix(data_, q_, qd_, scratch_matrix_);
  truth.coriolis_norm = scratch_matrix_.norm();
  model_->gravity(data_, q_, scratch_vector_);
  truth.gravity_norm = scratch_vector_.norm();
  disturbances_.evaluate(t_, truth.disturbance);
  friction_.evaluate(qd_, truth.friction);
}

}  // namespace adaptarm::plant
