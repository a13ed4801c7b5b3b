#pragma once
// Dense tests and solves on the n × n (n ≤ 16) matrices of the M̂ projection, run every step:
// plain loops without Eigen's dynamic-size blocking, allocation-free on sized workspaces.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <utility>

namespace adaptarm::controller::small_dense {

/// Whether sign·a − shift·I (a symmetric; its lower triangle is read) is positive definite:
/// LDLᵀ elimination (Cholesky's pivots squared: no square roots, one division per pivot),
/// stopping at the first pivot that is not > 0 (a NaN pivot counts as not). Right-looking:
/// each pivot's column updates the trailing lower triangle at once, so the chain from one pivot
/// to the next is a division, a multiply and a multiply-subtract. `work` (n × n) receives the
/// partial elimination in its lower triangle.
inline bool positive_definite_shifted(const Eigen::MatrixXd& a, double sign, double shift, Eigen::MatrixXd& work) {
  const Eigen::Index n = a.rows();
  for (Eigen::Index c = 0; c < n; ++c) {
    work(c, c) = sign * a(c, c) - shift;
    for (Eigen::Index r = c + 1; r < n; ++r) work(r, c) = sign * a(r, c);
  }
  for (Eigen::Index j = 0; j < n; ++j) {
    const double pivot = work(j, j);
    if (!(pivot > 0)) return false;
    const double inverse = 1 / pivot;
    const double* __restrict column = &work(0, j);
    for (Eigen::Index c = j + 1; c < n; ++c) {
      const double factor = column[c] * inverse;
      double* __restrict trailing = &work(0, c);  // (another column: no overlap)
      for (Eigen::Index r = c; r < n; ++r) trailing[r] -= factor * column[r];
    }
  }
  return true;
}

/// Whether a − low·I and high·I − a are both positive definite: positive_definite_shifted(a, 1,
/// low) && positive_definite_shifted(a, −1, −high), the two eliminations interleaved. Every
/// entry comes from the same operations as there (so the answer is the same); the two
/// independent chains of divisions hide each other's latency. `work_low`, `work_high` (n × n)
/// receive the partial eliminations as positive_definite_shifted's `work`.
inline bool inside_band(const Eigen::MatrixXd& a, double low, double high, Eigen::MatrixXd& work_low,
                        Eigen::MatrixXd& work_high) {
  const Eigen::Index n = a.rows();
  for (Eigen::Index c = 0; c < n; ++c) {
    work_low(c, c) = a(c, c) - low;  // (= 1·a − low and −1·a − (−high) exactly)
    work_high(c, c) = high - a(c, c);
    for (Eigen::Index r = c + 1; r < n; ++r) {
      work_low(r, c) = a(r, c);
      work_high(r, c) = -a(r, c);
    }
  }
  for (Eigen::Index j = 0; j < n; ++j) {
    const double pivot_low = work_low(j, j), pivot_high = work_high(j, j);
    if (!(pivot_low > 0) || !(pivot_high > 0)) return false;
    const double inverse_low = 1 / pivot_low, inverse_high = 1 / pivot_high;
    const double* __restrict column_low = &work_low(0, j);
    const double* __restrict column_high = &work_high(0, j);
    for (Eigen::Index c = j + 1; c < n; ++c) {
      const double factor_low = column_low[c] * inverse_low, factor_high = column_high[c] * inverse_high;
      double* __restrict trailing_low = &work_low(0, c);  // (other columns, other matrices: no overlap)
      double* __restrict trailing_high = &work_high(0, c);
      for (Eigen::Index r = c; r < n; ++r) {
        trailing_low[r] -= factor_low * column_low[r];
        trailing_high[r] -= factor_high * column_high[r];
      }
    }
  }
  return true;
}

/// x = (a − shift·I)⁻¹ b by Gaussian elimination with partial pivoting, the back substitution
/// multiplying by the pivots' inverses. A singular matrix gives non-finite entries (the caller
/// checks). `work` (n × n) and `x` (n) are overwritten.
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
    // The pivot's inverse takes its place (read again only by the back substitution).
    const double inverse_pivot = work(k, k) = 1 / work(k, k);
    double* __restrict factor = &work(0, k);
    double* __restrict solution = x.data();
    for (Eigen::Index i = k + 1; i < n; ++i) factor[i] *= inverse_pivot;
    for (Eigen::Index c = k + 1; c < n; ++c) {
      double* __restrict column = &work(0, c);  // (another column: no overlap)
      const double pivot_row = column[k];
      for (Eigen::Index i = k + 1; i < n; ++i) column[i] -= factor[i] * pivot_row;
    }
    for (Eigen::Index i = k + 1; i < n; ++i) solution[i] -= factor[i] * solution[k];
  }
  const double* __restrict lu = work.data();
  double* __restrict solution = x.data();
  for (Eigen::Index k = n - 1; k >= 0; --k) {
    double sum = solution[k];
    for (Eigen::Index c = k + 1; c < n; ++c) sum -= lu[k + c * n] * solution[c];
    solution[k] = sum * lu[k + k * n];
  }
}

}  // namespace adaptarm::controller::small_dense
