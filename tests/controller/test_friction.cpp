// F̂ learns a Coulomb step (docs/control-law.md, "Friction that learns"): one light joint
// (0.001 kg·m², a wrist), Coulomb friction only, the shipped RBF-SMC settings resolved for it.
#include <algorithm>
#include <tuple>
#include <gtest/gtest.h>

#include <cmath>

#include "adaptarm/controller/controller.hpp"
#include "adaptarm/controller/estimators.hpp"
#include "adaptarm/plant/simulator.hpp"

using namespace adaptarm;
using namespace adaptarm::controller;

namespace {

constexpr double kInertia = 0.001;   // [kg·m²]
constexpr double kCoulomb = 0.25;    // [N·m]
constexpr double kVelocityLimit = 2.0;

// One joint of constant inertia, no gravity: f = m q̈_r + F_c sgn(q̇) exactly.
class LightJoint final : public plant::ArmModel {
 public:
  LightJoint() : limits_(plant::JointLimits::unbounded(1)) {
    limits_.velocity[0] = kVelocityLimit;
    limits_.effort[0] = 10.0;
    limits_.position_min[0] = -2.0;
    limits_.position_max[0] = 2.0;
  }
  int dof() const override { return 1; }
  void mass_matrix(plant::ArmData&, const Eigen::VectorXd&, Eigen::MatrixXd& M) const override {
    M = Eigen::MatrixXd::Constant(1, 1, kInertia);
  }
  void coriolis_matrix(plant::ArmData&, const Eigen::VectorXd&, const Eigen::VectorXd&, Eigen::MatrixXd& C) const override {
    C.setZero(1, 1);
  }
  void coriolis_vector(plant::ArmData&, const Eigen::VectorXd&, const Eigen::VectorXd&, Eigen::VectorXd& c) const override {
    c.setZero(1);
  }
  void gravity(plant::ArmData&, const Eigen::VectorXd&, Eigen::VectorXd& G) const override { G.setZero(1); }
  double potential_energy(plant::ArmData&, const Eigen::VectorXd&) const override { return 0; }
  const plant::JointLimits& limits() const override { return limits_; }

 private:
  plant::JointLimits limits_;
};

struct CoulombRun {
  double rms_after = 0;    // RMS e over t ≥ 5 s [rad]
  double start_peak = 0;   // max |e| over 0.2 ≤ t < 2.5 s [rad]: the start-up stick and first reversal
  double odd_part = 0;     // (F̂(+v) − F̂(−v))/2 at v = 0.2 rad/s after the run [N·m]
};

// `nominal_scale`: the controller's nominal Coulomb friction (the robot file's) over the plant's.
CoulombRun track(double coulomb_width, double coulomb_seed = RbfStructuredConfig{}.coulomb_seed,
                 double nominal_scale = 1.0,
                 double reference_acceleration = RbfStructuredConfig{}.coulomb_reference_acceleration) {
  const auto arm = std::make_shared<const LightJoint>();
  plant::JointFriction joint;
  joint.coulomb = kCoulomb;
  const plant::FrictionModel friction = plant::FrictionModel::uniform(1, joint);
  joint.coulomb = nominal_scale * kCoulomb;
  const plant::FrictionModel nominal = plant::FrictionModel::uniform(1, joint);
  ControllerConfig config;  // the shipped file's settings (config/controllers/rbf_smc.yaml is `rbf_smc: {}`)
  config.rbf_structured.coulomb_width = coulomb_width;
  config.rbf_structured.coulomb_seed = coulomb_seed;
  config.rbf_structured.coulomb_reference_acceleration = reference_acceleration;
  config = resolve_for_arm(config, *arm, &nominal, 1e-3);
  auto controller = make_controller(config, 1, arm, &nominal);
  plant::ArmSimulator sim(arm, friction, {});
  // q_d = 0.3 sin(1.2 t): |q̇_d| ≤ 0.36 rad/s, a velocity reversal every 2.6 s.
  const SineTrajectory reference(Eigen::VectorXd::Constant(1, 0.3), Eigen::VectorXd::Constant(1, 1.2),
                                 Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1));
  sim.reset(Eigen::VectorXd::Constant(1, 0.05), Eigen::VectorXd::Zero(1));
  Reference ref(1);
  Eigen::VectorXd tau(1);
  CoulombRun run;
  double sum2 = 0;
  int samples = 0;
  for (int k = 0; k < 12000; ++k) {
    const double t = 1e-3 * k;
    reference.evaluate(t, ref);
    EXPECT_EQ(controller->step(t, sim.q(), sim.qd(), ref, 1e-3, tau), StepStatus::Ok);
    if (t >= 0.2 && t < 2.5) run.start_peak = std::max(run.start_peak, controller->telemetry().e.cwiseAbs().maxCoeff());
    if (t >= 5.0) {
      sum2 += controller->telemetry().e.squaredNorm();
      ++samples;
    }
    sim.step(tau, 1e-3);
  }
  run.rms_after = std::sqrt(sum2 / samples);
  auto& estimator = dynamic_cast<RbfStructured&>(controller->estimator());
  FrameSignals at(1);
  at.q.setZero();
  Eigen::VectorXd f_hat(1);
  at.qd.setConstant(0.2);
  at.qd_r = at.qd;  // F̂ reads q̇_r (friction_at_reference) or q̇: the same velocity
  estimator.estimate(at, f_hat);
  const double plus = estimator.friction_estimate()[0];
  at.qd.setConstant(-0.2);
  at.qd_r = at.qd;
  estimator.estimate(at, f_hat);
  const double minus = estimator.friction_estimate()[0];
  run.odd_part = 0.5 * (plus - minus);
  return run;
}

