#include <gtest/gtest.h>

#include <limits>

#include "adaptarm/controller/controller.hpp"
#include "adaptarm/controller/estimators.hpp"
#include "adaptarm/plant/two_link_paper_arm.hpp"

using namespace adaptarm::controller;

namespace {
const char* kLearningTypes[] = {"rbf_smc", "rbf_global", "adaptive_fuzzy", "wavelet", "pd_robust"};

// A deterministic, non-trivial state for an n-joint arm.
void sample_state(int n, double t, Eigen::VectorXd& q, Eigen::VectorXd& qd) {
  q.resize(n);
  qd.resize(n);
  for (int i = 0; i < n; ++i) {
    q[i] = 0.3 * std::sin(t + i);
    qd[i] = 0.2 * std::cos(2 * t + i);
  }
}

// The paper's frame numbers: these tests run without an arm to derive gains from.
ControllerConfig fixed_gains(const std::string& type = "rbf_smc") {
  ControllerConfig config;
  config.type = type;
  config.frame.lambda = {5.0};
  config.frame.K = {20.0};
  config.frame.Ks = {1.0};
  return config;
}

double total_weight_norm(const Estimator& estimator) {
  double total = 0;
  for (int i = 0; i < estimator.weight_set_count(); ++i) total += estimator.weight_set(i).weights.norm();
  return total;
}
}  // namespace

class EveryTypeAndSize : public ::testing::TestWithParam<std::tuple<const char*, int>> {};

TEST_P(EveryTypeAndSize, StepsGiveFiniteTorqueAndAdapt) {
  const auto [type, n] = GetParam();
  auto controller = make_controller(fixed_gains(type), n);
  const SineTrajectory reference(Eigen::VectorXd::Constant(n, 0.5), Eigen::VectorXd::Ones(n),
                                 Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n));
  Reference ref;
  Eigen::VectorXd q, qd, tau(n);
  for (int k = 0; k < 50; ++k) {
    const double t = 1e-3 * k;
    sample_state(n, t, q, qd);
    reference.evaluate(t, ref);
    ASSERT_EQ(controller->step(t, q, qd, ref, 1e-3, tau), StepStatus::Ok);
    ASSERT_TRUE(tau.allFinite());
  }
  EXPECT_EQ(controller->telemetry().steps, 50u);
  if (std::string(type) != "pd_robust") {
    EXPECT_GT(total_weight_norm(controller->estimator()), 0.0) << "weights never moved from zero";
    controller->reset();
    EXPECT_EQ(total_weight_norm(controller->estimator()), 0.0);
  }
}

INSTANTIATE_TEST_SUITE_P(Controllers, EveryTypeAndSize,
                         ::testing::Combine(::testing::ValuesIn(kLearningTypes), ::testing::Values(1, 2, 7)));

TEST(Controller, BadStateYieldsErrorAndNoTorque) {
  auto controller = make_controller(fixed_gains(), 2);
  const Reference ref(2);
  const Eigen::Vector2d good(0.1, 0.2);
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  Eigen::VectorXd tau = Eigen::Vector2d(7, 7);
  ASSERT_EQ(controller->step(0, good, good, ref, 1e-3, tau), StepStatus::Ok);  // prime some weights
  const Eigen::MatrixXd weights_before = controller->estimator().weight_set(RbfStructured::kGravity).weights;
  tau << 7, 7;
  EXPECT_EQ(controller->step(0, Eigen::Vector2d(nan, 0), good, ref, 1e-3, tau), StepStatus::NonFiniteState);
  EXPECT_EQ(controller->step(0, good, Eigen::Vector2d(0, inf), ref, 1e-3, tau), StepStatus::NonFiniteState);
  EXPECT_EQ(controller->step(0, Eigen::Vector3d(0, 0, 0), good, ref, 1e-3, tau), StepStatus::WrongSize);
  Reference bad_ref(2);
  bad_ref.qdd[1] = nan;
  EXPECT_EQ(controller->step(0, good, good, bad_ref, 1e-3, tau), StepStatus::NonFiniteReference);
  EXPECT_EQ(controller->step(0, good, good, Reference(3), 1e-3, tau), StepStatus::WrongSize);
  EXPECT_EQ(controller->step(0, good, good, ref, 0.0, tau), StepStatus::BadTimeStep);
  EXPECT_EQ(controller->step(nan, good, good, ref, 1e-3, tau), StepStatus::BadTimeStep);
  EXPECT_EQ(tau, Eigen::Vector2d(7, 7));
  EXPECT_EQ(controller->estimator().weight_set(RbfStructured::kGravity).weights, weights_before);
  EXPECT_EQ(controller->telemetry().steps, 1u);
}

