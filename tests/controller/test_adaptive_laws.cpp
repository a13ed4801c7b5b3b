// The adaptation laws' numerics: implicit leakage, anti-windup, the structured estimator's
// projection (docs/control-law.md, "Stable adaptive-law numerics" and "Structured RBF-SMC").
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>
#include <utility>

#include "adaptarm/controller/controller.hpp"
#include "adaptarm/controller/estimators.hpp"

using namespace adaptarm::controller;

namespace {

FrameConfig plain_frame(int n) {
  FrameConfig frame;
  frame.lambda = {5.0};
  frame.K = {20.0};
  frame.Ks = {1.0};
  frame.dead_zone = false;
  frame.effort_limit.assign(static_cast<size_t>(n), 1e9);
  return frame;
}

// Constant inputs, so s, the basis and the regressor are the same at every step.
struct ConstantCase {
  Eigen::VectorXd q, qd;
  Reference ref;
  explicit ConstantCase(int n) : q(Eigen::VectorXd::LinSpaced(n, 0.2, -0.3)), qd(Eigen::VectorXd::Constant(n, 0.1)), ref(n) {
    ref.q = Eigen::VectorXd::LinSpaced(n, 3.0, -2.0);  // e large: s = ė + 5e of several rad/s
    ref.qd.setConstant(0.5);
    ref.qdd.setConstant(-1.0);
  }
};

}  // namespace

// dt·Φ·k·‖s‖ ≈ 1e4 per step: the explicit factor 1 − dt Φ k‖s‖ would multiply the weights by
// −1e4 each step. The implicit step must converge to the continuous law's own equilibrium
// Ŵ[:, c] = h g_c/(k‖s‖) (where Φ(h g − k‖s‖Ŵ) = 0), whatever Φ, without a sign flip.
TEST(ImplicitLeakage, StableAndAtTheContinuousEquilibriumForHugeStep) {
  const int n = 2;
  for (const char* type : {"rbf_global", "rbf_smc", "wavelet"}) {
    ControllerConfig config;
    config.type = type;
    config.frame = plain_frame(n);
    config.rbf_global.gain = config.wavelet.gain = 1e3;
    config.rbf_global.leakage = config.wavelet.leakage = 1e3;
    config.wavelet.translation_rate = config.wavelet.dilation_rate = 0;  // a fixed basis
    auto& rbf = config.rbf_structured;
    rbf.gain_mass = rbf.gain_coriolis = rbf.gain_gravity = rbf.gain_friction = rbf.gain_coulomb = 1e3;
    rbf.leakage = 1e3;
    auto controller = make_controller(config, n);
    ConstantCase c(n);
    Eigen::VectorXd tau(n);
    double step_figure = 0;
    for (int k = 0; k < 200; ++k) {
      ASSERT_EQ(controller->step(0, c.q, c.qd, c.ref, 1e-3, tau), StepStatus::Ok) << type;
      step_figure = 1e-3 * 1e3 * 1e3 * controller->telemetry().s.norm();
    }
    ASSERT_GT(step_figure, 1e3) << type << ": the case must exercise dt·Φ·k·‖s‖ ≫ 1";
    const Eigen::VectorXd s = controller->telemetry().s;
    // Gravity set (structured) or the per-joint set: regressor g = s, so Ŵ[:, i] = h s_i/(k‖s‖).
    const int set = std::string(type) == "rbf_smc" ? RbfStructured::kGravity : 0;
    const Eigen::MatrixXd& w = controller->estimator().weight_set(set).weights;
    for (int i = 0; i < n; ++i) {
      Eigen::VectorXd h;
      if (std::string(type) == "rbf_smc") {
        const auto& rbf_smc = dynamic_cast<const RbfStructured&>(controller->estimator());
        rbf_smc.layer(RbfStructured::kGravity).evaluate(c.q, h);
      } else if (std::string(type) == "rbf_global") {
        const auto& global = dynamic_cast<const RbfGlobal&>(controller->estimator());
        Eigen::VectorXd z(5);
        z << c.ref.q[i] - c.q[i], c.ref.qd[i] - c.qd[i], c.ref.q[i], c.ref.qd[i], c.ref.qdd[i];
        global.layer().evaluate(z, h);
      } else {
        const auto& wn = dynamic_cast<const WaveletNetwork&>(controller->estimator());
        wn.layer(i).evaluate(Eigen::Vector2d(c.q[i], c.qd[i]), h);
      }
      const Eigen::VectorXd expected = h * s[i] / (1e3 * s.norm());
      EXPECT_LT((w.col(i) - expected).norm(), 1e-9 * (1 + expected.norm())) << type << " joint " << i;
    }
  }
}

