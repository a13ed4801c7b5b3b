#include "adaptarm/plant/disturbance.hpp"
#include "adaptarm/plant/friction.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace adaptarm::plant {
namespace {

TEST(FrictionModel, SignOfZeroIsZero) {
  const FrictionModel friction = FrictionModel::uniform(3, {0.5, 0.2, 0.3, 0.1});
  Eigen::VectorXd F;
  friction.evaluate(Eigen::Vector3d(0.0, -0.0, 0.0), F);
  EXPECT_EQ(F, Eigen::Vector3d::Zero());
}

TEST(FrictionModel, CoulombAndViscous) {
  const FrictionModel friction({{0.5, 0.0}, {0.5, 2.0}});
  Eigen::VectorXd F;
  friction.evaluate(Eigen::Vector2d(-1e-12, 0.25), F);
  EXPECT_DOUBLE_EQ(F[0], -0.5);             // any motion, however slow, feels full Coulomb
  EXPECT_DOUBLE_EQ(F[1], 0.5 + 2.0 * 0.25);
}

TEST(FrictionModel, StribeckDecaysWithSpeed) {
  const FrictionModel friction({{0.5, 0.0, 0.3, 0.1}});
  Eigen::VectorXd F;
  friction.evaluate(Eigen::VectorXd::Constant(1, 1e-9), F);
  EXPECT_NEAR(F[0], 0.8, 1e-12);  // near rest: Coulomb + full Stribeck (exp(-1e-16) = 1)
  friction.evaluate(Eigen::VectorXd::Constant(1, -0.1), F);
  EXPECT_NEAR(F[0], -(0.5 + 0.3 / M_E), 1e-12);  // at v_s the extra torque is down by 1/e
  friction.evaluate(Eigen::VectorXd::Constant(1, 1.0), F);
  EXPECT_NEAR(F[0], 0.5, 1e-12);  // at 10 v_s: exp(-100) ≈ 4e-44, no Stribeck left
}

TEST(FrictionModel, DefaultIsFrictionless) {
  Eigen::VectorXd F;
  FrictionModel{}.evaluate(Eigen::Vector2d(1.0, -2.0), F);
  EXPECT_EQ(F, Eigen::Vector2d::Zero());
}

TEST(FrictionModel, RejectsBadCoefficients) {
  EXPECT_THROW(FrictionModel({{-0.1, 0.0}}), std::invalid_argument);
  EXPECT_THROW(FrictionModel({{0.1, std::nan("")}}), std::invalid_argument);
  try {
    FrictionModel({{0.1, 0.0}, {0.1, 0.0, 0.2, 0.0}});
    FAIL() << "zero stribeck_velocity accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("friction[1].stribeck_velocity"), std::string::npos)
        << error.what();
  }
}

DisturbanceProfile make_profile(DisturbanceProfile::Kind kind, const std::string& id,
                                Eigen::VectorXd amplitude) {
  DisturbanceProfile profile;
  profile.kind = kind;
  profile.id = id;
  profile.amplitude = std::move(amplitude);
  return profile;
}

TEST(DisturbanceSet, PaperSine) {
  DisturbanceSet set(2);
  set.add(make_profile(DisturbanceProfile::Kind::Sine, "paper", Eigen::Vector2d(0.5, 0.5)));
  Eigen::VectorXd out;
  for (double t : {0.0, 0.3, 1.7, 12.0}) {
    set.evaluate(t, out);
    EXPECT_DOUBLE_EQ(out[0], 0.5 * std::sin(t));
    EXPECT_DOUBLE_EQ(out[1], 0.5 * std::sin(t));
  }
}

TEST(DisturbanceSet, StepIsActiveOnHalfOpenWindow) {
  DisturbanceSet set(2);
  DisturbanceProfile step = make_profile(DisturbanceProfile::Kind::Step, "kick", Eigen::Vector2d(1.0, -2.0));
  step.start = 2.0;
  step.end = 3.0;
  set.add(step);
  Eigen::VectorXd out;
  set.evaluate(1.999, out);
  EXPECT_EQ(out, Eigen::Vector2d::Zero());
  set.evaluate(2.0, out);
  EXPECT_EQ(out, Eigen::Vector2d(1.0, -2.0));
  set.evaluate(2.999, out);
  EXPECT_EQ(out, Eigen::Vector2d(1.0, -2.0));
  set.evaluate(3.0, out);
  EXPECT_EQ(out, Eigen::Vector2d::Zero());
}

TEST(DisturbanceSet, ChirpSweepsLinearly) {
  DisturbanceSet set(1);
  DisturbanceProfile chirp = make_profile(DisturbanceProfile::Kind::Chirp, "sweep", Eigen::VectorXd::Constant(1, 2.0));
  chirp.omega = 1.0;
  chirp.omega_end = 5.0;
  chirp.start = 1.0;
  chirp.end = 3.0;
  set.add(chirp);
  Eigen::VectorXd out;
  // Phase 1·τ + ½·(4/2)·τ²: at τ = 1.5 that is 1.5 + 2.25 = 3.75 rad.
  set.evaluate(2.5, out);
  EXPECT_NEAR(out[0], 2.0 * std::sin(3.75), 1e-12);
  // Instantaneous frequency at τ: dφ/dτ = 1 + 2τ, so 5 rad/s at the end (τ = 2).
  const double dt = 1e-6;
  Eigen::VectorXd before, after;
  set.evaluate(3.0 - 2 * dt, before);
  set.evaluate(3.0 - dt, after);
  const double phase_before = 2.0 - 2 * dt + (2.0 - 2 * dt) * (2.0 - 2 * dt);
  EXPECT_NEAR(before[0], 2.0 * std::sin(phase_before), 1e-12);
  EXPECT_NEAR((after[0] - before[0]) / dt, 2.0 * 5.0 * std::cos(2.0 + 4.0), 1e-4);  // O(dt) FD error
}

TEST(DisturbanceSet, NoiseIsReproducibleBoundedAndSeeded) {
  DisturbanceProfile noise = make_profile(DisturbanceProfile::Kind::Noise, "noise", Eigen::Vector2d(0.3, 0.1));
  noise.sample_period = 0.01;
  noise.seed = 1234;
  DisturbanceSet first(2), second(2), other_seed(2);
  first.add(noise);
  second.add(noise);
  noise.seed = 1235;
  other_seed.add(noise);

  Eigen::VectorXd a, b, c, held;
  int differing = 0;
  for (int k = 999; k >= 0; --k) {  // reverse order on `second`: values must not depend on it
    const double t = 0.01 * k + 0.005;
    first.evaluate(0.01 * (999 - k) + 0.005, a);
    second.evaluate(0.01 * (999 - k) + 0.005, b);
    EXPECT_EQ(a, b);
    first.evaluate(t, a);
    EXPECT_LE(std::abs(a[0]), 0.3);
    EXPECT_LE(std::abs(a[1]), 0.1);
    first.evaluate(t + 0.004, held);  // same sample period: held value
    EXPECT_EQ(a, held);
    other_seed.evaluate(t, c);
    differing += (a != c);
  }
  EXPECT_EQ(differing, 1000);  // a 53-bit collision in 1000 draws has probability ~1e-13

  // Mean of uniform[-1,1) over 1000 samples has σ = 1/sqrt(3000) ≈ 0.018; 0.1 is > 5σ.
  double sum = 0;
  for (int k = 0; k < 1000; ++k) {
    first.evaluate(0.01 * k, a);
    sum += a[0] / 0.3;
  }
  EXPECT_LT(std::abs(sum / 1000), 0.1);
}

TEST(DisturbanceSet, ProfilesSumAndCanBeReplacedAndRemoved) {
  DisturbanceSet set(2);
  set.add(make_profile(DisturbanceProfile::Kind::Step, "a", Eigen::Vector2d(1.0, 0.0)));
  set.add(make_profile(DisturbanceProfile::Kind::Step, "b", Eigen::Vector2d(0.0, 2.0)));
  set.add(make_profile(DisturbanceProfile::Kind::Step, "a", Eigen::Vector2d(3.0, 0.0)));  // replaces
  Eigen::VectorXd out;
  set.evaluate(0.0, out);
  EXPECT_EQ(out, Eigen::Vector2d(3.0, 2.0));
  EXPECT_TRUE(set.remove("b"));
  EXPECT_FALSE(set.remove("b"));
  set.evaluate(0.0, out);
  EXPECT_EQ(out, Eigen::Vector2d(3.0, 0.0));
  set.clear();
  set.evaluate(0.0, out);
  EXPECT_EQ(out, Eigen::Vector2d::Zero());
}

TEST(DisturbanceSet, RejectsBadProfiles) {
  DisturbanceSet set(2);
  EXPECT_THROW(set.add(make_profile(DisturbanceProfile::Kind::Sine, "x", Eigen::Vector3d::Ones())),
               std::invalid_argument);
  DisturbanceProfile chirp = make_profile(DisturbanceProfile::Kind::Chirp, "c", Eigen::Vector2d::Ones());
  EXPECT_THROW(set.add(chirp), std::invalid_argument);  // infinite end
  DisturbanceProfile noise = make_profile(DisturbanceProfile::Kind::Noise, "n", Eigen::Vector2d::Ones());
  noise.sample_period = 0;
  try {
    set.add(noise);
    FAIL() << "zero sample_period accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("'n'.sample_period = 0"), std::string::npos) << error.what();
  }
  EXPECT_TRUE(set.profiles().empty());  // refused profiles leave the set unchanged
}

}  // namespace
}  // namespace adaptarm::plant
