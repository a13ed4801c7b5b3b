// The in-process closed loop: deterministic, events at the right step, the paper cases sane.
#include <gtest/gtest.h>

#include <limits>

#include "adaptarm/config/run_config.hpp"
#include "adaptarm/sim/closed_loop.hpp"

namespace adaptarm::sim {
namespace {

const std::string kDir = ADAPTARM_CONFIG_DIR;

config::RunConfig paper_run(const std::string& scenario, const std::string& controller) {
  return config::make_run_config(kDir + "/robots/two_link_paper.yaml", kDir + "/controllers/" + controller + ".yaml",
                                 kDir + "/scenarios/" + scenario + ".yaml");
}

TEST(ClosedLoop, IsDeterministic) {
  auto run = paper_run("paper_disturbance", "rbf_smc");
  run.scenario.duration = 6.0;  // past the disturbance onset at 5 s
  const RunResult a = run_closed_loop(run);
  const RunResult b = run_closed_loop(run);
  ASSERT_EQ(a.steps, 6000u);
  // Bitwise: same code, same inputs, no hidden state (random seeds, clocks) in the math.
  EXPECT_EQ(a.final_q, b.final_q);
  EXPECT_EQ(a.final_qd, b.final_qd);
}

TEST(ClosedLoop, ComputedTorqueTracksThePaperCase) {
  const RunResult r = run_closed_loop(paper_run("paper_nominal", "computed_torque"));
  EXPECT_EQ(r.status, controller::StepStatus::Ok);
  // With the exact model only T_d = 0.5 sin t and the ZOH remain; K = 20, Λ = 5 reduce a
  // 0.5 N·m disturbance on M ≈ 2..8 kg·m² to well below 10 mrad after the transient.
  for (const auto& j : r.metrics.joints) EXPECT_LT(j.rms_error_after, 1e-2);
}

TEST(ClosedLoop, PayloadEventFiresAtItsStep) {
  auto run = paper_run("paper_nominal", "pd_robust");
  run.scenario.duration = 0.01;
  run.scenario.payloads.push_back({0.005, 1, 1.0});
  std::vector<double> payload_seen;
  run_closed_loop(run, [&](const StepView& v) { payload_seen.push_back(v.plant.payloads()[1]); });
  ASSERT_EQ(payload_seen.size(), 10u);
  // Steps 0..4 see no payload (t_k < 5 ms); from step 5 (t = 5 ms) on it is on.
  for (size_t k = 0; k < 5; ++k) EXPECT_EQ(payload_seen[k], 0.0) << k;
  for (size_t k = 5; k < 10; ++k) EXPECT_EQ(payload_seen[k], 1.0) << k;
}

TEST(ClosedLoop, DisturbanceStartsAtItsTime) {
  auto run = paper_run("paper_disturbance", "pd_robust");
  run.scenario.duration = 5.01;
  std::vector<double> seen;
  run_closed_loop(run, [&](const StepView& v) {
    if (v.seq >= 4995) seen.push_back(v.plant.truth().disturbance[0]);
  });
  ASSERT_EQ(seen.size(), 15u);
  // Before 5 s only the plant's own 0.5 sin t (|·| ≤ 0.5); at t ≥ 5 s the 20 sin(10 t) adds in
  // (|20 sin(50.05)| ≈ 5.5 at 5.005 s, far above 0.5).
  for (size_t k = 0; k < 5; ++k) EXPECT_LE(std::abs(seen[k]), 0.5 + 1e-12);
  EXPECT_GT(std::abs(seen[10]), 1.0);
}

TEST(ClosedLoop, UrdfArmGivesTheSameRunAsTheAnalyticArm) {
  auto analytic = paper_run("paper_nominal", "pd_robust");
  auto urdf = config::make_run_config(kDir + "/robots/two_link_paper_urdf.yaml", kDir + "/controllers/pd_robust.yaml",
                                      kDir + "/scenarios/paper_nominal.yaml");
  analytic.scenario.duration = urdf.scenario.duration = 1.0;
  const RunResult a = run_closed_loop(analytic), u = run_closed_loop(urdf);
  // Models agree to ~1e-9 (plant tests); over 1000 stable closed-loop steps that stays ≲ 1e-7.
  EXPECT_LT((a.final_q - u.final_q).norm(), 1e-6);
}

// SPEC §11: what the supervisor of a distributed run would e-stop on fails the in-process run at
// the same step, naming limit, joint and value.
TEST(ClosedLoop, ASafetyLimitBreachFailsTheRunAtThatStep) {
  auto run = paper_run("paper_nominal", "pd_robust");
  run.robot.safety.tracking_error = {0.05};  // q(0) = [0.1, -0.1] vs q_d(0) = 0: broken at step 0
  run.controller.frame.start_blend = 0;      // (the shipped file's reference would start at q(0))
  const RunResult r = run_closed_loop(run);
  ASSERT_TRUE(r.failed());
  EXPECT_EQ(r.steps, 0u);
  EXPECT_EQ(r.metrics.failure.rfind("e-stop at step 0: tracking_error limit on joint 1: |e| = 0.1 rad > 0.05 rad", 0), 0u)
      << r.metrics.failure;
}

TEST(ClosedLoop, ADivergingLoopFailsNamingStepAndJoint) {
  auto run = paper_run("paper_nominal", "pd_robust");
  // No limits to stop it first: the loop must report the divergence itself.
  const double inf = std::numeric_limits<double>::infinity();
  run.robot.safety.torque = run.robot.safety.velocity = run.robot.safety.tracking_error = {inf};
  // Nor a torque clamp (the paper arm's 500 N·m would bound the growth to linear).
  run.robot.effort_limit = run.controller.frame.effort_limit = {inf, inf};
  // K·T/m ≈ 1e5 · 1e-3 / 2 = 50 ≫ 2: the discrete loop is unstable, |q̇| grows ~50× per step.
  // The controller would refuse that gain for this arm (its discrete-time check), so it is told
  // the arm is 10⁶ times heavier than it is.
  run.controller.frame.K = {1e5};
  run.controller.arm.lightest_inertia *= 1e6;
  const RunResult r = run_closed_loop(run);
  ASSERT_TRUE(r.failed());
  EXPECT_LT(r.steps, 1000u);
  EXPECT_EQ(r.status, controller::StepStatus::NonFiniteState);
  EXPECT_EQ(r.metrics.failure.rfind("diverged at step " + std::to_string(r.steps) + ": non-finite state on joint ", 0), 0u)
      << r.metrics.failure;
}

TEST(ClosedLoop, ACompletedRunHasNoFailure) {
  auto run = paper_run("paper_nominal", "computed_torque");
  run.scenario.duration = 0.5;
  const RunResult r = run_closed_loop(run);
  EXPECT_FALSE(r.failed()) << r.metrics.failure;
  EXPECT_EQ(r.steps, 500u);
}

}  // namespace
}  // namespace adaptarm::sim
