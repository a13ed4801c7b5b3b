#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "adaptarm/controller/config.hpp"
#include "adaptarm/controller/sliding_frame.hpp"

using namespace adaptarm::controller;

namespace {
FrameGains gains(BoundaryLayer layer, double phi = 0.1) {
  FrameConfig config;
  config.lambda = {5, 3};
  config.K = {20, 10};
  config.Ks = {1, 2};
  config.boundary_layer = layer;
  config.phi = phi;
  config.effort_limit = {100, 3};
  return make_frame_gains(config, 2);
}
}  // namespace

TEST(SlidingFrame, ErrorsFollowPaperEquations12And13) {
  const SlidingFrame frame(2, gains(BoundaryLayer::Sign));
  FrameSignals x(2);
  x.q << 0.1, -0.2;
  x.qd << 0.3, 0.4;
  x.q_d << 0.5, 0.0;
  x.qd_d << 1.0, -1.0;
  x.qdd_d << 2.0, 0.5;
  frame.compute_errors(x);
  EXPECT_DOUBLE_EQ(x.e[0], 0.4);
  EXPECT_DOUBLE_EQ(x.ed[1], -1.4);
  EXPECT_DOUBLE_EQ(x.s[0], 0.7 + 5 * 0.4);
  EXPECT_DOUBLE_EQ(x.qd_r[1], -1.0 + 3 * 0.2);
  EXPECT_DOUBLE_EQ(x.qdd_r[0], 2.0 + 5 * 0.7);
}

TEST(SlidingFrame, TorqueIsEstimatePlusPdPlusRobustClamped) {
  const SlidingFrame frame(2, gains(BoundaryLayer::Saturation, 0.5));
  FrameSignals x(2);
  x.s << 0.25, 1.0;
  Eigen::VectorXd f_hat(2), robust(2), tau(2);
  f_hat << 10, 0;
  frame.compute_torque(x, f_hat, robust, tau);
  EXPECT_DOUBLE_EQ(robust[0], 1 * 0.5);  // sat(0.25/0.5)
  EXPECT_DOUBLE_EQ(tau[0], 10 + 20 * 0.25 + 0.5);
  EXPECT_DOUBLE_EQ(tau[1], 3.0);         // 10 + 2 = 12 clamped to the 3 N·m limit
}

TEST(SlidingFrame, SwitchingFunctions) {
  EXPECT_EQ(SlidingFrame(2, gains(BoundaryLayer::Sign)).switching(-0.001), -1.0);
  EXPECT_EQ(SlidingFrame(2, gains(BoundaryLayer::Sign)).switching(0.0), 0.0);
  EXPECT_DOUBLE_EQ(SlidingFrame(2, gains(BoundaryLayer::Tanh, 0.1)).switching(0.05), std::tanh(0.5));
  EXPECT_DOUBLE_EQ(SlidingFrame(2, gains(BoundaryLayer::Saturation, 0.1)).switching(-3.0), -1.0);
}

TEST(SlidingFrame, RejectsBadGainsNamingTheField) {
  FrameGains bad = gains(BoundaryLayer::Tanh);
  bad.K[1] = -1;
  try {
    SlidingFrame frame(2, bad);
    FAIL() << "negative K accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("frame.K[1] = -1"), std::string::npos) << e.what();
  }
  FrameConfig wrong_size;
  wrong_size.lambda = {1, 2, 3};
  EXPECT_THROW(make_frame_gains(wrong_size, 2), std::invalid_argument);
}

