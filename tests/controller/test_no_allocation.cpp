// Compiled with EIGEN_RUNTIME_NO_MALLOC (and assertions on), like the controller sources of this
// executable: any Eigen heap allocation under a NoEigenMalloc aborts the test.
#include <gtest/gtest.h>

#include "adaptarm/controller/controller.hpp"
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
