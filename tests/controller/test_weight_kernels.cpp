// The weight kernels against plain scalar loops written from their documented definitions:
// equal bit for bit, so whichever clone (AVX-512, AVX2 or baseline) a machine picks gives the same
// run. Each clone is called explicitly (weight_kernels_avx512.cpp, weight_kernels_avx2.cpp,
// weight_kernels_baseline.cpp compile the library's source for one ISA each), beside the
// dispatched function the library exports.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "weight_kernels.hpp"

using namespace adaptarm::controller;

// The same four functions, from the one-ISA builds of the library's source (a signature that
// drifts from weight_kernels.hpp fails to link).
#define ADAPTARM_DECLARE_KERNELS(ns)                                                                              \
  namespace adaptarm::controller::ns {                                                                           \
  void column_dots(const double* w, int rows, int cols, const double* h, double* out);                          \
  void rank_one_step(double* w, int rows, int cols, const double* h, const double* step, const double* scale);   \
  void column_squared_norms(const double* w, int rows, int cols, double* out);                                   \
  void step_coefficients(int cols, double rate, const double* gain, const double* grad, const double* extra,     \
                         double leak, const double* projection, double basis2, const double* bound, double* norm2, \
                         double* step, double* scale);                                                           \
  void exp_in_place(double* x, int count);                                                                      \
  }
ADAPTARM_DECLARE_KERNELS(kernels_avx2)
ADAPTARM_DECLARE_KERNELS(kernels_baseline)
ADAPTARM_DECLARE_KERNELS(kernels_avx512)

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

struct Kernels {
  std::string name;
  decltype(&kernels::column_dots) column_dots;
  decltype(&kernels::rank_one_step) rank_one_step;
  decltype(&kernels::column_squared_norms) column_squared_norms;
  decltype(&kernels::step_coefficients) step_coefficients;
};
// (the ctest name shows the parameter: its name, not its bytes)
void PrintTo(const Kernels& k, std::ostream* os) { *os << k.name; }
#define ADAPTARM_KERNELS(ns) \
  Kernels { #ns, &ns::column_dots, &ns::rank_one_step, &ns::column_squared_norms, &ns::step_coefficients }

class WeightKernels : public ::testing::TestWithParam<Kernels> {
 protected:
  void SetUp() override {
    if (GetParam().name == "kernels_avx2" && !__builtin_cpu_supports("avx2")) {
      GTEST_SKIP() << "this CPU has no AVX2: its clone cannot run here";
    }
    if (GetParam().name == "kernels_avx512" && !__builtin_cpu_supports("avx512f")) {
      GTEST_SKIP() << "this CPU has no AVX-512: its clone cannot run here";
    }
  }
  const Kernels& k() const { return GetParam(); }
};
}  // namespace

TEST_P(WeightKernels, ColumnSumsFollowTheDocumentedOrderBitForBit) {
  std::mt19937 random(3);
  for (const int rows : {1, 3, 7, 8, 10, 12, 16, 21, 35, 42})
    for (const int cols : {1, 3, 4, 5, 7, 49}) {
      const std::vector<double> w = random_vector(random, rows * cols), h = random_vector(random, rows);
      std::vector<double> dots(static_cast<std::size_t>(cols)), norms(static_cast<std::size_t>(cols));
      k().column_dots(w.data(), rows, cols, h.data(), dots.data());
      k().column_squared_norms(w.data(), rows, cols, norms.data());
      for (int c = 0; c < cols; ++c) {
        const double* column = w.data() + c * rows;
        EXPECT_EQ(dots[c], reference_dot(column, h.data(), rows)) << k().name << " " << rows << "x" << cols << " column " << c;
        EXPECT_EQ(norms[c], reference_dot(column, column, rows)) << k().name << " " << rows << "x" << cols << " column " << c;
      }
    }
}