TEST(Controller, DivergedEstimateYieldsErrorAndNoTorque) {
  auto controller = make_controller(fixed_gains(), 2);
  const auto& gravity = controller->estimator().weight_set(RbfStructured::kGravity).weights;
  Eigen::MatrixXd huge = Eigen::MatrixXd::Constant(gravity.rows(), 2, std::numeric_limits<double>::max());
  controller->estimator().set_weights(RbfStructured::kGravity, huge);  // Σ overflows to inf
  Eigen::VectorXd tau = Eigen::Vector2d(7, 7);
  EXPECT_EQ(controller->step(0, Eigen::Vector2d(0, 0), Eigen::Vector2d(0, 0), Reference(2), 1e-3, tau),
            StepStatus::NonFiniteEstimate);
  EXPECT_EQ(tau, Eigen::Vector2d(7, 7));
}

namespace {
std::vector<double> value_of(const Controller& controller, const std::string& name) {
  for (const auto& p : controller.parameters().values())
    if (p.name == name) return p.values;
  return {};
}
}  // namespace

TEST(Parameters, AcceptedUpdatesApply) {
  auto controller = make_controller(fixed_gains(), 2);
  EXPECT_TRUE(controller->parameters().set("K", {30}));
  EXPECT_EQ(value_of(*controller, "K"), (std::vector<double>{30, 30}));
  EXPECT_TRUE(controller->parameters().set("lambda", {4, 6}));
  EXPECT_EQ(controller->frame().gains().lambda, Eigen::Vector2d(4, 6));
  EXPECT_TRUE(controller->parameters().set("gain_gravity", {50}));
  EXPECT_EQ(controller->estimator().weight_set(RbfStructured::kGravity).gain, 50);
  EXPECT_TRUE(controller->parameters().set("freeze_adaptation", {1}));
  EXPECT_TRUE(controller->adaptation_frozen());
}

TEST(Parameters, RefusedUpdatesLeaveEverythingUntouched) {
  auto controller = make_controller(fixed_gains(), 2);
  const auto before = controller->parameters().values();
  struct Case { std::string name; std::vector<double> values; std::string reason_part; };
  const Case cases[] = {
      {"K", {-1}, "K = [-1]: must be > 0"},
      {"K", {20, std::numeric_limits<double>::quiet_NaN()}, "finite"},
      {"lambda", {1, 2, 3}, "expected 1 or 2 values"},
      {"phi", {0.1, 0.1}, "expected 1 value"},
      {"Ks", {-0.5}, "must be >= 0"},
      {"freeze_adaptation", {0.5}, "must be 0 or 1"},
      {"no_such_gain", {1}, "unknown parameter"},
      {"gain_mass", {-3}, "gain_mass = [-3]"},
  };
  for (const auto& c : cases) {
    const adaptarm::common::ParameterResult result = controller->parameters().set(c.name, c.values);
    EXPECT_FALSE(result) << c.name;
    EXPECT_NE(result.reason.find(c.reason_part), std::string::npos) << result.reason;
  }
  const auto after = controller->parameters().values();
  ASSERT_EQ(after.size(), before.size());
  for (std::size_t i = 0; i < after.size(); ++i) EXPECT_EQ(after[i].values, before[i].values) << after[i].name;
}

TEST(Parameters, ResetWeightsTriggerRestoresInitialWeights) {
  auto controller = make_controller(fixed_gains(), 2);
  Eigen::VectorXd tau(2);
  controller->step(0, Eigen::Vector2d(0.1, 0), Eigen::Vector2d(0, 0), Reference(2), 1e-3, tau);
  ASSERT_GT(total_weight_norm(controller->estimator()), 0.0);
  EXPECT_TRUE(controller->parameters().set("reset_weights", {1}));
  EXPECT_EQ(total_weight_norm(controller->estimator()), 0.0);
}

