#include "adaptarm/plant/simulator.hpp"
#include "adaptarm/plant/two_link_paper_arm.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace adaptarm::plant {
namespace {

ArmSimulator paper_simulator(double substep, FrictionModel friction = {}) {
  return ArmSimulator(std::make_unique<TwoLinkPaperArm>(TwoLinkParams{}), std::move(friction),
                      SimulatorOptions{substep});
}

TEST(ArmSimulator, EnergyIsConservedWithoutTorqueFrictionOrDisturbance) {
  ArmSimulator sim = paper_simulator(1e-4);
  sim.reset(Eigen::Vector2d(0.1, -0.1), Eigen::Vector2d(1.0, -0.5));
  const double initial = sim.energy();
  const Eigen::Vector2d zero = Eigen::Vector2d::Zero();
  double worst = 0;
  for (int k = 0; k < 5000; ++k) {  // 5 s of 1 ms periods
    sim.step(zero, 1e-3);
    worst = std::max(worst, std::abs(sim.energy() - initial));
  }
  // The swing reaches |q̇| ≈ 8 rad/s, so the fastest time scale is ω ≈ 10 rad/s. RK4's local
  // energy error is ~(ωh)^5/120 of the ≲ 100 J kinetic scale: 1e-15/120 · 100 per step, 4e-12 J
  // over 5e4 steps; rounding adds a random walk of ~√(5e4) · 2e-16 · 100 ≈ 5e-12 J. 1e-10 J
  // keeps 10× margin, yet a ten times coarser sub-step (1 ms, measured 1.4e-9 J) fails it.
  EXPECT_LT(worst, 1e-10) << "initial energy " << initial;
}

TEST(ArmSimulator, Rk4ErrorFallsSixteenfoldWhenSubstepHalves) {
  // Smooth forcing (sine disturbance, constant τ, no Coulomb jump) so RK4 keeps its order.
  auto run = [](double substep) {
    ArmSimulator sim = paper_simulator(substep);
    DisturbanceProfile sine;
    sine.id = "sine";
    sine.amplitude = Eigen::Vector2d(0.5, 0.5);
    sim.disturbances().add(sine);
    sim.reset(Eigen::Vector2d(0.1, -0.1), Eigen::Vector2d::Zero());
    for (int k = 0; k < 50; ++k) sim.step(Eigen::Vector2d(20.0, 5.0), 0.02);  // 1 s
    return Eigen::Vector4d(sim.q()[0], sim.q()[1], sim.qd()[0], sim.qd()[1]);
  };
  const Eigen::Vector4d reference = run(1.25e-4);  // error ~(1/32)^4 of the coarse one: negligible
  const double coarse = (run(4e-3) - reference).norm();
  const double fine = (run(2e-3) - reference).norm();
  // Fourth order: ratio 2^4 = 16; higher-order terms at these steps shift it by a few units.
  EXPECT_GT(coarse / fine, 13.0) << coarse << " vs " << fine;
  EXPECT_LT(coarse / fine, 19.0) << coarse << " vs " << fine;
}

TEST(ArmSimulator, GravityTorqueHoldsTheArmStill) {
  // With friction on: sgn(0) = 0 must not push a resting arm.
  ArmSimulator sim = paper_simulator(1e-4, FrictionModel::uniform(2, {0.5, 0.1}));
  const Eigen::Vector2d q0(0.7, -0.4);
  sim.reset(q0, Eigen::Vector2d::Zero());
  Eigen::VectorXd hold;
  ArmData data = sim.model().make_data();
  sim.model().gravity(data, q0, hold);
  for (int k = 0; k < 1000; ++k) sim.step(hold, 1e-3);
  // τ − G is computed from the same G(q0) bits, so q̈ is exactly 0 and nothing moves.
  EXPECT_EQ(sim.q(), q0);
  EXPECT_EQ(sim.qd(), Eigen::Vector2d::Zero());
  EXPECT_NEAR(sim.time(), 1.0, 1e-12);  // 1000 additions of 1e-3: ~1000 ulp
}

TEST(ArmSimulator, AccelerationSatisfiesEquationOfMotion) {
  ArmSimulator sim = paper_simulator(1e-4, FrictionModel::uniform(2, {0.5, 0.0}));
  DisturbanceProfile step;
  step.kind = DisturbanceProfile::Kind::Step;
  step.amplitude = Eigen::Vector2d(0.3, -0.2);
  sim.disturbances().add(step);
  sim.reset(Eigen::Vector2d(0.2, 0.5), Eigen::Vector2d(0.4, -1.0));
  const Eigen::Vector2d tau(3.0, -1.0);
  sim.step(tau, 1e-3);
  Eigen::MatrixXd M;
  Eigen::VectorXd cqd, G, F;
  ArmData data = sim.model().make_data();
  sim.model().mass_matrix(data, sim.q(), M);
  sim.model().coriolis_vector(data, sim.q(), sim.qd(), cqd);
  sim.model().gravity(data, sim.q(), G);
  sim.friction().evaluate(sim.qd(), F);
  const Eigen::VectorXd residual = M * sim.qdd() + cqd + G + F - (tau - step.amplitude);
  EXPECT_LT(residual.norm(), 1e-10);  // a 2×2 Cholesky solve of O(50) N·m: rounding only
  const PlantTruth truth = sim.truth();
  EXPECT_EQ(truth.disturbance, step.amplitude);
  EXPECT_EQ(truth.friction, F);
  EXPECT_DOUBLE_EQ(truth.mass_norm, M.norm());
  EXPECT_DOUBLE_EQ(truth.gravity_norm, G.norm());
  EXPECT_DOUBLE_EQ(truth.energy, sim.energy());
}

TEST(ArmSimulator, PeriodNotMultipleOfSubstepShortensTheLastSubstep) {
  ArmSimulator whole = paper_simulator(1e-3), split = paper_simulator(1e-3);
  const Eigen::Vector2d q0(0.1, 0.2), qd0(0.5, -0.3), tau(1.0, 2.0);
  whole.reset(q0, qd0);
  split.reset(q0, qd0);
  whole.step(tau, 2.5e-3);  // two 1 ms sub-steps, then one of 0.5 ms
  split.step(tau, 2e-3);
  split.step(tau, 0.5e-3);
  EXPECT_LT((whole.q() - split.q()).norm(), 1e-15);  // same operations; time stamps may differ by 1 ulp
  EXPECT_LT((whole.qd() - split.qd()).norm(), 1e-15);
  EXPECT_DOUBLE_EQ(whole.time(), 2.5e-3);
}

TEST(ArmSimulator, PayloadKeepsStateAndChangesDynamics) {
  ArmSimulator sim = paper_simulator(1e-4);
  sim.reset(Eigen::Vector2d(0.3, 0.3), Eigen::Vector2d::Zero());
  const Eigen::VectorXd before = sim.qdd();
  sim.set_payload(1, 1.0);
  EXPECT_EQ(sim.q(), Eigen::Vector2d(0.3, 0.3));
  EXPECT_GT((sim.qdd() - before).norm(), 1e-3);  // 50 % more tip mass changes q̈ by O(1) rad/s²
  EXPECT_DOUBLE_EQ(sim.payload(1), 1.0);
}

TEST(SubstepForRate, FewestEqualSubStepsWithinTheRateLimit) {
  EXPECT_DOUBLE_EQ(substep_for_rate(0.0, 1e-3), 1e-3);     // no fast mode: one sub-step
  EXPECT_DOUBLE_EQ(substep_for_rate(200.0, 1e-3), 1e-3);   // h·ω = 0.2 exactly: still one
  EXPECT_DOUBLE_EQ(substep_for_rate(201.0, 1e-3), 0.5e-3);
  EXPECT_DOUBLE_EQ(substep_for_rate(2000.0, 1e-3), 1e-4);  // ten, not eleven, for a whole ratio
  EXPECT_DOUBLE_EQ(substep_for_rate(2004.7, 1e-3), 1e-3 / 11);
  for (double rate : {1.0, 37.0, 205.5, 749.0, 2004.7, 1e5}) {
    const double h = substep_for_rate(rate, 1e-3);
    EXPECT_LE(h * rate, kSubstepRate * (1 + 1e-12)) << rate;
    if (h < 1e-3) EXPECT_GT(1e-3 / (1e-3 / h - 1) * rate, kSubstepRate) << rate;  // one fewer would not do
  }
  EXPECT_THROW(substep_for_rate(-1.0, 1e-3), std::invalid_argument);
  EXPECT_THROW(substep_for_rate(NAN, 1e-3), std::invalid_argument);
  EXPECT_THROW(substep_for_rate(10.0, 0.0), std::invalid_argument);
}

TEST(ArmSimulator, RejectsBadConstructionAndState) {
  EXPECT_THROW(ArmSimulator(nullptr, {}), std::invalid_argument);
  EXPECT_THROW(paper_simulator(0.0), std::invalid_argument);
  EXPECT_THROW(paper_simulator(1e-4, FrictionModel::uniform(3, {})), std::invalid_argument);
  ArmSimulator sim = paper_simulator(1e-4);
  EXPECT_THROW(sim.reset(Eigen::Vector3d::Zero(), Eigen::Vector2d::Zero()), std::invalid_argument);
  EXPECT_THROW(sim.reset(Eigen::Vector2d(NAN, 0), Eigen::Vector2d::Zero()), std::invalid_argument);
}

}  // namespace
}  // namespace adaptarm::plant
