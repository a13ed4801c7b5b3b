// The M̂ projection's dense kernels (controller/src/small_dense.hpp): the band test against the
// eigenvalues, and against the two LDLᵀ tests one after the other (the same operations
// interleaved); the LU solve against row-by-row elimination, bit for bit.

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <utility>

#include "small_dense.hpp"

using namespace adaptarm::controller;

namespace {
// Gaussian elimination with partial pivoting, rows updated one by one (the solve's earlier form),
// the back substitution by the pivots' inverses.
Eigen::VectorXd row_by_row_solve(const Eigen::MatrixXd& a, double shift, const Eigen::VectorXd& b) {
  const Eigen::Index n = a.rows();
  Eigen::MatrixXd work = a;
  work.diagonal().array() -= shift;
  Eigen::VectorXd x = b;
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
    x[k] = sum * (1 / work(k, k));
  }
  return x;
}

// A symmetric n × n matrix with eigenvalues spread around 1 and entries that are not exactly
// symmetric in the last bits (as the projection's Â + δ v vᵀ): the lower triangle is what is read.
Eigen::MatrixXd draw(std::mt19937& random, int n, double spread) {
  std::normal_distribution<double> normal;
  Eigen::MatrixXd q = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return normal(random); });
  Eigen::MatrixXd a = Eigen::MatrixXd::Identity(n, n) + spread * (q + q.transpose()) / n;
  for (int c = 0; c < n; ++c)
    for (int r = c + 1; r < n; ++r) a(c, r) = std::nextafter(a(r, c), 2.0);
  return a;
}
}  // namespace

TEST(SmallDense, InsideBandIsTheTwoShiftedTests) {
  std::mt19937 random(21);
  int inside = 0, outside = 0;
  for (const int n : {1, 2, 3, 5, 7, 9})
    for (int draw_index = 0; draw_index < 200; ++draw_index) {
      const Eigen::MatrixXd a = draw(random, n, 0.8);
      const double low = 0.2 + 0.2 * (draw_index % 3), high = 1.6 + 0.2 * (draw_index % 4);
      Eigen::MatrixXd work(n, n), work_low(n, n), work_high(n, n);
      const bool expected = small_dense::positive_definite_shifted(a, 1, low, work) &&
                            small_dense::positive_definite_shifted(a, -1, -high, work);
      EXPECT_EQ(small_dense::inside_band(a, low, high, work_low, work_high), expected) << n << " " << draw_index;
      (expected ? inside : outside) += 1;
    }
  EXPECT_GT(inside, 100) << "the draws must cover both answers";
  EXPECT_GT(outside, 100);
}

// Away from the band's edges (by more than the elimination's rounding) the answer is the
// eigenvalues': low < λ_min and λ_max < high. Draws within 1e-9 of an edge are skipped.
TEST(SmallDense, InsideBandAgreesWithTheEigenvalues) {
  std::mt19937 random(23);
  int inside = 0, outside = 0;
  for (const int n : {1, 2, 3, 5, 7, 9, 16})
    for (int draw_index = 0; draw_index < 200; ++draw_index) {
      const Eigen::MatrixXd a = draw(random, n, 0.8);
      const double low = 0.2 + 0.2 * (draw_index % 3), high = 1.6 + 0.2 * (draw_index % 4);
      Eigen::MatrixXd lower = a.triangularView<Eigen::Lower>();
      lower.triangularView<Eigen::StrictlyUpper>() = lower.transpose().triangularView<Eigen::StrictlyUpper>();
      const Eigen::VectorXd eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(lower).eigenvalues();
      if (std::abs(eig.minCoeff() - low) < 1e-9 || std::abs(eig.maxCoeff() - high) < 1e-9) continue;
      const bool expected = eig.minCoeff() > low && eig.maxCoeff() < high;
      Eigen::MatrixXd work_low(n, n), work_high(n, n);
      EXPECT_EQ(small_dense::inside_band(a, low, high, work_low, work_high), expected) << n << " " << draw_index;
      (expected ? inside : outside) += 1;
    }
  EXPECT_GT(inside, 100) << "the draws must cover both answers";
  EXPECT_GT(outside, 100);
}

TEST(SmallDense, SolveShiftedIsRowByRowEliminationBitForBit) {
  std::mt19937 random(22);
  std::normal_distribution<double> normal;
  for (const int n : {1, 2, 3, 5, 7, 9})
    for (int draw_index = 0; draw_index < 100; ++draw_index) {
      const Eigen::MatrixXd a = draw(random, n, 2.0);  // indefinite: the pivot rows move
      const Eigen::VectorXd b = Eigen::VectorXd::NullaryExpr(n, [&] { return normal(random); });
      const double shift = 0.3 * normal(random);
      Eigen::MatrixXd work(n, n);
      Eigen::VectorXd x(n);
      small_dense::solve_shifted(a, shift, b, work, x);
      const Eigen::VectorXd expected = row_by_row_solve(a, shift, b);
      EXPECT_EQ(std::memcmp(x.data(), expected.data(), sizeof(double) * n), 0) << n << " " << draw_index;
    }
}