TEST(Factory, RejectsUnknownTypeAndMissingModel) {
  ControllerConfig config = fixed_gains();
  config.type = "pid";
  try {
    make_controller(config, 2);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("type = pid"), std::string::npos) << e.what();
  }
  config.type = "computed_torque";
  EXPECT_THROW(make_controller(config, 2), std::invalid_argument);
  config.type = "rbf_smc";
  config.rbf_structured.gain_mass = -1;
  EXPECT_THROW(make_controller(config, 2), std::invalid_argument);
  EXPECT_THROW(make_controller(fixed_gains(), 0), std::invalid_argument);
  // No numbers and no arm to derive them from: refused, naming the gain.
  try {
    make_controller(ControllerConfig{}, 2);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("frame.lambda"), std::string::npos) << e.what();
  }
}

TEST(Controller, FreezeStopsAdaptation) {
  // The same off-reference step twice: unfrozen the weights move off zero, frozen they stay.
  for (const bool frozen : {false, true}) {
    auto controller = make_controller(fixed_gains(), 2);
    controller->freeze_adaptation(frozen);
    Eigen::VectorXd tau(2);
    ASSERT_EQ(controller->step(0.0, Eigen::Vector2d(0.1, 0), Eigen::Vector2d(0, 0), Reference(2), 1e-3, tau),
              StepStatus::Ok);
    ASSERT_EQ(controller->step(1e-3, Eigen::Vector2d(0.1, 0), Eigen::Vector2d(0, 0), Reference(2), 1e-3, tau),
              StepStatus::Ok);
    if (frozen) {
      EXPECT_EQ(total_weight_norm(controller->estimator()), 0.0);
    } else {
      EXPECT_GT(total_weight_norm(controller->estimator()), 0.0) << "the control case: without freeze it adapts";
    }
  }
}

namespace {
// The 2-link sine reference at t = 0 (what the StartGravity tests' first step tracks).
Reference sine_at_start() {
  const SineTrajectory reference(Eigen::Vector2d(0.5, 0.5), Eigen::Vector2d::Ones(), Eigen::Vector2d::Zero(),
                                 Eigen::Vector2d::Zero());
  Reference ref;
  reference.evaluate(0.0, ref);
  return ref;
}
/// From rest at two start states, each after reset(): one step of `controller` on the reference
/// at t = 0, then `check(q, G(q))` with the arm's gravity there.
template <typename Check>
void first_steps_from_rest(Controller& controller, const adaptarm::plant::ArmModel& arm, Check check) {
  adaptarm::plant::ArmData data = arm.make_data();
  const Reference ref = sine_at_start();
  for (const Eigen::Vector2d& q0 : {Eigen::Vector2d(0.1, -0.1), Eigen::Vector2d(-0.7, 1.2)}) {
    Eigen::VectorXd q = q0, qd = Eigen::VectorXd::Zero(2), tau(2), gravity(2);
    arm.gravity(data, q, gravity);
    controller.reset();
    ASSERT_EQ(controller.step(0.0, q, qd, ref, 1e-3, tau), StepStatus::Ok);
    check(q, gravity);
  }
}
}  // namespace

// frame.start_blend > 0: the first step's weights hold the nominal G(q(0)) — Ĝ of the structured
// networks, f̂ itself of a per-joint network — whatever the start state; again after reset().
// PD + robust has no weights (f̂ = 0) and computed torque has the model already.
TEST(StartGravity, TheFirstEstimateHoldsTheNominalGravity) {
  const auto arm = std::make_shared<const adaptarm::plant::TwoLinkPaperArm>(adaptarm::plant::TwoLinkParams{});
  const Reference ref = sine_at_start();
  for (const char* type : {"rbf_smc", "rbf_global", "adaptive_fuzzy", "wavelet"}) {
    ControllerConfig config = fixed_gains(type);
    config.frame.start_blend = 1.0;
    auto controller = make_controller(config, 2, arm);
    first_steps_from_rest(*controller, *arm, [&](const Eigen::VectorXd& q, const Eigen::VectorXd& gravity) {
      const auto* structured = dynamic_cast<const RbfStructured*>(&controller->estimator());
      const Eigen::VectorXd held = structured ? structured->gravity_estimate() : controller->telemetry().f_hat;
      EXPECT_LT((held - gravity).norm(), 1e-12 * gravity.norm()) << type << " at q = " << q.transpose();
    });
  }
  ControllerConfig config = fixed_gains("pd_robust");
  config.frame.start_blend = 1.0;
  auto floor = make_controller(config, 2, arm);
  Eigen::VectorXd q = Eigen::Vector2d(0.1, -0.1), qd = Eigen::VectorXd::Zero(2), tau(2);
  ASSERT_EQ(floor->step(0.0, q, qd, ref, 1e-3, tau), StepStatus::Ok);
  EXPECT_EQ(floor->telemetry().f_hat.norm(), 0.0);
}

