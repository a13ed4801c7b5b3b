// Each safety limit trips, names itself, the joint and the value; within limits nothing trips.
#include <gtest/gtest.h>

#include <limits>

#include "adaptarm/supervisor/safety_monitor.hpp"

namespace adaptarm::supervisor {
namespace {

SafetyMonitor monitor() {
  SafetyLimits l = SafetyLimits::unbounded(2);
  l.torque << 100, 50;
  l.position_min << -1, -2;
  l.position_max << 1, 2;
  l.velocity << 3, 4;
  l.tracking_error << 0.1, 0.2;
  return SafetyMonitor(l);
}

const Eigen::Vector2d kZero(0, 0);

TEST(SafetyMonitor, WithinLimitsNothingTrips) {
  const auto m = monitor();
  EXPECT_FALSE(m.check_state(Eigen::Vector2d(0.9, -1.9), Eigen::Vector2d(2.9, -3.9), Eigen::Vector2d(99, -49)));
  EXPECT_FALSE(m.check_tracking(Eigen::Vector2d(0.09, -0.19)));
}

TEST(SafetyMonitor, EachLimitTripsAndSaysWhichJointAndValue) {
  const auto m = monitor();
  using L = SafetyBreach::Limit;
  struct Case {
    Eigen::Vector2d q, qd, tau;
    L limit;
    int joint;
    double value, bound;
  };
  const Case cases[] = {
      {{0, 0}, {0, 0}, {0, 60}, L::Torque, 1, 60, 50},
      {{-1.5, 0}, {0, 0}, {0, 0}, L::PositionMin, 0, -1.5, -1},
      {{0, 2.5}, {0, 0}, {0, 0}, L::PositionMax, 1, 2.5, 2},
      {{0, 0}, {-3.5, 0}, {0, 0}, L::Velocity, 0, 3.5, 3},
  };
  for (const auto& c : cases) {
    const auto b = m.check_state(c.q, c.qd, c.tau);
    ASSERT_TRUE(b) << to_string(c.limit);
    EXPECT_EQ(b->limit, c.limit);
    EXPECT_EQ(b->joint, c.joint);
    EXPECT_DOUBLE_EQ(b->value, c.value);
    EXPECT_DOUBLE_EQ(b->bound, c.bound);
    EXPECT_NE(b->describe().find(to_string(c.limit) + " limit on joint " + std::to_string(c.joint + 1)),
              std::string::npos)
        << b->describe();
  }
  const auto e = m.check_tracking(Eigen::Vector2d(0, -0.25));
  ASSERT_TRUE(e);
  EXPECT_EQ(e->limit, L::TrackingError);
  EXPECT_EQ(e->joint, 1);
  EXPECT_NE(e->describe().find("|e| = 0.25 rad > 0.2 rad"), std::string::npos) << e->describe();
}

TEST(SafetyMonitor, NanStateAndWrongSizeTrip) {
  const auto m = monitor();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto b = m.check_state(Eigen::Vector2d(0, nan), kZero, kZero);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->limit, SafetyBreach::Limit::NonFinite);
  EXPECT_EQ(b->joint, 1);
  EXPECT_TRUE(m.check_state(Eigen::Vector3d(0, 0, 0), kZero, kZero));
}

TEST(SafetyMonitor, BadLimitsAreRefused) {
  SafetyLimits l = SafetyLimits::unbounded(2);
  l.velocity[1] = -1;
  EXPECT_THROW(SafetyMonitor{l}, std::invalid_argument);
  l = SafetyLimits::unbounded(2);
  l.torque = Eigen::VectorXd::Ones(3);
  EXPECT_THROW(SafetyMonitor{l}, std::invalid_argument);
  l = SafetyLimits::unbounded(2);
  l.position_min[0] = 1;
  l.position_max[0] = 0;
  EXPECT_THROW(SafetyMonitor{l}, std::invalid_argument);
}

// A manual e-stop is the operator's, not a measurement's: never "non-finite state on joint 0".
TEST(SafetyBreach, OperatorAndWrongSizeStatesSayWhatHappened) {
  const SafetyBreach manual = SafetyBreach::operator_request();
  EXPECT_EQ(manual.limit, SafetyBreach::Limit::Operator);
  EXPECT_EQ(manual.joint, -1);
  EXPECT_EQ(manual.describe(), "operator e-stop (estop parameter set to 1)");
  EXPECT_EQ(to_string(SafetyBreach::Limit::Operator), "operator");
  const SafetyMonitor monitor(SafetyLimits::unbounded(2));
  const auto wrong_size = monitor.check_state(Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(3));
  ASSERT_TRUE(wrong_size);
  EXPECT_EQ(wrong_size->describe(), "wrong-size state: 3 values for 2 joints");
}

}  // namespace
}  // namespace adaptarm::supervisor
