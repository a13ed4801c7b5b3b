#include <gtest/gtest.h>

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