// σ-modification (AF): the same with a constant leak σ, equilibrium θ[:, i] = ξ s_i/σ.
TEST(ImplicitLeakage, SigmaModificationConvergesForHugeStep) {
  const int n = 2;
  ControllerConfig config;
  config.type = "adaptive_fuzzy";
  config.frame = plain_frame(n);
  config.fuzzy.gain = 1e4;
  config.fuzzy.leakage = 1e3;  // dt Γ σ = 1e4
  auto controller = make_controller(config, n);
  ConstantCase c(n);
  Eigen::VectorXd tau(n);
  for (int k = 0; k < 50; ++k) ASSERT_EQ(controller->step(0, c.q, c.qd, c.ref, 1e-3, tau), StepStatus::Ok);
  const auto& af = dynamic_cast<const AdaptiveFuzzy&>(controller->estimator());
  const Eigen::VectorXd s = controller->telemetry().s;
  for (int i = 0; i < n; ++i) {
    const Eigen::VectorXd expected = af.basis().col(i) * s[i] / 1e3;
    EXPECT_LT((af.weight_set(0).weights.col(i) - expected).norm(), 1e-9 * (1 + expected.norm()));
  }
}

// Anti-windup: a joint clamped at its limit while s pushes further does not adapt; one whose s
// pulls back from the limit does.
TEST(AntiWindup, NoAdaptationGrowthWhileClamped) {
  const int n = 2;
  ControllerConfig config;
  config.type = "rbf_global";
  config.frame = plain_frame(n);
  config.frame.effort_limit = {1.0};
  config.rbf_global.gain = 0.1;
  auto controller = make_controller(config, n);
  ConstantCase c(n);
  c.ref.q << 1.0, -1.0;  // s_1 > 0, s_2 < 0: τ = K s ≈ ±100 N·m, clamped at ±1
  c.q.setZero();
  c.qd.setZero();
  c.ref.qd.setZero();
  c.ref.qdd.setZero();
  Eigen::VectorXd tau(n);
  ASSERT_EQ(controller->step(0, c.q, c.qd, c.ref, 1e-3, tau), StepStatus::Ok);
  EXPECT_EQ(tau, Eigen::Vector2d(1.0, -1.0));
  EXPECT_EQ(controller->estimator().weight_set(0).weights.norm(), 0.0) << "both joints push into their limit";

  // f̂_1 made large and positive, s_1 < 0: τ_1 still clamped at +1 but adaptation lowers f̂_1.
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(controller->estimator().weight_set(0).weights.rows(), n);
  w.col(0).setConstant(1e3);
  controller->estimator().set_weights(0, w);
  c.ref.q << -0.01, -1.0;
  ASSERT_EQ(controller->step(0, c.q, c.qd, c.ref, 1e-3, tau), StepStatus::Ok);
  ASSERT_EQ(tau[0], 1.0);
  ASSERT_LT(controller->telemetry().s[0], 0.0);
  EXPECT_LT(controller->estimator().weight_set(0).weights.col(0).sum(), w.col(0).sum());
  EXPECT_EQ(controller->estimator().weight_set(0).weights.col(1).norm(), 0.0);
}

