#pragma once
// Helpers shared by the plant tests: reproducible random states and finite-difference checks.
#include "adaptarm/plant/arm_model.hpp"

#include <Eigen/Core>
#include <random>

namespace adaptarm::plant::test {

/// Uniform random vector in [-range, range]^n from `rng` (fixed seeds keep tests deterministic).
inline Eigen::VectorXd random_vector(std::mt19937_64& rng, int n, double range) {
  std::uniform_real_distribution<double> uniform(-range, range);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = uniform(rng);
  return v;
}

/// Ṁ = dM/dt along q̇ by a central difference of M(q ± ε q̇).
inline Eigen::MatrixXd mass_matrix_rate(const ArmModel& model, ArmData& data, const Eigen::VectorXd& q,
                                        const Eigen::VectorXd& qd, double epsilon) {
  Eigen::MatrixXd plus, minus;
  model.mass_matrix(data, q + epsilon * qd, plus);
  model.mass_matrix(data, q - epsilon * qd, minus);
  return (plus - minus) / (2 * epsilon);
}

/// ∂V/∂q by central differences of potential_energy(): the gravity torque G of a conservative model.
inline Eigen::VectorXd potential_gradient(const ArmModel& model, ArmData& data, const Eigen::VectorXd& q,
                                          double epsilon) {
  Eigen::VectorXd gradient(q.size());
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    Eigen::VectorXd plus = q, minus = q;
    plus[i] += epsilon;
    minus[i] -= epsilon;
    gradient[i] = (model.potential_energy(data, plus) - model.potential_energy(data, minus)) / (2 * epsilon);
  }
  return gradient;
}

}  // namespace adaptarm::plant::test