// The light joint moving at q̇ = 0.3 rad/s along q̇_r = 0.2 rad/s with sliding variable s.
FrameSignals moving_at(double s) {
  FrameSignals at(1);
  at.q.setZero();
  at.qd.setConstant(0.3);
  at.qd_r.setConstant(0.2);
  at.qdd_r.setZero();
  at.s.setConstant(s);
  at.s_adapt = at.s;
  return at;
}

}  // namespace

TEST(CoulombFeature, FrictionEstimateLearnsACoulombStepOnALightJoint) {
  const CoulombRun learned = track(RbfStructuredConfig{}.coulomb_width, 0.0);
  // The dead zone stops the laws once |s| ≤ φ, so what is left is the layer's |e| ≲ φ/Λ =
  // 0.05/25 = 2 mrad (Λ = ω_s/4 = 25 at 1 kHz); measured 1.1 mrad. The smooth F̂ alone: 91 mrad.
  EXPECT_LT(learned.rms_after, 2e-3);
  // F̂'s odd part at ±0.2 rad/s (tanh(0.2/ε) ≈ 1 there) is the Coulomb step: within 20 % of F_c
  // (the dead zone leaves up to (K + K_s/φ)φ = 0.01 N·m unlearnt; the Gaussian part may share it).
  EXPECT_NEAR(learned.odd_part, kCoulomb, 0.2 * kCoulomb);
  // Without the feature (the paper's smooth F̂) the same joint does not get there: what makes it pass.
  const CoulombRun smooth = track(0.0, 0.0);
  EXPECT_GT(smooth.rms_after, 3 * learned.rms_after);
}

// A start that does not stick (docs/control-law.md, "A start from the nominal model"): ŵ_c(0) = coulomb_seed × the nominal F_c. From
// zero the joint is held by its friction until K s + ŵ_c reach F_c; seeded, the feature gives the
// breakaway torque at the first step. The nominal is the robot file's, not the plant's: seeded from
// a friction 50 % too high or too low the law still learns the plant's, and the start still improves.
TEST(CoulombFeature, ASeededCoulombWeightStartsWithoutSticking) {
  const double width = RbfStructuredConfig{}.coulomb_width;
  const CoulombRun from_zero = track(width, 0.0);
  const CoulombRun exact = track(width, 1.0);
  // From zero the stick lets e overshoot once the initial 50 mrad has closed (51 mrad at 0.3 s)
  // before ŵ_c catches up; seeded exactly, ≤ 4 mrad; from 0.5 / 1.5 × F_c, 23 / 13 mrad.
  EXPECT_GT(from_zero.start_peak, 0.03);
  EXPECT_LT(exact.start_peak, 0.25 * from_zero.start_peak);
  for (const double scale : {0.5, 1.5}) {
    const CoulombRun off = track(width, 1.0, scale);
    EXPECT_LT(off.start_peak, from_zero.start_peak) << "nominal " << scale << " × F_c";
    EXPECT_LT(off.rms_after, 2e-3) << "nominal " << scale << " × F_c";
    EXPECT_NEAR(off.odd_part, kCoulomb, 0.2 * kCoulomb) << "nominal " << scale << " × F_c";
  }
}

