#include <gtest/gtest.h>

#include <stdexcept>

#include "adaptarm/controller/trajectory.hpp"

using namespace adaptarm::controller;

namespace {
// Central differences of q and q̇ against the analytic q̇ and q̈. With h = 1e-5 the truncation
// error is O(h² |q'''|) ≈ 1e-10 for these amplitudes and the rounding error O(ε/h) ≈ 1e-11·|q|;
// a 1e-6 bound sits far above both and far below any formula error (O(1)).
void expect_consistent_derivatives(const Trajectory& trajectory, double t) {
  constexpr double h = 1e-5, tolerance = 1e-6;
  Reference before, at, after;
  trajectory.evaluate(t - h, before);
  trajectory.evaluate(t, at);
  trajectory.evaluate(t + h, after);
  for (int i = 0; i < trajectory.dof(); ++i) {
    EXPECT_NEAR((after.q[i] - before.q[i]) / (2 * h), at.qd[i], tolerance) << "joint " << i << " t " << t;
    EXPECT_NEAR((after.qd[i] - before.qd[i]) / (2 * h), at.qdd[i], tolerance) << "joint " << i << " t " << t;
  }
}
}  // namespace

TEST(SineTrajectory, PaperReferenceValues) {
  const SineTrajectory paper = SineTrajectory::paper(2);
  Reference r;
  paper.evaluate(1.0, r);
  EXPECT_DOUBLE_EQ(r.q[0], 0.5 * std::sin(1.0));
  EXPECT_DOUBLE_EQ(r.qd[1], 0.5 * std::cos(1.0));
  EXPECT_DOUBLE_EQ(r.qdd[1], -0.5 * std::sin(1.0));
}

TEST(SineTrajectory, DerivativesMatchFiniteDifferences) {
  const SineTrajectory sine(Eigen::Vector3d(0.5, 1.2, 0.1), Eigen::Vector3d(1, 3, 7),
                            Eigen::Vector3d(0, 0.3, -1), Eigen::Vector3d(0, 0.2, -0.4));
  for (double t : {0.0, 0.37, 2.5, 9.9}) expect_consistent_derivatives(sine, t);
}

TEST(SineTrajectory, RejectsMismatchedSizes) {
  EXPECT_THROW(SineTrajectory(Eigen::Vector2d(1, 1), Eigen::Vector3d(1, 1, 1), Eigen::Vector2d::Zero(),
                              Eigen::Vector2d::Zero()),
               std::invalid_argument);
}

TEST(MinimumJerkTrajectory, DerivativesMatchFiniteDifferences) {
  const MinimumJerkTrajectory path({Eigen::Vector2d(0, 0), Eigen::Vector2d(1, -0.5), Eigen::Vector2d(0.2, 0.3)},
                                   {2.0, 1.5});
  for (double t : {0.3, 1.0, 1.9, 2.4, 3.2}) expect_consistent_derivatives(path, t);
}

TEST(MinimumJerkTrajectory, RestToRestThroughWaypoints) {
  const MinimumJerkTrajectory path({Eigen::Vector2d(0, 0), Eigen::Vector2d(1, -0.5)}, {2.0});
  Reference r;
  path.evaluate(2.0, r);
  EXPECT_DOUBLE_EQ(r.q[0], 1.0);
  EXPECT_DOUBLE_EQ(r.qd[0], 0.0);
  path.evaluate(1.0, r);  // the quintic is symmetric: halfway at half time
  EXPECT_NEAR(r.q[1], -0.25, 1e-15);
  path.evaluate(-1.0, r);
  EXPECT_DOUBLE_EQ(r.q[1], 0.0);
  EXPECT_DOUBLE_EQ(path.total_duration(), 2.0);
}

TEST(MinimumJerkTrajectory, RejectsBadDurations) {
  try {
    MinimumJerkTrajectory({Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1)}, {-1.0});
    FAIL() << "accepted a negative duration";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("durations[0]"), std::string::npos) << e.what();
  }
  EXPECT_THROW(MinimumJerkTrajectory({Eigen::Vector2d(0, 0)}, {}), std::invalid_argument);
}
