#pragma once
// Dense tests and solves on the n × n (n ≤ 16) matrices of the M̂ projection, run every step:
// plain loops without Eigen's dynamic-size blocking, allocation-free on sized workspaces.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <utility>

namespace adaptarm::controller::small_dense {

/// Whether sign·a − shift·I (a symmetric; its lower triangle is read) is positive definite:
/// Cholesky, stopping at the first pivot that is not > 0 (a NaN pivot counts as not).
/// `work` (n × n) receives the partial factor.
inline bool positive_definite_shifted(const Eigen::MatrixXd& a, double sign, double shift, Eigen::MatrixXd& work) {
  const Eigen::Index n = a.rows();
  for (Eigen::Index j = 0; j < n; ++j) {
    double pivot = sign * a(j, j) - shift;
    for (Eigen::Index k = 0; k < j; ++k) pivot -= work(j, k) * work(j, k);
    if (!(pivot > 0)) return false;
    const double root = std::sqrt(pivot);
    work(j, j) = root;
    for (Eigen::Index i = j + 1; i < n; ++i) {
      double x = sign * a(i, j);
      for (Eigen::Index k = 0; k < j; ++k) x -= work(i, k) * work(j, k);
      work(i, j) = x / root;
    }
  }
  return true;
}

/// x = (a − shift·I)⁻¹ b by Gaussian elimination with partial pivoting. A singular matrix gives
/// non-finite entries (the caller checks). `work` (n × n) and `x` (n) are overwritten.
inline void solve_shifted(const Eigen::MatrixXd& a, double shift, const Eigen::VectorXd& b, Eigen::MatrixXd& work,
                          Eigen::VectorXd& x) {
  const Eigen::Index n = a.rows();
  work = a;
  work.diagonal().array() -= shift;
  x = b;
  for (Eigen::Index k = 0; k < n; ++k) {
    Eigen::Index p = k;
    for (Eigen::Index i = k + 1; i < n; ++i)
      if (std::abs(work(i, k)) > std::abs(work(p, k))) p = i;
    if (p != k) {
      for (Eigen::Index c = k; c < n; ++c) std::swap(work(k, c), work(p, c));
      std::swap(x[k], x[p]);
    }
    const double inverse_pivot = 1 / work(k, k);
    for (Eigen::Index i = k + 1; i < n; ++i) {
      const double factor = work(i, k) * inverse_pivot;
      for (Eigen::Index c = k + 1; c < n; ++c) work(i, c) -= factor * work(k, c);
      x[i] -= factor * x[k];
    }
  }
  for (Eigen::Index k = n - 1; k >= 0; --k) {
    double sum = x[k];
    for (Eigen::Index c = k + 1; c < n; ++c) sum -= work(k, c) * x[c];
    x[k] = sum / work(k, k);
  }
}

}  // namespace adaptarm::controller::small_dense