namespace {
// A 3-joint arm's figures: inertias over two decades (a shoulder and a wrist), a band [0.4, 1.6].
ArmScales synthetic_arm(int n) {
  ArmScales a;
  a.lightest_inertia = Eigen::VectorXd::LinSpaced(n, 2.0, 0.02);
  a.effective_inertia = 0.8 * a.lightest_inertia;
  a.position_centre = Eigen::VectorXd::Zero(n);
  a.position_range = Eigen::VectorXd::Constant(n, 2.0);
  a.velocity_range = Eigen::VectorXd::Constant(n, 3.0);
  a.normalised_mass_min = 0.4;
  a.normalised_mass_max = 1.6;
  a.mass_element_max = a.lightest_inertia * a.lightest_inertia.transpose();
  a.mass_element_max = a.mass_element_max.cwiseSqrt();
  a.coriolis_element_max = a.mass_element_max;
  a.gravity_max = Eigen::VectorXd::Constant(n, 30.0);
  a.friction_max = Eigen::VectorXd::Constant(n, 1.0);
  return a;
}
}  // namespace

// The projection computed independently: a cold eigen-solve of the raw M̂ = Ŵ_Mᵀ h_M(q̄) at q,
// q̄ = q/range (centre 0), eigenvalues of D^{-1/2} sym(M̂) D^{-1/2} clamped to the band.
Eigen::MatrixXd cold_projection(const RbfStructured& estimator, const ArmScales& arm, const Eigen::VectorXd& q) {
  const Eigen::Index n = q.size();
  const Eigen::VectorXd scale = estimator.mass_band_scale();
  Eigen::VectorXd h;
  estimator.layer(RbfStructured::kMass).evaluate(q.cwiseQuotient(arm.position_range), h);
  const Eigen::VectorXd raw = estimator.weight_set(RbfStructured::kMass).weights.transpose() * h;
  Eigen::MatrixXd expected(n, n);
  for (Eigen::Index r = 0; r < n; ++r)
    for (Eigen::Index c = 0; c < n; ++c)
      expected(r, c) = raw[RbfStructured::mass_column(static_cast<int>(n), static_cast<int>(r), static_cast<int>(c))] * scale[r] * scale[c];
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> cold(expected);
  expected = cold.eigenvectors() *
             cold.eigenvalues().cwiseMax(estimator.mass_band_low()).cwiseMin(estimator.mass_band_high()).asDiagonal() *
             cold.eigenvectors().transpose();
  return scale.cwiseInverse().asDiagonal() * expected * scale.cwiseInverse().asDiagonal();
}

// Adversarial signals: s_k q̈_r,l > 0 (the chatter rectification that drove M̂ up without bound)
// and random large s, q̈_r, at a gain far above any tuned value. The M̂ used in f̂ must stay
// symmetric with D^{-1/2} M̂ D^{-1/2} inside the band, and every weight column inside its ball.
// n = 2 runs the closed-form 2 × 2 projection, n = 3 the Cholesky tests and the eigen-solve.
class AdversarialProjection : public ::testing::TestWithParam<int> {};

