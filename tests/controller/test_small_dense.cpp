// The M̂ projection's dense kernels (controller/src/small_dense.hpp): the band test against the
// eigenvalues, and against the two LDLᵀ tests one after the other (the same operations
// interleaved); the shifted symmetric solve against its residual.

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "small_dense.hpp"

using namespace adaptarm::controller;

namespace {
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

// The Rayleigh quotient iteration's solve: from the lower triangle alone, (a − σI) x = b to a
// backward error of rounding, for shifts anywhere and next to an extreme eigenvalue (the
// iteration's: there x points along that eigenvalue's eigenvector).
TEST(SmallDense, SolveSymmetricShiftedSolvesFromTheLowerTriangle) {
  std::mt19937 random(22);
  std::normal_distribution<double> normal;
  int near_extreme = 0;
  for (const int n : {1, 2, 3, 5, 7, 9, 16})
    for (int draw_index = 0; draw_index < 100; ++draw_index) {
      const Eigen::MatrixXd a = draw(random, n, 0.8);
      Eigen::MatrixXd lower = a.triangularView<Eigen::Lower>();  // the matrix the solve reads
      lower.triangularView<Eigen::StrictlyUpper>() = lower.transpose().triangularView<Eigen::StrictlyUpper>();
      const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(lower);
      const Eigen::VectorXd b = Eigen::VectorXd::NullaryExpr(n, [&] { return normal(random); });
      const bool extreme = draw_index % 2 == 0;
      const double shift = extreme ? (draw_index % 4 == 0 ? eigen.eigenvalues()[0] - 1e-9 : eigen.eigenvalues()[n - 1] + 1e-9)
                                   : 0.3 * normal(random);
      Eigen::MatrixXd work(n, n);
      Eigen::VectorXd x(n);
      small_dense::solve_symmetric_shifted(a, shift, b, work, x);
      ASSERT_TRUE(x.allFinite()) << n << " " << draw_index;
      const Eigen::MatrixXd shifted = lower - shift * Eigen::MatrixXd::Identity(n, n);
      EXPECT_LE((shifted * x - b).norm(), 1e-12 * (shifted.norm() * x.norm() + b.norm())) << n << " " << draw_index;
      if (extreme) {
        const Eigen::VectorXd v = eigen.eigenvectors().col(draw_index % 4 == 0 ? 0 : n - 1);
        EXPECT_GT(std::abs(v.dot(x)) / x.norm(), 1 - 1e-6) << n << " " << draw_index;
        ++near_extreme;
      }
    }
  EXPECT_GT(near_extreme, 300);
}