// rbf_smc.gravity_seed_slope: Ĝ's start also takes the nominal ∂G/∂q at q(0), so Ĝ is G to first
// order where the arm starts; off, only the value (its slope is whatever the zero weights give).
TEST(StartGravity, WithTheSlopeTheFirstEstimateHoldsGravityToFirstOrder) {
  const auto arm = std::make_shared<const adaptarm::plant::TwoLinkPaperArm>(adaptarm::plant::TwoLinkParams{});
  adaptarm::plant::ArmData data = arm->make_data();
  const Reference ref = sine_at_start();
  const Eigen::VectorXd q0 = Eigen::Vector2d(-0.7, 1.2);
  Eigen::MatrixXd slope(2, 2);  // the model's ∂G/∂q at q0
  for (int a = 0; a < 2; ++a) {
    Eigen::VectorXd plus = q0, minus = q0, g_plus(2), g_minus(2);
    plus[a] += 1e-6;
    minus[a] -= 1e-6;
    arm->gravity(data, plus, g_plus);
    arm->gravity(data, minus, g_minus);
    slope.col(a) = (g_plus - g_minus) / 2e-6;
  }
  Eigen::VectorXd gravity(2);
  arm->gravity(data, q0, gravity);
  for (const bool with_slope : {true, false}) {
    ControllerConfig config = fixed_gains("rbf_smc");
    config.frame.start_blend = 1.0;
    config.rbf_structured.gravity_seed_slope = with_slope;
    auto controller = make_controller(config, 2, arm);
    Eigen::VectorXd qd = Eigen::VectorXd::Zero(2), tau(2);
    ASSERT_EQ(controller->step(0.0, q0, qd, ref, 1e-3, tau), StepStatus::Ok);
    auto& structured = dynamic_cast<RbfStructured&>(controller->estimator());
    EXPECT_LT((structured.gravity_estimate() - gravity).norm(), 1e-9 * gravity.norm()) << "slope " << with_slope;
    // Ĝ's own slope, by differences of the seeded network (the weights do not move in estimate()).
    Eigen::MatrixXd estimated(2, 2);
    FrameSignals at(2);
    Eigen::VectorXd f_hat(2);
    for (int a = 0; a < 2; ++a) {
      at.q = q0;
      at.q[a] += 1e-5;
      structured.estimate(at, f_hat);
      const Eigen::VectorXd plus = structured.gravity_estimate();
      at.q[a] -= 2e-5;
      structured.estimate(at, f_hat);
      estimated.col(a) = (plus - structured.gravity_estimate()) / 2e-5;
    }
    if (with_slope) {
      EXPECT_LT((estimated - slope).norm(), 1e-6 * slope.norm()) << "seeded slope\n" << estimated << "\nmodel\n" << slope;
    } else {
      EXPECT_GT((estimated - slope).norm(), 0.1 * slope.norm()) << "the control case: the value alone leaves the slope";
    }
  }
}

TEST(StartGravity, WithoutTheArmModelIsRefused) {
  ControllerConfig config = fixed_gains();
  config.frame.start_blend = 1.0;
  try {
    make_controller(config, 2);
    ADD_FAILURE() << "accepted frame.start_blend without a model";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("frame.start_blend"), std::string::npos) << error.what();
  }
}