// rbf_smc.coulomb_reference_acceleration a_c: a joint whose friction outweighs its inertia
// (F_c/m > a_c) learns its Coulomb weight as a joint of inertia F_c/a_c would, at most 4× its
// own rate; a heavier one keeps the inertia-scaled rate. From a nominal friction half the plant's
// (a campaign draw's worst case) the faster weight shortens the start-up stick.
TEST(CoulombFeature, ALightJointLearnsItsCoulombWeightFaster) {
  const auto arm = std::make_shared<const LightJoint>();
  plant::JointFriction joint;
  joint.coulomb = kCoulomb;
  const plant::FrictionModel nominal = plant::FrictionModel::uniform(1, joint);
  for (const double a_c : {0.0, 1000.0, 144.0, 10.0}) {
    ControllerConfig config;
    config.rbf_structured.coulomb_reference_acceleration = a_c;
    config = resolve_for_arm(config, *arm, &nominal, 1e-3);
    auto estimator = make_estimator(config, 1, arm, &nominal);
    const WeightSet& coulomb = dynamic_cast<RbfStructured&>(*estimator).weight_set(RbfStructured::kCoulomb);
    const double m = config.arm.effective_inertia[0];
    const double expected = a_c > 0 ? std::min(4 * m, std::max(m, kCoulomb / a_c)) : m;
    EXPECT_DOUBLE_EQ(coulomb.column_gain[0], expected) << "a_c = " << a_c;
  }
  // The run: from a zero weight (nominal exact: F_c/m = 250, 1.74× at 144) the stick's peak e
  // falls 52 → 41 mrad; from a nominal half the plant's, the full 4× (a_c = 10) 25 → 6.5 mrad.
  const double width = RbfStructuredConfig{}.coulomb_width;
  for (const auto& [seed, nominal_scale, a_c, shorter] :
       {std::tuple{0.0, 1.0, 144.0, 0.9}, std::tuple{1.0, 0.5, 10.0, 0.5}}) {
    const CoulombRun inertia_scaled = track(width, seed, nominal_scale, 0.0);
    const CoulombRun faster = track(width, seed, nominal_scale, a_c);
    EXPECT_LT(faster.start_peak, shorter * inertia_scaled.start_peak) << "a_c = " << a_c;
    EXPECT_LT(faster.rms_after, 2e-3) << "a_c = " << a_c;
    EXPECT_NEAR(faster.odd_part, kCoulomb, 0.2 * kCoulomb) << "a_c = " << a_c;
  }
}

TEST(CoulombFeature, TheSeedIsTheInitialWeightAndResetRestoresIt) {
  const auto arm = std::make_shared<const LightJoint>();
  plant::JointFriction joint;
  joint.coulomb = kCoulomb;
  const plant::FrictionModel nominal = plant::FrictionModel::uniform(1, joint);
  ControllerConfig config;
  config.rbf_structured.coulomb_seed = 0.8;
  config = resolve_for_arm(config, *arm, &nominal, 1e-3);
  auto estimator = make_estimator(config, 1, arm, &nominal);
  auto& rbf = dynamic_cast<RbfStructured&>(*estimator);
  const WeightSet& coulomb = rbf.weight_set(RbfStructured::kCoulomb);
  EXPECT_DOUBLE_EQ(coulomb.weights(0, 0), 0.8 * kCoulomb);
  EXPECT_DOUBLE_EQ(coulomb.column_norm2[0], 0.8 * kCoulomb * 0.8 * kCoulomb);
  const FrameSignals at = moving_at(0.5);
  Eigen::VectorXd f_hat(1);
  for (int k = 0; k < 100; ++k) {
    estimator->estimate(at, f_hat);
    estimator->adapt(at, 1e-3);
  }
  EXPECT_GT(coulomb.weights(0, 0), 0.8 * kCoulomb);
  estimator->reset();
  EXPECT_DOUBLE_EQ(coulomb.weights(0, 0), 0.8 * kCoulomb);
}

// A joint pushed ahead of its reference by a bias the model lacks (gravity it has not learnt: s < 0
// while q̇_r > 0) drives ŵ_c down. Coulomb friction dissipates, so ŵ_c stays ≥ 0 (the projection)
// and the bias goes to the networks that can hold it; a negative ŵ_c made F̂ a relay along
// q̇_r = q̇_d + Λe, positive feedback on e (Kinova Gen3, held-out campaign: an e-stop at 3.25 s).
TEST(CoulombFeature, TheCoulombWeightStaysNonNegativeUnderABiasAlongTheMotion) {
  const auto arm = std::make_shared<const LightJoint>();
  plant::JointFriction joint;
  joint.coulomb = kCoulomb;
  const plant::FrictionModel friction = plant::FrictionModel::uniform(1, joint);
  ControllerConfig config;
  config.rbf_structured.coulomb_seed = 0;  // from zero: the bias pushes ŵ_c onto the projection at once
  config = resolve_for_arm(config, *arm, &friction, 1e-3);
  auto estimator = make_estimator(config, 1, arm, &friction);
  auto& rbf = dynamic_cast<RbfStructured&>(*estimator);
  const FrameSignals at = moving_at(-0.1);
  Eigen::VectorXd f_hat(1);
  estimator->estimate(at, f_hat);
  const double f_start = f_hat[0];
  for (int k = 0; k < 2000; ++k) {
    estimator->estimate(at, f_hat);
    estimator->adapt(at, 1e-3);
    ASSERT_GE(rbf.weight_set(RbfStructured::kCoulomb).weights(0, 0), 0.0) << "step " << k;
  }
  EXPECT_EQ(rbf.weight_set(RbfStructured::kCoulomb).weights(0, 0), 0.0);
  // The law still follows the bias, through the other networks: f̂ went down.
  estimator->estimate(at, f_hat);
  EXPECT_LT(f_hat[0], f_start - 1e-3);
}
