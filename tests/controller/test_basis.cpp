#include <gtest/gtest.h>

#include "adaptarm/controller/basis.hpp"
#include "adaptarm/controller/estimators.hpp"

using namespace adaptarm::controller;

namespace {
// Central differences with h = 1e-6 on functions with O(1) second derivatives: truncation
// O(h²) ≈ 1e-12, rounding O(ε/h) ≈ 1e-10. A 1e-7 bound is far above both and far below the
// O(0.1–1) error of a wrong gradient formula (e.g. a missing factor d or sign).
constexpr double kStep = 1e-6, kTolerance = 1e-7;

GaussianLayer sample_layer() {
  Eigen::MatrixXd centres(3, 4);
  centres << -1, 0, 0.5, 1,  //
      0.2, -0.3, 0, 0.8,     //
      1, 0.1, -0.6, 0;
  return GaussianLayer(centres, Eigen::Vector4d(0.5, 0.8, 1.2, 0.7));
}

double gaussian_output(const GaussianLayer& layer, const Eigen::VectorXd& x, const Eigen::VectorXd& a) {
  Eigen::VectorXd h;
  layer.evaluate(x, h);
  return a.dot(h);
}
}  // namespace

TEST(GaussianLayer, MatchesPaperEquation1) {
  const GaussianLayer layer(Eigen::MatrixXd::Constant(2, 1, 0.5), Eigen::VectorXd::Constant(1, 2.0));
  Eigen::VectorXd h;
  layer.evaluate(Eigen::Vector2d(1.5, -0.5), h);
  EXPECT_DOUBLE_EQ(h[0], std::exp(-2.0 / (2 * 4.0)));
}

TEST(GaussianLayer, CentreAndWidthGradientsMatchFiniteDifferences) {
  const GaussianLayer layer = sample_layer();
  const Eigen::Vector3d x(0.3, -0.1, 0.4);
  const Eigen::Vector4d a(1.5, -2.0, 0.7, 3.0);
  Eigen::VectorXd h, d_widths;
  Eigen::MatrixXd d_centres;
  layer.evaluate(x, h);
  layer.output_gradient(x, h, a, d_centres, d_widths);
  for (int j = 0; j < layer.nodes(); ++j) {
    for (int k = 0; k < layer.inputs(); ++k) {
      GaussianLayer plus = layer, minus = layer;
      Eigen::MatrixXd c = layer.centres();
      c(k, j) += kStep;
      plus.set_centres(c);
      c(k, j) -= 2 * kStep;
      minus.set_centres(c);
      EXPECT_NEAR((gaussian_output(plus, x, a) - gaussian_output(minus, x, a)) / (2 * kStep), d_centres(k, j), kTolerance);
    }
    GaussianLayer plus = layer, minus = layer;
    Eigen::VectorXd d = layer.widths();
    d[j] += kStep;
    plus.set_widths(d);
    d[j] -= 2 * kStep;
    minus.set_widths(d);
    EXPECT_NEAR((gaussian_output(plus, x, a) - gaussian_output(minus, x, a)) / (2 * kStep), d_widths[j], kTolerance);
  }
}

TEST(GaussianLayer, ProjectionKeepsWidthsAndCentresInBounds) {
  GaussianLayer layer = sample_layer();
  const Eigen::MatrixXd push = Eigen::MatrixXd::Constant(3, 4, 1e6);
  layer.apply_gradient(push, Eigen::Vector4d::Constant(-1e6), 1, 1, 1, 0.2, Eigen::Vector3d::Constant(-2),
                       Eigen::Vector3d::Constant(2));
  EXPECT_DOUBLE_EQ(layer.widths().minCoeff(), 0.2);
  EXPECT_DOUBLE_EQ(layer.centres().maxCoeff(), 2.0);
}

TEST(WaveletLayer, MexicanHatDerivativeMatchesFiniteDifferences) {
  for (double z : {-2.0, -0.4, 0.0, 0.9, 3.0})
    EXPECT_NEAR((mexican_hat(z + kStep) - mexican_hat(z - kStep)) / (2 * kStep), mexican_hat_derivative(z), kTolerance);
}

TEST(WaveletLayer, TranslationAndDilationGradientsMatchFiniteDifferences) {
  Eigen::MatrixXd t(2, 3), d(2, 3);
  t << -1, 0, 0.6, 0.4, -0.2, 1;
  d << 1, 0.7, 1.3, 0.9, 1.1, 0.5;
  const WaveletLayer layer(t, d);
  const Eigen::Vector2d x(0.2, 0.35);
  const Eigen::Vector3d a(2.0, -1.0, 0.5);
  Eigen::MatrixXd dt, dd;
  layer.output_gradient(x, a, dt, dd);
  auto output = [&](const WaveletLayer& l) {
    Eigen::VectorXd psi;
    l.evaluate(x, psi);
    return a.dot(psi);
  };
  for (int j = 0; j < 3; ++j)
    for (int k = 0; k < 2; ++k) {
      WaveletLayer plus = layer, minus = layer;
      Eigen::MatrixXd shifted = t;
      shifted(k, j) += kStep;
      plus.set_translations(shifted);
      shifted(k, j) -= 2 * kStep;
      minus.set_translations(shifted);
      EXPECT_NEAR((output(plus) - output(minus)) / (2 * kStep), dt(k, j), kTolerance);
      Eigen::MatrixXd scaled = d;
      scaled(k, j) += kStep;
      plus = layer;
      plus.set_dilations(scaled);
      scaled(k, j) -= 2 * kStep;
      minus = layer;
      minus.set_dilations(scaled);
      EXPECT_NEAR((output(plus) - output(minus)) / (2 * kStep), dd(k, j), kTolerance);
    }
}