TEST_P(WeightKernels, RankOneStepIsElementwiseBitForBit) {
  std::mt19937 random(5);
  for (const int rows : {1, 7, 8, 10, 35, 42})
    for (const int cols : {1, 4, 7, 49}) {
      std::vector<double> w = random_vector(random, rows * cols);
      const std::vector<double> h = random_vector(random, rows), step = random_vector(random, cols, 1e-3),
                                scale = random_vector(random, cols);
      std::vector<double> expected = w;
      for (int c = 0; c < cols; ++c)
        for (int j = 0; j < rows; ++j) expected[c * rows + j] = (expected[c * rows + j] + step[c] * h[j]) * scale[c];
      k().rank_one_step(w.data(), rows, cols, h.data(), step.data(), scale.data());
      EXPECT_EQ(w, expected) << k().name << " " << rows << "x" << cols;
    }
}

// The per-column coefficients: step a = μ g + extra, leakage b = 1/(1 + μ leak), the stepped
// norm b²(‖w‖² + a(2 wᵀh + a‖h‖²)), and the ball's rescale onto bound where that exceeds it.
TEST_P(WeightKernels, StepCoefficientsApplyLeakageAndBall) {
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
  k().step_coefficients(cols, rate, gain.data(), grad.data(), extra.data(), leak, projection.data(), basis2,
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

INSTANTIATE_TEST_SUITE_P(Clones, WeightKernels,
                         ::testing::Values(ADAPTARM_KERNELS(kernels), ADAPTARM_KERNELS(kernels_avx2),
                                           ADAPTARM_KERNELS(kernels_avx512), ADAPTARM_KERNELS(kernels_baseline)),
                         [](const auto& param_info) { return param_info.param.name; });

// A vector clone against the baseline one on a larger draw, beside the references above: the same
// bits from every kernel, the reduction order included.
void expect_baseline_bits(const Kernels& clone) {
  SCOPED_TRACE(clone.name);
  std::mt19937 random(11);
  for (const int rows : {5, 8, 13, 64, 130})
    for (const int cols : {1, 6, 49}) {
      const std::vector<double> w = random_vector(random, rows * cols), h = random_vector(random, rows),
                                step = random_vector(random, cols, 1e-3), scale = random_vector(random, cols);
      std::vector<double> dots_a(cols), dots_b(cols), norms_a(cols), norms_b(cols);
      clone.column_dots(w.data(), rows, cols, h.data(), dots_a.data());
      kernels_baseline::column_dots(w.data(), rows, cols, h.data(), dots_b.data());
      clone.column_squared_norms(w.data(), rows, cols, norms_a.data());
      kernels_baseline::column_squared_norms(w.data(), rows, cols, norms_b.data());
      EXPECT_EQ(dots_a, dots_b) << rows << "x" << cols;
      EXPECT_EQ(norms_a, norms_b) << rows << "x" << cols;
      std::vector<double> stepped_a = w, stepped_b = w;
      clone.rank_one_step(stepped_a.data(), rows, cols, h.data(), step.data(), scale.data());
      kernels_baseline::rank_one_step(stepped_b.data(), rows, cols, h.data(), step.data(), scale.data());
      EXPECT_EQ(stepped_a, stepped_b) << rows << "x" << cols;
    }
  // The coefficients four columns per pass (the vector lanes) and in the scalar tail, each
  // clone against the scalar definition: every column count from 1 to 13.
  for (int cols = 1; cols <= 13; ++cols) {
    std::vector<double> gain(cols), bound(cols), norm2(cols);
    for (int c = 0; c < cols; ++c) {
      gain[c] = 0.3 + 0.1 * (c % 4);
      bound[c] = c % 3 == 0 ? INFINITY : 0.8;
      norm2[c] = 0.2 + 0.05 * c;
    }
    const std::vector<double> grad = random_vector(random, cols, 50), extra = random_vector(random, cols, 0.1),
                              projection = random_vector(random, cols);
    for (const bool with_extra : {false, true}) {
      std::vector<double> norm2_a = norm2, norm2_b = norm2, step_a(cols), step_b(cols), scale_a(cols), scale_b(cols);
      const double* extra_step = with_extra ? extra.data() : nullptr;
      clone.step_coefficients(cols, 2e-3, gain.data(), grad.data(), extra_step, 3, projection.data(), 1.7,
                              bound.data(), norm2_a.data(), step_a.data(), scale_a.data());
      kernels_baseline::step_coefficients(cols, 2e-3, gain.data(), grad.data(), extra_step, 3, projection.data(), 1.7,
                                          bound.data(), norm2_b.data(), step_b.data(), scale_b.data());
      EXPECT_EQ(step_a, step_b) << cols;
      EXPECT_EQ(scale_a, scale_b) << cols;
      EXPECT_EQ(norm2_a, norm2_b) << cols;
      for (int c = 0; c < cols; ++c) {
        const double mu = 2e-3 * gain[c], a = with_extra ? mu * grad[c] + extra[c] : mu * grad[c];
        EXPECT_EQ(step_a[c], a) << cols << " " << c;
      }
    }
  }
}

TEST(WeightKernelClones, Avx2AndBaselineGiveTheSameBits) {
  if (!__builtin_cpu_supports("avx2")) GTEST_SKIP() << "this CPU has no AVX2: its clone cannot run here";
  expect_baseline_bits(ADAPTARM_KERNELS(kernels_avx2));
}

TEST(WeightKernelClones, Avx512AndBaselineGiveTheSameBits) {
  if (!__builtin_cpu_supports("avx512f")) GTEST_SKIP() << "this CPU has no AVX-512: its clone cannot run here";
  expect_baseline_bits(ADAPTARM_KERNELS(kernels_avx512));
}

// The Gaussian layers' exponential: Eigen's packet exp (this test is built, as the library, without
// -march, so Eigen's array exp here is its SSE2 packet path), the same bits in every clone, over
// the layers' arguments (−u²/2, uδ), both ends of the range (overflow, subnormal results,
// underflow to 0), ±0, ±inf and NaN; every count 1 … 17 for the lanes past the eights and fours.
TEST(WeightKernelClones, ExpIsEigensPacketExpInEveryClone) {
  std::mt19937 random(13);
  std::uniform_real_distribution<double> layer(-60, 12), wide(-760, 760);
  std::vector<double> x;
  for (int i = 0; i < 4000; ++i) x.push_back(i % 2 ? layer(random) : wide(random));
  const double inf = std::numeric_limits<double>::infinity();
  for (const double v : {0.0, -0.0, inf, -inf, std::numeric_limits<double>::quiet_NaN(), 709.78, 709.79, -708.5,
                         -709.79, -744.0, -746.0, 1e-300, -1e-300, 0.5, -0.5, 1.0, -1.0})
    x.push_back(v);
  if (x.size() % 2) x.push_back(0.25);  // even and aligned: Eigen takes every element through its packets
  Eigen::VectorXd eigen_in = Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(x.size()));
  const Eigen::VectorXd expected = eigen_in.array().exp().matrix();
  const auto same_bits = [](double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; };
  std::vector<void (*)(double*, int)> clones = {&kernels::exp_in_place, &kernels_baseline::exp_in_place};
  if (__builtin_cpu_supports("avx2")) clones.push_back(&kernels_avx2::exp_in_place);
  if (__builtin_cpu_supports("avx512f")) clones.push_back(&kernels_avx512::exp_in_place);
  for (const auto exp_clone : clones) {
    std::vector<double> y = x;
    exp_clone(y.data(), static_cast<int>(y.size()));
    int differ = 0;
    for (std::size_t i = 0; i < x.size(); ++i)
      if (!same_bits(y[i], expected[static_cast<Eigen::Index>(i)])) {
        if (++differ <= 5) ADD_FAILURE() << "exp(" << x[i] << ") = " << y[i] << ", Eigen " << expected[static_cast<Eigen::Index>(i)];
      }
    EXPECT_EQ(differ, 0);
    for (int count = 1; count <= 17; ++count) {  // the lanes past the eights and fours: each value on its own
      std::vector<double> part(x.end() - 17, x.end() - 17 + count);
      exp_clone(part.data(), count);
      for (int i = 0; i < count; ++i)
        EXPECT_TRUE(same_bits(part[i], expected[static_cast<Eigen::Index>(x.size()) - 17 + i])) << count << " " << i;
    }
  }
}