TEST_P(AdversarialProjection, MassEstimateStaysSpdAndBoundedUnderAdversarialSignals) {
  const int n = GetParam();
  const ArmScales arm = synthetic_arm(n);
  RbfStructuredConfig config;
  config.gain_mass = config.gain_coriolis = config.gain_gravity = config.gain_friction = config.gain_coulomb = 1e6;
  config.leakage = 0;
  config.normalisation = 0;  // the raw, unnormalised law: the worst case for the projection
  RbfStructured estimator(n, config, arm);
  const double low = estimator.mass_band_low(), high = estimator.mass_band_high();
  ASSERT_NEAR(low, 0.4 / config.mass_bound_margin, 1e-12);
  ASSERT_NEAR(high, 1.6 * config.mass_bound_margin, 1e-12);
  const Eigen::VectorXd scale = estimator.mass_band_scale();

  std::mt19937 random(7);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  FrameSignals signals(n);
  Eigen::VectorXd f_hat(n);
  double worst_low = INFINITY, worst_high = 0;
  for (int k = 0; k < 2000; ++k) {
    for (int i = 0; i < n; ++i) {
      signals.q[i] = 2.5 * uniform(random);
      signals.qd[i] = 4 * uniform(random);
      signals.qdd_r[i] = 200 * uniform(random);
      signals.qd_r[i] = 10 * uniform(random);
      // First half: s aligned with q̈_r (rectified chatter); second half: random.
      signals.s[i] = k < 1000 ? 0.5 * signals.qdd_r[i] : 50 * uniform(random);
    }
    signals.s_adapt = signals.s;
    const Eigen::MatrixXd expected = cold_projection(estimator, arm, signals.q);
    estimator.estimate(signals, f_hat);
    ASSERT_TRUE(f_hat.allFinite());
    const Eigen::MatrixXd& m = estimator.mass_estimate();
    ASSERT_LT((m - m.transpose()).norm(), 1e-9 * (1 + m.norm()));
    ASSERT_LT((m - expected).norm(), 1e-9 * expected.norm()) << "step " << k;
    const Eigen::MatrixXd scaled = scale.asDiagonal() * m * scale.asDiagonal();
    const Eigen::VectorXd eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(scaled).eigenvalues();
    worst_low = std::min(worst_low, eig.minCoeff());
    worst_high = std::max(worst_high, eig.maxCoeff());
    estimator.adapt(signals, 1e-3);
    for (int p = 0; p < estimator.weight_set_count(); ++p) {
      const WeightSet& set = estimator.weight_set(p);
      for (Eigen::Index col = 0; col < set.weights.cols(); ++col)
        ASSERT_LE(set.weights.col(col).norm(), set.column_bound[col] * (1 + 1e-12)) << set.name << col;
      // The incrementally kept column norms (ball test, telemetry) track the weights.
      const Eigen::VectorXd exact = set.weights.colwise().squaredNorm().transpose();
      ASSERT_LT((set.column_norm2 - exact).cwiseAbs().maxCoeff(), 1e-9 * (1 + exact.maxCoeff())) << set.name;
    }
  }
  EXPECT_GE(worst_low, low * (1 - 1e-9));
  EXPECT_LE(worst_high, high * (1 + 1e-9));
  // The adversary did push: the band's upper edge was reached (else the test proves nothing).
  EXPECT_GT(worst_high, 0.9 * high);
}

INSTANTIATE_TEST_SUITE_P(Joints, AdversarialProjection, ::testing::Values(2, 3));

