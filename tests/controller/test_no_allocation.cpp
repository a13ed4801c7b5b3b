// Compiled with EIGEN_RUNTIME_NO_MALLOC (and assertions on), like the controller sources of this
// executable: any Eigen heap allocation under a NoEigenMalloc aborts the test.
#include <gtest/gtest.h>

#include <cmath>

#include "adaptarm/controller/controller.hpp"
#include "adaptarm/controller/estimators.hpp"
#include "adaptarm/plant/two_link_paper_arm.hpp"
#include "eigen_no_malloc.hpp"

using namespace adaptarm::controller;
using adaptarm::testing::NoEigenMalloc;

TEST(NoAllocationGuard, DetectsAnAllocation) { adaptarm::testing::expect_guard_aborts_an_allocation(); }

class NoAllocation : public ::testing::TestWithParam<std::tuple<const char*, int>> {};

TEST_P(NoAllocation, StepDoesNotAllocate) {
  const auto [type, n] = GetParam();
  ControllerConfig config;
  config.type = type;
  config.frame.lambda = {5.0};
  config.frame.K = {20.0};
  config.frame.Ks = {1.0};
  config.frame.effort_limit = {0.5};  // the anti-windup branch too
  config.rbf_structured.adapt_centres = true;  // cover the gradient laws too
  config.rbf_structured.normalisation = 1.0;
  // An arm whose band the zero initial M̂ lies below: the projection's clamp path runs.
  config.arm.lightest_inertia = config.arm.effective_inertia = Eigen::VectorXd::LinSpaced(n, 1.0, 0.01);
  config.arm.position_centre = Eigen::VectorXd::Zero(n);
  config.arm.position_range = config.arm.velocity_range = Eigen::VectorXd::Ones(n);
  config.arm.normalised_mass_min = 0.5;
  config.arm.normalised_mass_max = 2.0;
  config.arm.mass_element_max = config.arm.coriolis_element_max = Eigen::MatrixXd::Ones(n, n);
  config.arm.gravity_max = config.arm.friction_max = Eigen::VectorXd::Ones(n);
  auto controller = make_controller(config, n);
  Reference ref(n);
  ref.q.setConstant(0.2);
  Eigen::VectorXd q = Eigen::VectorXd::Constant(n, 0.1), qd = Eigen::VectorXd::Constant(n, -0.3);
  Eigen::VectorXd tau(n);
  StepStatus status = StepStatus::Ok;
  {
    const NoEigenMalloc guard;
    for (int k = 0; k < 3 && status == StepStatus::Ok; ++k) status = controller->step(1e-3 * k, q, qd, ref, 1e-3, tau);
  }
  EXPECT_EQ(status, StepStatus::Ok);

  // Constant initial weights: M̂ ∝ 11ᵀ (one large eigenvalue, the others 0) straddles the band
  // on n ≥ 2, so the warm-started eigen-solve runs.
  config.rbf_structured.initial_weight = 1.0;
  controller = make_controller(config, n);
  {
    const NoEigenMalloc guard;
    for (int k = 0; k < 3 && status == StepStatus::Ok; ++k) status = controller->step(1e-3 * k, q, qd, ref, 1e-3, tau);
  }
  EXPECT_EQ(status, StepStatus::Ok);
}

INSTANTIATE_TEST_SUITE_P(Controllers, NoAllocation,
                         ::testing::Combine(::testing::Values("rbf_smc", "rbf_global", "adaptive_fuzzy",
                                                              "wavelet", "pd_robust"),
                                            ::testing::Values(1, 2, 7)));

// frame.gravity_feedforward: the nominal G(q) of every step goes into the preallocated buffer
// (the model's own gravity() is checked allocation-free in test_plant_no_malloc).
TEST(NoAllocation, StepWithTheGravityFeedforward) {
  const auto arm = std::make_shared<const adaptarm::plant::TwoLinkPaperArm>(adaptarm::plant::TwoLinkParams{});
  for (const char* type : {"rbf_smc", "rbf_global", "adaptive_fuzzy", "wavelet", "pd_robust"}) {
    ControllerConfig config;
    config.type = type;
    config.frame.lambda = {5.0};
    config.frame.K = {20.0};
    config.frame.Ks = {1.0};
    config.frame.start_blend = 1.0;
    config.frame.gravity_feedforward = true;
    auto controller = make_controller(config, 2, arm);
    Reference ref(2);
    ref.q.setConstant(0.2);
    Eigen::VectorXd q = Eigen::VectorXd::Constant(2, 0.1), qd = Eigen::VectorXd::Constant(2, -0.3), tau(2);
    StepStatus status = StepStatus::Ok;
    {
      const NoEigenMalloc guard;
      for (int k = 0; k < 3 && status == StepStatus::Ok; ++k) status = controller->step(1e-3 * k, q, qd, ref, 1e-3, tau);
    }
    EXPECT_EQ(status, StepStatus::Ok) << type;
  }
}

// M̂ held on the band's lower edge (as in StructuredProjection.SingleEdgeShortcutEqualsTheEigenSolve:
// from mid-band, s = −q̈_r/4 along a fixed direction pushes it down every step): the first clamp's
// eigen-solve and the Rayleigh-quotient shortcut after it both run under the guard.
TEST(NoAllocation, MassProjectionOnTheBandEdge) {
  const int n = 7;
  ArmScales arm;
  arm.lightest_inertia = Eigen::VectorXd::LinSpaced(n, 2.0, 0.02);
  arm.effective_inertia = 0.8 * arm.lightest_inertia;
  arm.position_centre = Eigen::VectorXd::Zero(n);
  arm.position_range = arm.velocity_range = Eigen::VectorXd::Ones(n);
  arm.normalised_mass_min = 0.4;
  arm.normalised_mass_max = 1.6;
  RbfStructuredConfig config;
  config.gain_mass = config.gain_coriolis = config.gain_gravity = config.gain_friction = config.gain_coulomb = 0.1;
  config.normalisation = 0;
  config.scale_by_inertia = false;
  config.weight_bound_margin = 0;  // no element bounds in this ArmScales
  RbfStructured estimator(n, config, arm);
  FrameSignals signals(n);
  signals.q = Eigen::VectorXd::LinSpaced(n, -0.6, 0.6);
  Eigen::VectorXd h;
  estimator.layer(RbfStructured::kMass).evaluate(signals.q, h);
  Eigen::MatrixXd mass_weights = Eigen::MatrixXd::Zero(h.size(), RbfStructured::mass_columns(n));
  const double middle = 0.5 * (estimator.mass_band_low() + estimator.mass_band_high());
  for (int k = 0; k < n; ++k) mass_weights.col(RbfStructured::mass_column(n, k, k)) = h * (middle * arm.lightest_inertia[k] / h.squaredNorm());
  estimator.set_weights(RbfStructured::kMass, mass_weights);
  Eigen::VectorXd f_hat(n);
  {
    const NoEigenMalloc guard;
    for (int k = 0; k < 300; ++k) {
      for (int i = 0; i < n; ++i) {
        signals.qdd_r[i] = (10 + 5 * std::sin(3e-3 * k)) * (1 + 0.3 * std::sin(0.9 * i));
        signals.s[i] = signals.s_adapt[i] = -0.25 * signals.qdd_r[i];
      }
      estimator.estimate(signals, f_hat);
      estimator.adapt(signals, 1e-3);
    }
  }
  EXPECT_GT(estimator.projection_counts().single_edge, 0);
  EXPECT_GT(estimator.projection_counts().eigen_solve, 0);
}