// frame.gravity_feedforward: f̂ = G_nom(q) + the estimator's output at every step. The networks
// see the same signals and adapt on the same s as without it (τ is not clamped here), so their
// weights move bit for bit as without, and f̂ differs by exactly the model's G(q).
TEST(GravityFeedforward, FHatIsTheNominalGravityPlusTheSameNetworks) {
  const auto arm = std::make_shared<const adaptarm::plant::TwoLinkPaperArm>(adaptarm::plant::TwoLinkParams{});
  adaptarm::plant::ArmData data = arm->make_data();
  const SineTrajectory reference(Eigen::Vector2d(0.5, 0.5), Eigen::Vector2d::Ones(), Eigen::Vector2d::Zero(),
                                 Eigen::Vector2d::Zero());
  for (const char* type : kLearningTypes) {
    ControllerConfig config = fixed_gains(type);
    auto without = make_controller(config, 2, arm);
    config.frame.gravity_feedforward = true;
    auto with = make_controller(config, 2, arm);
    Reference ref;
    Eigen::VectorXd q, qd, tau(2), gravity(2);
    for (int k = 0; k < 200; ++k) {
      const double t = 1e-3 * k;
      sample_state(2, t, q, qd);
      reference.evaluate(t, ref);
      ASSERT_EQ(without->step(t, q, qd, ref, 1e-3, tau), StepStatus::Ok);
      ASSERT_EQ(with->step(t, q, qd, ref, 1e-3, tau), StepStatus::Ok);
      arm->gravity(data, q, gravity);
      const Eigen::VectorXd added = with->telemetry().f_hat - without->telemetry().f_hat;
      ASSERT_LE((added - gravity).norm(), 1e-12 * (gravity.norm() + without->telemetry().f_hat.norm()))
          << type << " at step " << k;
    }
    for (int i = 0; i < with->estimator().weight_set_count(); ++i)
      EXPECT_EQ(with->estimator().weight_set(i).weights, without->estimator().weight_set(i).weights) << type << " set " << i;
  }
}

// With the feed-forward the start does not seed the weights with G (value or slope): the
// networks start from zero and f̂(0) is the model's G(q(0)) itself, again after reset().
TEST(GravityFeedforward, NoGravitySeedTheNetworksStartAtZero) {
  const auto arm = std::make_shared<const adaptarm::plant::TwoLinkPaperArm>(adaptarm::plant::TwoLinkParams{});
  for (const char* type : kLearningTypes) {
    ControllerConfig config = fixed_gains(type);
    config.frame.start_blend = 1.0;
    config.frame.gravity_feedforward = true;
    auto controller = make_controller(config, 2, arm);
    first_steps_from_rest(*controller, *arm, [&](const Eigen::VectorXd& q, const Eigen::VectorXd& gravity) {
      EXPECT_EQ(controller->telemetry().f_hat, gravity) << type << " at q = " << q.transpose();
      if (const auto* structured = dynamic_cast<const RbfStructured*>(&controller->estimator())) {
        EXPECT_EQ(structured->gravity_estimate().norm(), 0.0);
      }
    });
  }
}

// Computed torque's f̂ is the model's inverse dynamics, G included: the feed-forward adds nothing.
TEST(GravityFeedforward, ComputedTorqueCountsGravityOnce) {
  const auto arm = std::make_shared<const adaptarm::plant::TwoLinkPaperArm>(adaptarm::plant::TwoLinkParams{});
  const auto friction = adaptarm::plant::FrictionModel::uniform(2, {0.5, 0.1});
  const Reference ref = sine_at_start();
  ControllerConfig config = fixed_gains("computed_torque");
  auto without = make_controller(config, 2, arm, &friction);
  config.frame.gravity_feedforward = true;
  auto with = make_controller(config, 2, arm, &friction);
  Eigen::VectorXd q = Eigen::Vector2d(-0.7, 1.2), qd = Eigen::Vector2d(0.3, -0.2), tau_without(2), tau_with(2);
  ASSERT_EQ(without->step(0.0, q, qd, ref, 1e-3, tau_without), StepStatus::Ok);
  ASSERT_EQ(with->step(0.0, q, qd, ref, 1e-3, tau_with), StepStatus::Ok);
  EXPECT_EQ(tau_with, tau_without);
}

TEST(GravityFeedforward, WithoutTheArmModelIsRefused) {
  ControllerConfig config = fixed_gains();
  config.frame.gravity_feedforward = true;
  try {
    make_controller(config, 2);
    ADD_FAILURE() << "accepted frame.gravity_feedforward without a model";
  } catch (const std::invalid_argument& error) {
    EXPECT_EQ(std::string(error.what()),
              "frame.gravity_feedforward = true: needs the arm's nominal model (its G(q) is added to f̂ at every step)");
  }
}