// M̂ held on the band's lower edge: from mid-band, s = −q̈_r/4 with q̈_r along one joint pushes
// M̂ down step after step, so the projection clamps nearly the same direction again
// and again — the case the Rayleigh-quotient shortcut serves instead of the eigen-solve. Every
// step's M̂ must be inside the band and equal the cold eigen-solve's projection to the
// shortcut's bound (docs/control-law.md, 3.: the clamped eigenvalue η = 1e-12‖Â‖ inside, its
// vector to an angle ‖r‖/gap with ‖r‖ ≤ √ε‖Â‖; 3.1e-10 relative at worst here, so 1e-9), and the
// shortcut must have served most steps (one never taken, or taken wrongly, fails).
TEST(StructuredProjection, SingleEdgeShortcutEqualsTheEigenSolve) {
  const int n = 7;
  const ArmScales arm = synthetic_arm(n);
  RbfStructuredConfig config;
  config.gain_mass = config.gain_coriolis = config.gain_gravity = config.gain_friction = config.gain_coulomb = 0.1;
  config.leakage = 0;
  config.normalisation = 0;
  // The same rate on every row. With s = −q̈_r/4 the symmetric law's step is ΔM̂ = −c(2 q̈_r q̈_rᵀ −
  // diag(q̈_r²)), indefinite for a general q̈_r; along one joint j it is −c q̈_j² e_j e_jᵀ, a push
  // down only. M̂ coupled (tridiagonal) and h_M(q) moving, so the clamped direction is not e_j and
  // turns from step to step.
  config.scale_by_inertia = false;
  RbfStructured estimator(n, config, arm);
  FrameSignals signals(n);
  signals.q = Eigen::VectorXd::LinSpaced(n, -0.6, 0.6);  // constant: one basis h_M
  Eigen::VectorXd h;
  estimator.layer(RbfStructured::kMass).evaluate(signals.q.cwiseQuotient(arm.position_range), h);
  Eigen::MatrixXd mass_weights = Eigen::MatrixXd::Zero(h.size(), RbfStructured::mass_columns(n));
  const double middle = 0.5 * (estimator.mass_band_low() + estimator.mass_band_high());
  for (int k = 0; k < n; ++k) {
    mass_weights.col(RbfStructured::mass_column(n, k, k)) = h * (middle * arm.lightest_inertia[k] / h.squaredNorm());
    if (k + 1 < n)
      mass_weights.col(RbfStructured::mass_column(n, k, k + 1)) =
          h * (0.3 * middle * std::sqrt(arm.lightest_inertia[k] * arm.lightest_inertia[k + 1]) / h.squaredNorm());
  }
  estimator.set_weights(RbfStructured::kMass, mass_weights);
  Eigen::VectorXd f_hat(n);
  for (int k = 0; k < 3000; ++k) {
    for (int i = 0; i < n; ++i) {
      signals.q[i] = 0.2 * i - 0.6 + 0.1 * std::sin(1e-3 * k + i);
      signals.qdd_r[i] = i == 3 ? 10 + 5 * std::sin(3e-3 * k) : 0.0;
      signals.s[i] = -0.25 * signals.qdd_r[i];
    }
    signals.s_adapt = signals.s;
    const Eigen::MatrixXd expected = cold_projection(estimator, arm, signals.q);
    estimator.estimate(signals, f_hat);
    const Eigen::MatrixXd& m = estimator.mass_estimate();
    ASSERT_LT((m - expected).norm(), 1e-9 * expected.norm()) << "step " << k;
    const Eigen::VectorXd& scale = estimator.mass_band_scale();
    const Eigen::VectorXd eig =
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(scale.asDiagonal() * m * scale.asDiagonal()).eigenvalues();
    ASSERT_GE(eig.minCoeff(), estimator.mass_band_low() * (1 - 1e-12)) << "step " << k;
    ASSERT_LE(eig.maxCoeff(), estimator.mass_band_high() * (1 + 1e-12)) << "step " << k;
    estimator.adapt(signals, 1e-3);
  }
  const RbfStructured::ProjectionCounts& counts = estimator.projection_counts();
  EXPECT_EQ(counts.inside + counts.uniform + counts.single_edge + counts.eigen_solve, 3000);
  EXPECT_GT(counts.single_edge, 1000);
  EXPECT_GT(counts.eigen_solve, 0);
}

// The projection's weight change is part of the adaptation step: estimate() alone (a frozen
// adaptation) leaves the weights as they are, and the next adapt() — here with s = 0, so no
// gradient and no leakage — makes the raw network output the projected M̂ at that q.
TEST(StructuredProjection, WeightCorrectionComesWithTheAdaptationStep) {
  const int n = 3;
  const ArmScales arm = synthetic_arm(n);
  RbfStructuredConfig config;
  config.leakage = 0;
  RbfStructured estimator(n, config, arm);
  FrameSignals signals(n);
  signals.q << 0.3, -0.2, 0.5;
  Eigen::VectorXd h;
  estimator.layer(RbfStructured::kMass).evaluate(signals.q.cwiseQuotient(arm.position_range), h);
  Eigen::MatrixXd mass_weights = Eigen::MatrixXd::Zero(h.size(), RbfStructured::mass_columns(n));
  for (int k = 0; k < n; ++k)  // M̂ = 3·high·D: every eigenvalue above the band
    mass_weights.col(RbfStructured::mass_column(n, k, k)) = h * (3 * estimator.mass_band_high() * arm.lightest_inertia[k] / h.squaredNorm());
  estimator.set_weights(RbfStructured::kMass, mass_weights);
  Eigen::VectorXd f_hat(n);
  for (int k = 0; k < 3; ++k) estimator.estimate(signals, f_hat);
  EXPECT_EQ(estimator.weight_set(RbfStructured::kMass).weights, mass_weights) << "estimate() alone moved the weights";
  const Eigen::MatrixXd projected = estimator.mass_estimate();
  EXPECT_LT((projected - cold_projection(estimator, arm, signals.q)).norm(), 1e-12 * projected.norm());
  ASSERT_GT((projected - 3 * estimator.mass_band_high() * Eigen::MatrixXd(arm.lightest_inertia.asDiagonal())).norm(),
            0.1 * projected.norm()) << "the case must clamp";
  signals.s.setZero();
  signals.s_adapt.setZero();
  estimator.adapt(signals, 1e-3);
  const Eigen::VectorXd raw = estimator.weight_set(RbfStructured::kMass).weights.transpose() * h;
  for (int k = 0; k < n; ++k)
    for (int l = 0; l < n; ++l)
      EXPECT_NEAR(raw[RbfStructured::mass_column(n, k, l)], projected(k, l), 1e-12 * projected.norm()) << k << l;
}

