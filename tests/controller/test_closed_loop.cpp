#include <gtest/gtest.h>

#include "adaptarm/controller/estimators.hpp"
#include "adaptarm/plant/simulator.hpp"
#include "paper_case.hpp"

using namespace adaptarm;
using namespace adaptarm::controller;

namespace {
std::unique_ptr<Controller> paper_controller(const std::string& type) {
  static const auto arm = std::make_shared<const plant::TwoLinkPaperArm>(plant::TwoLinkParams{});
  plant::JointFriction coulomb;
  coulomb.coulomb = 0.5;
  static const plant::FrictionModel friction = plant::FrictionModel::uniform(2, coulomb);
  ControllerConfig config;
  config.type = type;
  study::use_paper_settings(config);  // as config/runs/paper_*.yaml
  return make_controller(config, 2, arm, &friction);
}
}  // namespace

TEST(ClosedLoop, ComputedTorqueWithExactModelTracksToNearZero) {
  auto controller = paper_controller("computed_torque");
  study::PaperCase disturbance_free;
  disturbance_free.paper_disturbance = false;
  const auto result = study::run_paper_case(*controller, disturbance_free);
  ASSERT_TRUE(result.completed);
  // f̃ = 0 and T_d = 0, so s decays like e^{−(K/M)t} and e like e^{−λt}: from e(0) = 0.1 rad the
  // continuous-time error after 5 s is < 1e-10 rad. What remains is the 1 ms zero-order hold:
  // τ lags f by about τ̇·dt/2 ≈ (60 N·m·0.5 rad/s)·0.5 ms = 0.015 N·m, i.e. s ≈ 0.015/K and
  // e ≈ s/λ ≈ 1.5e-4 rad at worst. Bound 2e-4 rad; the unmodelled T_d = 0.5 sin t alone gives
  // 1.7e-3 rad (measured), so a missing or wrong model term fails this.
  EXPECT_LT(result.rms_error[0], 2e-4);
  EXPECT_LT(result.rms_error[1], 2e-4);
}

TEST(ClosedLoop, RbfSmcFromZeroWeightsIsBoundedAndConverges) {
  auto controller = paper_controller("rbf_smc");
  const auto result = study::run_paper_case(*controller, study::PaperCase{});
  ASSERT_TRUE(result.completed);
  ASSERT_EQ(result.window_rms_error.size(), 10u);
  // Bounded signals: G alone needs ~60 N·m; 1000 N·m / 10 rad/s are an order of magnitude above
  // the measured peaks (≈ 210 N·m, < 1 rad/s) and far below a diverging loop.
  EXPECT_LT(result.max_abs_torque, 1000.0);
  EXPECT_LT(result.max_abs_velocity, 10.0);
  // Learning: the last two 1 s windows are at least 10× better than the first (e(0) = 0.1 rad
  // dominates window 0); PD + robust alone plateaus near 0.5 rad, i.e. no improvement.
  const auto& w = result.window_rms_error;
  EXPECT_LT(std::max(w[8], w[9]), 0.1 * w[0]);
  EXPECT_LT(w[9], w[4]);  // still improving after the transient
  // And it beats the floor by a factor > 10 (PD+robust: ≈ 0.5 rad RMS on joint 1).
  auto floor = paper_controller("pd_robust");
  const auto floor_result = study::run_paper_case(*floor, study::PaperCase{});
  EXPECT_LT(result.rms_error[0], 0.1 * floor_result.rms_error[0]);
}

namespace {
// An arm whose f is exactly representable by RbfStructured: constant M (so C = 0 and
// Ṁ − 2C = 0), G(q) = W_G*ᵀ h_G(q) on the estimator's own gravity layer, no friction, no T_d.
class RepresentableArm final : public plant::ArmModel {
 public:
  RepresentableArm(Eigen::MatrixXd mass, GaussianLayer layer, Eigen::MatrixXd gravity_weights)
      : mass_(std::move(mass)), layer_(std::move(layer)), weights_(std::move(gravity_weights)),
        limits_(plant::JointLimits::unbounded(static_cast<int>(mass_.rows()))) {}
  int dof() const override { return static_cast<int>(mass_.rows()); }
  void mass_matrix(plant::ArmData&, const Eigen::VectorXd&, Eigen::MatrixXd& M) const override { M = mass_; }
  void coriolis_matrix(plant::ArmData&, const Eigen::VectorXd&, const Eigen::VectorXd&,
                       Eigen::MatrixXd& C) const override {
    C.setZero(dof(), dof());
  }
  void coriolis_vector(plant::ArmData&, const Eigen::VectorXd&, const Eigen::VectorXd&,
                       Eigen::VectorXd& cqd) const override {
    cqd.setZero(dof());
  }
  void gravity(plant::ArmData& data, const Eigen::VectorXd& q, Eigen::VectorXd& G) const override {
    Eigen::VectorXd& h = workspace<Scratch>(data).h;
    layer_.evaluate(q, h);
    G = weights_.transpose() * h;
  }
  double potential_energy(plant::ArmData&, const Eigen::VectorXd&) const override { return 0; }
  const plant::JointLimits& limits() const override { return limits_; }

