#include <gtest/gtest.h>

#include <cmath>

#include "adaptarm/metrics/run_metrics.hpp"
#include "adaptarm/metrics/tables.hpp"

namespace adaptarm::metrics {
namespace {

// Known closed forms: the metrics of simple signals can be computed by hand, so every bound below
// is round-off only (1e-12 relative), not a tuned tolerance.
TEST(MetricsAccumulator, ConstantErrorGivesItsAbsoluteValue) {
  MetricsAccumulator acc(2, 1e-3, 0.5);
  Eigen::VectorXd e(2), tau(2);
  e << 0.1, -0.2;
  tau << 3.0, -4.0;
  for (int k = 0; k <= 1000; ++k) acc.add(k * 1e-3, e, tau);
  const RunMetrics m = acc.finish("c", "s");
  ASSERT_EQ(m.joints.size(), 2u);
  EXPECT_NEAR(m.joints[0].rms_error, 0.1, 1e-12);
  EXPECT_NEAR(m.joints[1].rms_error_after, 0.2, 1e-12);
  EXPECT_NEAR(m.joints[1].max_error, 0.2, 1e-12);
  EXPECT_NEAR(m.joints[0].rms_torque, 3.0, 1e-12);
  EXPECT_NEAR(m.joints[1].peak_torque, 4.0, 1e-12);
  EXPECT_EQ(m.joints[0].torque_tv, 0.0);
  EXPECT_NEAR(m.joints[0].iae, 1001 * 1e-3 * 0.1, 1e-12);
  EXPECT_NEAR(m.duration, 1.0, 1e-12);
}

TEST(MetricsAccumulator, WindowSeparatesTransientFromSteadyPart) {
  MetricsAccumulator acc(1, 0.1, 1.0);
  Eigen::VectorXd e(1), tau = Eigen::VectorXd::Zero(1);
  for (int k = 0; k <= 20; ++k) {
    e[0] = k < 10 ? 1.0 : 0.01;  // large before t = 1 s, small after
    acc.add(k * 0.1, e, tau);
  }
  const RunMetrics m = acc.finish("c", "s");
  EXPECT_NEAR(m.joints[0].max_error, 1.0, 1e-12);
  EXPECT_NEAR(m.joints[0].max_error_after, 0.01, 1e-12);
  EXPECT_NEAR(m.joints[0].rms_error_after, 0.01, 1e-12);
  EXPECT_GT(m.joints[0].rms_error, 0.5);
}

TEST(MetricsAccumulator, TotalVariationPerSecondOfAlternatingTorque) {
  // τ alternates ±1 every step: each step changes by 2, so TV = 2 · steps / duration.
  MetricsAccumulator acc(1, 1e-3, 0);
  Eigen::VectorXd e = Eigen::VectorXd::Zero(1), tau(1);
  for (int k = 0; k <= 1000; ++k) {
    tau[0] = (k % 2) ? 1.0 : -1.0;
    acc.add(k * 1e-3, e, tau);
  }
  EXPECT_NEAR(acc.finish("c", "s").joints[0].torque_tv, 2000.0, 1e-9);
}

TEST(MetricsAccumulator, RejectsWrongSizesAndBadPeriod) {
  EXPECT_THROW(MetricsAccumulator(0, 1e-3, 0), std::invalid_argument);
  EXPECT_THROW(MetricsAccumulator(1, 0, 0), std::invalid_argument);
  MetricsAccumulator acc(2, 1e-3, 0);
  EXPECT_THROW(acc.add(0, Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(2)), std::invalid_argument);
}

TEST(Tables, CsvAndMarkdownHaveOneRowPerJoint) {
  MetricsAccumulator acc(2, 1e-3, 0);
  acc.add(0, Eigen::VectorXd::Ones(2), Eigen::VectorXd::Ones(2));
  const std::vector<RunMetrics> runs{acc.finish("rbf_smc", "paper_nominal")};
  const std::string csv = to_csv(runs);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);  // header + 2 joints
  EXPECT_NE(csv.find("rbf_smc,paper_nominal,2,"), std::string::npos);
  const std::string md = to_markdown(runs);
  EXPECT_NE(md.find("| paper_nominal | rbf_smc | 1 |"), std::string::npos);
}

TEST(Tables, AFailedRunIsMarkedAndItsReasonEscapedInCsv) {
  MetricsAccumulator acc(1, 1e-3, 0);
  acc.add(0, Eigen::VectorXd::Ones(1), Eigen::VectorXd::Ones(1));
  RunMetrics failed = acc.finish("wavelet", "seven_dof_nominal");
  failed.failure = "e-stop at step 2: velocity limit on joint 7, \"q̇\"";
  RunMetrics ok = acc.finish("pd_robust", "seven_dof_nominal");
  const std::string csv = to_csv({failed, ok});
  EXPECT_NE(csv.find(",\"e-stop at step 2: velocity limit on joint 7, \"\"q̇\"\"\"\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find("pd_robust,seven_dof_nominal,1,"), std::string::npos);
  EXPECT_EQ(csv.substr(csv.size() - 2), ",\n");  // a completed run: empty failure column
  const std::string md = to_markdown({failed, ok});
  EXPECT_NE(md.find("| seven_dof_nominal | wavelet **FAILED** | 1 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| seven_dof_nominal | pd_robust | 1 |"), std::string::npos) << md;
  EXPECT_NE(md.find("- seven_dof_nominal × wavelet: e-stop at step 2"), std::string::npos) << md;
}

}  // namespace
}  // namespace adaptarm::metrics