// The column norms the laws keep incrementally (ball test, telemetry ‖Ŵ‖ and V) follow the
// weights through leakage, the M̂ projection's weight correction and the balls, past several
// exact refreshes.
TEST(StructuredProjection, KeptColumnNormsTrackTheWeights) {
  const int n = 7;
  RbfStructuredConfig config;
  config.gain_mass = config.gain_coriolis = config.gain_gravity = config.gain_friction = config.gain_coulomb = 2e4;
  config.leakage = 0.3;
  RbfStructured estimator(n, config, synthetic_arm(n));
  std::mt19937 random(11);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  FrameSignals signals(n);
  Eigen::VectorXd f_hat(n);
  for (int k = 0; k < 3 * Estimator::kNormRefreshSteps + 17; ++k) {
    for (int i = 0; i < n; ++i) {
      signals.q[i] = 2 * uniform(random);
      signals.qd[i] = 3 * uniform(random);
      signals.qdd_r[i] = 50 * uniform(random);
      signals.qd_r[i] = 5 * uniform(random);
      signals.s[i] = 2 * uniform(random);
    }
    signals.s_adapt = signals.s;
    estimator.estimate(signals, f_hat);
    estimator.adapt(signals, 1e-3);
    for (int p = 0; p < estimator.weight_set_count(); ++p) {
      const WeightSet& set = estimator.weight_set(p);
      const Eigen::VectorXd exact = set.weights.colwise().squaredNorm().transpose();
      ASSERT_LT((set.column_norm2 - exact).cwiseAbs().maxCoeff(), 1e-9 * (1e-12 + exact.maxCoeff()))
          << set.name << " step " << k;
      ASSERT_NEAR(estimator.weight_norm(p), set.weights.norm(), 1e-9 * set.weights.norm());
    }
  }
}

// Per-row inertia scaling: row k of every set adapts with Φ·m_k, so from the same s a joint of
// inertia m_k moves f̂_k by the same acceleration m_k·a (the same adaptation speed).
TEST(StructuredScaling, RowGainsFollowTheJointInertia) {
  const int n = 3;
  const ArmScales arm = synthetic_arm(n);
  RbfStructuredConfig config;
  config.normalisation = 0;
  RbfStructured estimator(n, config, arm);
  for (int p = 0; p < estimator.weight_set_count(); ++p) {
    const WeightSet& set = estimator.weight_set(p);
    if (p == RbfStructured::kMass) {  // M̂_kl = M̂_lk drives rows k and l: the lighter joint's
      for (int k = 0; k < n; ++k)
        for (int l = k; l < n; ++l)
          EXPECT_DOUBLE_EQ(set.column_gain[RbfStructured::mass_column(n, k, l)],
                           std::min(arm.effective_inertia[k], arm.effective_inertia[l])) << k << l;
      continue;
    }
    const int per_row = static_cast<int>(set.weights.cols()) / n;
    for (Eigen::Index col = 0; col < set.weights.cols(); ++col)
      EXPECT_DOUBLE_EQ(set.column_gain[col], arm.effective_inertia[col / per_row]) << set.name << col;
  }
}
