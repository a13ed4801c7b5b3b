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
/// `work` (n × n) receives the partial factor, transposed (Lᵀ in its upper triangle: the dot
/// products run down contiguous columns).
inline bool positive_definite_shifted(const Eigen::MatrixXd& a, double sign, double shift, Eigen::MatrixXd& work) {
  const Eigen::Index n = a.rows();
  for (Eigen::Index j = 0; j < n; ++j) {
    const double* lj = &work(0, j);
    double pivot = sign * a(j, j) - shift;
    for (Eigen::Index k = 0; k < j; ++k) pivot -= lj[k] * lj[k];
    if (!(pivot > 0)) return false;
    const double root = std::sqrt(pivot);
    work(j, j) = root;
    for (Eigen::Index i = j + 1; i < n; ++i) {
      const double* li = &work(0, i);
      double x = sign * a(i, j);
      for (Eigen::Index k = 0; k < j; ++k) x -= li[k] * lj[k];
      work(j, i) = x / root;
    }
  }
  return true;
}

/// Whether a − low·I and high·I − a are both positive definite: positive_definite_shifted(a, 1,
/// low) && positive_definite_shifted(a, −1, −high), the two factorisations interleaved. Every
/// factor entry comes from the same operations as there (so the answer is the same); the two
/// independent chains of square roots and divisions hide each other's latency. `work_low`,
/// `work_high` (n × n) receive the partial factors as positive_definite_shifted's `work`.
inline bool inside_band(const Eigen::MatrixXd& a, double low, double high, Eigen::MatrixXd& work_low,
                        Eigen::MatrixXd& work_high) {
  const Eigen::Index n = a.rows();
  const double sign_low = 1, shift_low = low, sign_high = -1, shift_high = -high;
  for (Eigen::Index j = 0; j < n; ++j) {
    const double* lj = &work_low(0, j);
    const double* uj = &work_high(0, j);
    double pivot_low = sign_low * a(j, j) - shift_low, pivot_high = sign_high * a(j, j) - shift_high;
    for (Eigen::Index k = 0; k < j; ++k) {
      pivot_low -= lj[k] * lj[k];
      pivot_high -= uj[k] * uj[k];
    }
    if (!(pivot_low > 0) || !(pivot_high > 0)) return false;
    const double root_low = std::sqrt(pivot_low), root_high = std::sqrt(pivot_high);
    work_low(j, j) = root_low;
    work_high(j, j) = root_high;
    for (Eigen::Index i = j + 1; i < n; ++i) {
      const double* li = &work_low(0, i);
      const double* ui = &work_high(0, i);
      double x_low = sign_low * a(i, j), x_high = sign_high * a(i, j);
      for (Eigen::Index k = 0; k < j; ++k) {
        x_low -= li[k] * lj[k];
        x_high -= ui[k] * uj[k];
      }
      work_low(j, i) = x_low / root_low;
      work_high(j, i) = x_high / root_high;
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
    Eigen::Index p = k;  // the first row of the largest |entry| in column k
    double largest = std::abs(work(k, k));
    for (Eigen::Index i = k + 1; i < n; ++i) {
      const double magnitude = std::abs(work(i, k));
      if (magnitude > largest) {
        largest = magnitude;
        p = i;
      }
    }
    if (p != k) {
      for (Eigen::Index c = k; c < n; ++c) std::swap(work(k, c), work(p, c));
      std::swap(x[k], x[p]);
    }
    // The multipliers in column k below the pivot (not read again), then the update column by
    // column: contiguous, and each entry the same a_ic − factor_i·a_kc as row by row.
    const double inverse_pivot = 1 / work(k, k);
    double* factor = &work(0, k);
    for (Eigen::Index i = k + 1; i < n; ++i) factor[i] *= inverse_pivot;
    for (Eigen::Index c = k + 1; c < n; ++c) {
      double* column = &work(0, c);
      const double pivot_row = column[k];
      for (Eigen::Index i = k + 1; i < n; ++i) column[i] -= factor[i] * pivot_row;
    }
    for (Eigen::Index i = k + 1; i < n; ++i) x[i] -= factor[i] * x[k];
  }
  for (Eigen::Index k = n - 1; k >= 0; --k) {
    double sum = x[k];
    for (Eigen::Index c = k + 1; c < n; ++c) sum -= work(k, c) * x[c];
    x[k] = sum / work(k, k);
  }
}

}  // namespace adaptarm::controller::small_dense