TEST(CentreLayout, DiagonalGridAndListShapes) {
  CentreLayout layout;  // 5 levels
  EXPECT_EQ(build_centres(layout, 3, "x").cols(), 5);
  layout.kind = CentreLayout::Kind::Grid;
  const Eigen::MatrixXd grid = build_centres(layout, 2, "x");
  ASSERT_EQ(grid.cols(), 25);
  EXPECT_DOUBLE_EQ(grid(0, 1), -0.5);  // first input varies fastest
  EXPECT_DOUBLE_EQ(grid(1, 5), -0.5);
  layout.kind = CentreLayout::Kind::List;
  layout.centres = {{0, 1}, {2, 3}, {4, 5}};
  EXPECT_DOUBLE_EQ(build_centres(layout, 2, "x")(1, 2), 5.0);
  EXPECT_THROW(build_centres(layout, 3, "x"), std::invalid_argument);  // rows of size 2
}

TEST(CentreLayout, RejectsOversizedGridAndBadWidths) {
  CentreLayout layout;
  layout.kind = CentreLayout::Kind::Grid;
  EXPECT_THROW(build_centres(layout, 14, "rbf_structured.coriolis"), std::invalid_argument);  // 5^14 nodes
  layout.widths = {1, 2};
  EXPECT_THROW(build_widths(layout, 5, "x"), std::invalid_argument);
  layout.widths = {-0.1};
  try {
    build_widths(layout, 5, "rbf_structured.mass");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rbf_structured.mass.widths[0] = -0.1"), std::string::npos) << e.what();
  }
}

TEST(AdaptiveFuzzy, NormalisedBasisSumsToOne) {
  AdaptiveFuzzy fuzzy(2, FuzzyConfig{});
  ASSERT_EQ(fuzzy.rules(), 25);  // 5 memberships × 2 inputs
  FrameSignals x(2);
  Eigen::VectorXd f_hat(2);
  for (double q : {-3.0, -0.4, 0.0, 0.77, 5.0}) {
    x.q << q, -q;
    x.qd << 0.5 * q, 2.0;
    fuzzy.estimate(x, f_hat);
    for (int i = 0; i < 2; ++i) {
      EXPECT_NEAR(fuzzy.basis().col(i).sum(), 1.0, 1e-12);  // 25 terms of O(1): rounding ≈ 1e-15
      EXPECT_GE(fuzzy.basis().col(i).minCoeff(), 0.0);
    }
  }
}

// The per-input layouts evaluate by runs (two exponentials per input, the rest by products);
// each unit must still equal paper eq 1 node by node, also far out on an axis where the
// recurrence would form 0·∞ and falls back to the direct formula.
TEST(GaussianLayer, PerInputRunsEqualTheDirectFormula) {
  for (const auto& [levels, width] : {std::pair{std::vector<double>{-1.0, -0.5, 0.0, 0.5, 1.0}, 0.5},
                                      std::pair{std::vector<double>{-1.0, 0.0, 1.0}, 0.7}}) {
    CentreLayout layout{CentreLayout::Kind::PerInput, levels, {}, {width}};
    const int inputs = 7;
    Eigen::MatrixXd centres = build_centres(layout, inputs, "layer");
    const int m = static_cast<int>(centres.cols());
    const GaussianLayer layer(centres, build_widths(layout, m, "layer"), build_axes(layout, inputs, m));
    ASSERT_TRUE(layer.evaluates_by_runs());
    Eigen::VectorXd x(inputs), h;
    x << -1.3, -0.2, 0.05, 0.7, 2.5, 40.0, -1e6;  // the last two: far out (0·∞ without the fallback)
    layer.evaluate(x, h);
    for (int j = 0; j < m; ++j) {
      const int axis = j / static_cast<int>(levels.size());
      const double d = x[axis] - centres(axis, j);
      const double expected = std::exp(-d * d / (2 * width * width));
      ASSERT_TRUE(std::isfinite(h[j])) << j;
      EXPECT_NEAR(h[j], expected, 1e-14 * expected + 1e-300) << "node " << j;
    }
  }
  // Unequal spacing or mixed widths: no runs, the direct formula.
  CentreLayout uneven{CentreLayout::Kind::PerInput, {-1.0, 0.0, 0.5}, {}, {0.5}};
  const Eigen::MatrixXd centres = build_centres(uneven, 2, "layer");
  EXPECT_FALSE(GaussianLayer(centres, build_widths(uneven, 6, "layer"), build_axes(uneven, 2, 6)).evaluates_by_runs());
  EXPECT_FALSE(sample_layer().evaluates_by_runs());
}