// The blended reference starts at the measured state (e = ė = s = 0, q̈_r = q̈_d at the first
// step), is C² (its derivatives are the finite differences of q_d' and q̇_d'), and is q_d itself
// from t₀ + T_b on.
TEST(StartBlend, StartsAtTheMeasuredStateAndEndsOnTheReference) {
  const double duration = 0.5, t0 = 0.2;
  const Eigen::Vector2d q0(0.3, -0.1), qd0(0.0, 0.4);
  auto reference = [](double t, FrameSignals& x) {  // q_d = 0.5 sin t, −0.2 cos 2t
    x.q_d << 0.5 * std::sin(t), -0.2 * std::cos(2 * t);
    x.qd_d << 0.5 * std::cos(t), 0.4 * std::sin(2 * t);
    x.qdd_d << -0.5 * std::sin(t), 0.8 * std::cos(2 * t);
  };
  const SlidingFrame frame(2, gains(BoundaryLayer::Tanh));
  StartBlend blend(2);
  FrameSignals x(2);
  x.q = q0;
  x.qd = qd0;
  reference(t0, x);
  const Eigen::Vector2d qdd_d0 = x.qdd_d;
  blend.apply(t0, duration, x);
  frame.compute_errors(x);
  EXPECT_LT(x.e.norm(), 1e-15);
  EXPECT_LT(x.ed.norm(), 1e-15);
  EXPECT_LT(x.s.norm(), 1e-15);
  EXPECT_LT((x.qdd_r - qdd_d0).norm(), 1e-15);

  auto blended = [&](double t) {
    FrameSignals y(2);
    reference(t, y);
    blend.apply(t, duration, y);
    return y;
  };
  const double h = 1e-6;
  for (const double t : {0.25, 0.4, 0.55, 0.69}) {
    const FrameSignals before = blended(t - h), at = blended(t), after = blended(t + h);
    EXPECT_LT(((after.q_d - before.q_d) / (2 * h) - at.qd_d).norm(), 1e-7) << "t = " << t;
    EXPECT_LT(((after.qd_d - before.qd_d) / (2 * h) - at.qdd_d).norm(), 1e-6) << "t = " << t;
  }
  for (const double t : {t0 + duration + 1e-9, 1.0, 3.0}) {  // the reference itself, bit for bit
    FrameSignals plain(2);
    reference(t, plain);
    const FrameSignals y = blended(t);
    EXPECT_EQ(y.q_d, plain.q_d);
    EXPECT_EQ(y.qd_d, plain.qd_d);
    EXPECT_EQ(y.qdd_d, plain.qdd_d);
  }
  // Just before the end the offset is all but gone (h₀, h₁ and their derivatives → 0 at τ = 1).
  FrameSignals plain(2);
  reference(t0 + duration - 1e-4, plain);
  EXPECT_LT((blended(t0 + duration - 1e-4).q_d - plain.q_d).norm(), 1e-9);
}

TEST(StartBlend, OffDoesNothingAndResetCapturesAgain) {
  StartBlend blend(1);
  FrameSignals x(1);
  x.q << 1.0;
  x.q_d << 0.0;
  blend.apply(0.0, 0.0, x);  // T_b = 0: off
  EXPECT_EQ(x.q_d[0], 0.0);
  blend.apply(0.0, 1.0, x);
  EXPECT_DOUBLE_EQ(x.q_d[0], 1.0);
  x.q << 2.0;
  x.q_d << 0.0;
  blend.apply(0.0, 1.0, x);  // the offset captured at the first call stays
  EXPECT_DOUBLE_EQ(x.q_d[0], 1.0);
  blend.reset();
  x.q_d << 0.0;
  blend.apply(0.0, 1.0, x);
  EXPECT_DOUBLE_EQ(x.q_d[0], 2.0);
}

TEST(StartBlend, NegativeOrNonFiniteDurationIsRefused) {
  FrameConfig config;
  config.lambda = {5};
  config.K = {20};
  config.Ks = {1};
  for (const double bad : {-0.1, std::numeric_limits<double>::infinity()}) {
    config.start_blend = bad;
    try {
      SlidingFrame frame(1, make_frame_gains(config, 1));
      ADD_FAILURE() << "accepted start_blend = " << bad;
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find("frame.start_blend"), std::string::npos) << error.what();
    }
  }
}
