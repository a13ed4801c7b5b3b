// The weight kernels against plain scalar loops written from their documented definitions:
// equal bit for bit, so whichever clone (AVX2 or baseline) a machine picks gives the same run.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "weight_kernels.hpp"

using namespace adaptarm::controller;

namespace {
// Σ_j x_j y_j in the documented order: rows of the full groups of eight into lane j mod 8, the
// rows after them into lanes 8 − r … 7 (row j into lane j − rows + 8), each lane summed in row
// order, then ((l0 + l4) + (l2 + l6)) + ((l1 + l5) + (l3 + l7)).
double reference_dot(const double* x, const double* y, int rows) {
  double lane[8] = {};
  const int full = rows / 8 * 8;
  for (int j = 0; j < rows; ++j) lane[j < full ? j % 8 : j - rows + 8] += x[j] * y[j];
  return ((lane[0] + lane[4]) + (lane[2] + lane[6])) + ((lane[1] + lane[5]) + (lane[3] + lane[7]));
}

std::vector<double> random_vector(std::mt19937& random, int size, double scale = 1) {
  std::uniform_real_distribution<double> uniform(-scale, scale);
  std::vector<double> v(static_cast<std::size_t>(size));
  for (double& x : v) x = uniform(random);
  return v;
}
}  // namespace

TEST(WeightKernels, ColumnSumsFollowTheDocumentedOrderBitForBit) {
  std::mt19937 random(3);
  for (const int rows : {1, 3, 7, 8, 10, 12, 16, 21, 35, 42})
    for (const int cols : {1, 3, 4, 5, 7, 49}) {
      const std::vector<double> w = random_vector(random, rows * cols), h = random_vector(random, rows);
      std::vector<double> dots(static_cast<std::size_t>(cols)), norms(static_cast<std::size_t>(cols));
      kernels::column_dots(w.data(), rows, cols, h.data(), dots.data());
      kernels::column_squared_norms(w.data(), rows, cols, norms.data());
      for (int c = 0; c < cols; ++c) {
        const double* column = w.data() + c * rows;
        EXPECT_EQ(dots[c], reference_dot(column, h.data(), rows)) << rows << "x" << cols << " column " << c;
        EXPECT_EQ(norms[c], reference_dot(column, column, rows)) << rows << "x" << cols << " column " << c;
      }
    }
}

TEST(WeightKernels, RankOneStepIsElementwiseBitForBit) {
  std::mt19937 random(5);
  for (const int rows : {1, 7, 8, 10, 35, 42})
    for (const int cols : {1, 4, 7, 49}) {
      std::vector<double> w = random_vector(random, rows * cols);
      const std::vector<double> h = random_vector(random, rows), step = random_vector(random, cols, 1e-3),
                                scale = random_vector(random, cols);
      std::vector<double> expected = w;
      for (int c = 0; c < cols; ++c)
        for (int j = 0; j < rows; ++j) expected[c * rows + j] = (expected[c * rows + j] + step[c] * h[j]) * scale[c];
      kernels::rank_one_step(w.data(), rows, cols, h.data(), step.data(), scale.data());
      EXPECT_EQ(w, expected) << rows << "x" << cols;
    }
}

// The per-column coefficients: step a = μ g + extra, leakage b = 1/(1 + μ leak), the stepped
// norm b²(‖w‖² + a(2 wᵀh + a‖h‖²)), and the ball's rescale onto bound where that exceeds it.
TEST(WeightKernels, StepCoefficientsApplyLeakageAndBall) {
  std::mt19937 random(9);
  const int cols = 14;
  std::vector<double> gain(cols), bound(cols);
  for (int c = 0; c < cols; ++c) {
    gain[c] = 0.5 + c / 7;                 // runs of equal gains, as per joint
    bound[c] = c % 3 == 0 ? INFINITY : 1;  // some columns unbounded
  }
  const std::vector<double> grad = random_vector(random, cols, 50), extra = random_vector(random, cols, 0.1),
                            projection = random_vector(random, cols);
  std::vector<double> norm2(cols), step(cols), scale(cols);
  for (int c = 0; c < cols; ++c) norm2[c] = 0.5 + 0.1 * c;
  const std::vector<double> norm2_before = norm2;
  const double rate = 2e-3, leak = 3, basis2 = 1.7;
  kernels::step_coefficients(cols, rate, gain.data(), grad.data(), extra.data(), leak, projection.data(), basis2,
                             bound.data(), norm2.data(), step.data(), scale.data());
  int rescaled = 0;
  for (int c = 0; c < cols; ++c) {
    const double mu = rate * gain[c], a = mu * grad[c] + extra[c], b = 1 / (1 + mu * leak);
    EXPECT_EQ(step[c], a);
    const double stepped = b * b * (norm2_before[c] + a * (2 * projection[c] + a * basis2));
    if (stepped > bound[c] * bound[c]) {
      ++rescaled;
      EXPECT_EQ(norm2[c], bound[c] * bound[c]);
      EXPECT_DOUBLE_EQ(scale[c], b * bound[c] / std::sqrt(stepped));
    } else {
      EXPECT_EQ(norm2[c], stepped);
      EXPECT_EQ(scale[c], b);
    }
  }
  EXPECT_GT(rescaled, 0) << "the draw must put some columns outside their ball";
  EXPECT_LT(rescaled, cols);
}
