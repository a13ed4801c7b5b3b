#pragma once
// Dense tests and solves on the n × n (n ≤ 16) matrices of the M̂ projection, run every step:
// plain loops without Eigen's dynamic-size blocking, allocation-free on sized workspaces.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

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

/// x = (a − shift·I)⁻¹ b for a symmetric a (its lower triangle is read) by LDLᵀ without
/// pivoting: half the work of an LU with partial pivoting and no pivot search. Made for the
/// Rayleigh quotient iteration, where a − ρI is semidefinite but for its one near-zero eigenvalue
/// (ρ next to the extreme eigenvalue it follows): its leading blocks stay away from singular
/// unless that eigenvector lies in them, and a solve gone inaccurate shows in the next residual
/// (the caller checks it and falls back). A zero pivot gives non-finite entries (the caller checks).
/// `work` (n × n) receives L below the diagonal and D⁻¹ on it; `x` (n) is overwritten.
inline void solve_symmetric_shifted(const Eigen::MatrixXd& a, double shift, const Eigen::VectorXd& b,
                                    Eigen::MatrixXd& work, Eigen::VectorXd& x) {
  const Eigen::Index n = a.rows();
  for (Eigen::Index c = 0; c < n; ++c) {
    double* __restrict column = &work(0, c);
    const double* __restrict source = &a(0, c);
    column[c] = source[c] - shift;
    for (Eigen::Index r = c + 1; r < n; ++r) column[r] = source[r];
  }
  for (Eigen::Index j = 0; j < n; ++j) {  // right-looking, as positive_definite_shifted
    double* __restrict column = &work(0, j);
    const double inverse = column[j] = 1 / column[j];
    for (Eigen::Index c = j + 1; c < n; ++c) {
      const double factor = column[c] * inverse;
      double* __restrict trailing = &work(0, c);  // (another column: no overlap)
      for (Eigen::Index r = c; r < n; ++r) trailing[r] -= factor * column[r];
    }
    for (Eigen::Index r = j + 1; r < n; ++r) column[r] *= inverse;  // L's column j
  }
  const double* __restrict factors = work.data();
  double* __restrict solution = x.data();
  for (Eigen::Index i = 0; i < n; ++i) solution[i] = b[i];
  for (Eigen::Index j = 0; j < n; ++j)  // L y = b, by columns
    for (Eigen::Index i = j + 1; i < n; ++i) solution[i] -= factors[i + j * n] * solution[j];
  for (Eigen::Index k = n - 1; k >= 0; --k) {  // Lᵀ x = D⁻¹ y
    double sum = solution[k] * factors[k + k * n];
    for (Eigen::Index c = k + 1; c < n; ++c) sum -= factors[c + k * n] * solution[c];
    solution[k] = sum;
  }
}

}  // namespace adaptarm::controller::small_dense