 protected:
  std::unique_ptr<plant::ArmData::Workspace> make_workspace() const override { return std::make_unique<Scratch>(); }

 private:
  struct Scratch final : plant::ArmData::Workspace {
    Eigen::VectorXd h;  // the gravity layer's activations
  };

  Eigen::MatrixXd mass_;
  GaussianLayer layer_;
  Eigen::MatrixXd weights_;
  plant::JointLimits limits_;
};
}  // namespace

class LyapunovDecrease : public ::testing::TestWithParam<int> {};

TEST_P(LyapunovDecrease, VIsNonIncreasingWhenFIsRepresentable) {
  const int n = GetParam();
  RbfStructuredConfig config;
  // One node of width 1e6 for M̂: h_M = 1 − O(1e-12), so a constant M is representable.
  config.mass = CentreLayout{CentreLayout::Kind::List, {}, {std::vector<double>(n, 0.0)}, {1e6}};
  config.gravity = CentreLayout{CentreLayout::Kind::Diagonal, {-1.0, -0.5, 0.0, 0.5, 1.0}, {}, {1.0}};
  config.gain_mass = 20;
  config.gain_gravity = 20;
  config.gain_coriolis = 0;  // C = 0 and F = 0: those networks stay at their exact value 0
  config.gain_friction = config.gain_coulomb = 0;
  config.leakage = 0;
  config.normalisation = 0;  // the plain gradient: the law whose W̃ terms cancel exactly
  auto estimator = std::make_unique<RbfStructured>(n, config);

  Eigen::MatrixXd mass = Eigen::MatrixXd::Identity(n, n) * 2.0 + Eigen::MatrixXd::Constant(n, n, 0.3);
  Eigen::MatrixXd mass_weights(1, RbfStructured::mass_columns(n)), gravity_weights(5, n);
  for (int k = 0; k < n; ++k)
    for (int l = k; l < n; ++l) mass_weights(0, RbfStructured::mass_column(n, k, l)) = mass(k, l);
  for (int j = 0; j < 5; ++j)
    for (int i = 0; i < n; ++i) gravity_weights(j, i) = 8.0 * std::sin(1.0 + j + 2.0 * i);
  estimator->set_reference_weights(RbfStructured::kMass, mass_weights);
  estimator->set_reference_weights(RbfStructured::kGravity, gravity_weights);
  const GaussianLayer gravity_layer = estimator->layer(RbfStructured::kGravity);

  FrameConfig frame;  // paper gains, tanh boundary layer, adaptation on s itself
  frame.lambda = {5.0};
  frame.K = {20.0};
  frame.Ks = {1.0};
  frame.dead_zone = false;  // inside a dead zone W̃ is not cancelled: V may rise there
  Controller controller(n, frame, std::move(estimator));
  const auto arm = std::make_shared<const RepresentableArm>(mass, gravity_layer, gravity_weights);
  controller.set_lyapunov_model(arm);
  plant::ArmSimulator sim(arm, plant::FrictionModel{}, {});
  sim.reset(Eigen::VectorXd::Constant(n, 0.1), Eigen::VectorXd::Zero(n), 0);

  const SineTrajectory reference = SineTrajectory::paper(n);
  Reference ref;
  Eigen::VectorXd tau(n);
  constexpr double dt = 1e-3;
  double first = 0, previous = 0, largest_increase = 0;
  for (int k = 0; k < 5000; ++k) {
    reference.evaluate(k * dt, ref);
    ASSERT_EQ(controller.step(k * dt, sim.q(), sim.qd(), ref, dt, tau), StepStatus::Ok);
    const double v = controller.telemetry().lyapunov;
    if (k == 0) first = v;
    if (k > 0) largest_increase = std::max(largest_increase, v - previous);
    previous = v;
    sim.step(tau, dt);
  }
  // Continuous time: V̇ = −sᵀKs − sᵀK_s tanh(s/φ) ≤ 0. The zero-order hold and Euler adaptation
  // add O(dt²) per step: relative to V(0) (dominated by ½‖W*‖²/Φ ≈ 10) an increase above 1e-6·V(0)
  // would be a structural error (a wrong-sign law grows V by O(dt·Φ‖h‖‖s‖) ≈ 1e-3·V per step).
  EXPECT_LT(largest_increase, 1e-6 * first);
  EXPECT_LT(previous, first);
}

INSTANTIATE_TEST_SUITE_P(Sizes, LyapunovDecrease, ::testing::Values(1, 2));
