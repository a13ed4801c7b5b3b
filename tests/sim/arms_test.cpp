// Every shipped controller file, unchanged, on every shipped arm (SPEC §10.1): the gains follow
// the arm, so each tracks a sine with offsets without diverging; plus trajectories and start
// states the paper arm's defaults were not tuned on.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "adaptarm/config/run_config.hpp"
#include "adaptarm/sim/closed_loop.hpp"

namespace adaptarm::sim {
namespace {

const std::string kDir = ADAPTARM_CONFIG_DIR;
const char* kControllers[] = {"rbf_smc", "rbf_global", "adaptive_fuzzy", "wavelet", "pd_robust", "computed_torque"};
const char* kArms[] = {"two_link_paper", "two_link_paper_urdf", "three_link", "seven_dof"};

// A joint-space sine around a bent posture: amplitudes 0.2–0.3 rad, different frequencies per
// joint, offsets, and a start 0.05 rad off the reference.
config::ScenarioConfig sine_with_offsets(int n, double amplitude_scale, double omega_scale, double start_error) {
  config::ScenarioConfig s;
  s.name = "sine_offsets";
  s.duration = 8.0;
  s.metrics_window_start = 5.0;
  s.trajectory.type = "sine";
  s.trajectory.amplitude.resize(n);
  s.trajectory.omega.resize(n);
  s.trajectory.phase.assign(n, 0.0);
  s.trajectory.offset.resize(n);
  s.initial_q.resize(n);
  s.initial_qd.assign(n, 0.0);
  for (int i = 0; i < n; ++i) {
    s.trajectory.amplitude[i] = amplitude_scale * (i % 2 ? 0.2 : 0.3);
    s.trajectory.omega[i] = omega_scale * (0.8 + 0.1 * i);
    s.trajectory.offset[i] = i % 2 ? 0.4 : -0.2 * (i % 3);
    s.initial_q[i] = s.trajectory.offset[i] + (i % 2 ? -start_error : start_error);
  }
  return s;
}

// A scenario file any arm binds (no per-joint entries): the test sets the scenario itself.
std::string neutral_scenario_file() {
  static const std::string path = [] {
    const auto file = std::filesystem::temp_directory_path() / ("adaptarm_arms_" + std::to_string(::getpid()) + ".yaml");
    std::ofstream(file) << "name: sine_offsets\nduration: 8.0\n";
    return file.string();
  }();
  return path;
}

config::RunConfig arm_run(const std::string& arm, const std::string& controller) {
  config::RunConfig run = config::make_run_config(kDir + "/robots/" + arm + ".yaml",
                                                  kDir + "/controllers/" + controller + ".yaml",
                                                  neutral_scenario_file());
  run.scenario = config::bind_scenario(sine_with_offsets(run.robot.dof, 1.0, 1.0, 0.05), run.robot.dof);
  return run;
}

double worst_rms(const RunResult& r) {
  double worst = 0;
  for (const auto& j : r.metrics.joints) worst = std::max(worst, j.rms_error_after);
  return worst;
}

// Worst-joint RMS e after 5 s each controller must reach, from a stated claim (not from today's
// numbers; measured at the time of writing in brackets, so the margin is visible):
//   rbf_smc: SPEC §10.1's 0.01 rad, stated for the 7-DOF arm under a payload change and a
//     disturbance; a sine with offsets on any shipped arm is no harder [≤ 2.9 mrad];
//   computed_torque: the exact model, so only the zero-order hold and the integration remain:
//     1 mrad [≤ 0.15 mrad];
//   the learning baselines (adaptive_fuzzy, wavelet, rbf_global): 0.05 rad, a sixth of the
//     smallest amplitude: they learn the gravity the PD floor lacks [≤ 11.5 mrad];
//   pd_robust, no model of gravity: its static deflection G/(KΛ) is the floor, at most 43 mrad
//     on these arms; 0.1 rad is 2.3× the largest, where the old 1 rad let a gain derivation
//     20× too soft pass [16–43 mrad]. RBF global on the 3-link arm (its basis sees raw e, ė, q_d, …) learns little
//     there and is held to the same 0.1 rad [54 mrad].
// A controller change that moves one past its bound changes the claim here, with its reason.
double tracking_bound(const std::string& controller, const std::string& arm) {
  if (controller == "rbf_smc") return 0.01;
  if (controller == "computed_torque") return 0.001;
  if (controller == "pd_robust" || (controller == "rbf_global" && arm == "three_link")) return 0.1;
  return 0.05;
}

class EveryArm : public ::testing::TestWithParam<std::tuple<const char*, const char*>> {};

TEST_P(EveryArm, ShippedFileTracksASineWithOffsets) {
  const auto [arm, controller] = GetParam();
  const config::RunConfig run = arm_run(arm, controller);
  const RunResult r = run_closed_loop(run);
  ASSERT_FALSE(r.failed()) << arm << " × " << controller << ": " << r.metrics.failure;
  ASSERT_EQ(r.status, controller::StepStatus::Ok) << arm << " × " << controller << " stopped after " << r.steps;
  ASSERT_TRUE(r.final_q.allFinite() && r.final_qd.allFinite());
  EXPECT_LT(worst_rms(r), tracking_bound(controller, arm)) << arm << " × " << controller;
}

INSTANTIATE_TEST_SUITE_P(Shipped, EveryArm,
                         ::testing::Combine(::testing::ValuesIn(kArms), ::testing::ValuesIn(kControllers)),
                         [](const auto& param_info) {
                           return std::string(std::get<0>(param_info.param)) + "_" + std::get<1>(param_info.param);
                         });

// The paper arm with the shipped files on trajectories and start states other than the
// paper's: larger, faster sines with phases, and starts far off the reference.
class HeldOut : public ::testing::TestWithParam<const char*> {};

TEST_P(HeldOut, PaperArmTracksTrajectoriesItWasNotTunedOn) {
  const char* controller = GetParam();
  struct Case { double amplitude, omega, start_error; std::vector<double> phase; };
  const Case cases[] = {{1.6, 1.7, 0.05, {0.3, 1.1}}, {1.0, 2.5, 0.3, {0.0, 2.0}}, {2.0, 1.0, -0.4, {1.5, 0.0}}};
  for (const auto& c : cases) {
    config::RunConfig run = arm_run("two_link_paper", controller);
    config::ScenarioConfig s = sine_with_offsets(2, c.amplitude, c.omega, c.start_error);
    s.trajectory.phase = c.phase;
    s.initial_q = {s.trajectory.offset[0] + c.amplitude * 0.3 * std::sin(c.phase[0]) + c.start_error,
                   s.trajectory.offset[1] + c.amplitude * 0.2 * std::sin(c.phase[1]) - c.start_error};
    run.scenario = config::bind_scenario(s, 2);
    const RunResult r = run_closed_loop(run);
    ASSERT_FALSE(r.failed()) << controller << " amplitude×" << c.amplitude << ": " << r.metrics.failure;
    ASSERT_EQ(r.status, controller::StepStatus::Ok) << controller << " amplitude×" << c.amplitude;
    // Same bounds and reasons as the shipped-arm test [measured: rbf_smc ≤ 2.6 mrad, pd_robust
    // ≤ 14.5 mrad, the others ≤ 7.2 mrad].
    EXPECT_LT(worst_rms(r), tracking_bound(controller, "two_link_paper"))
        << controller << " amplitude×" << c.amplitude << " ω×" << c.omega;
  }
}

INSTANTIATE_TEST_SUITE_P(Shipped, HeldOut, ::testing::ValuesIn(kControllers));

// The paper runs' RBF-SMC default (Φ = 500, the paper's plain law) from start states it was not
// tuned on, far ones included (1–1.5 rad off the reference, 2 rad/s): the robustness pass of
// config/tune/paper_rbf_smc.yaml, as a test. Same bound and reason as above (0.05 rad: it fails on
// divergence, an e-stop, or the wrong equilibrium a too-high Φ settles on, ≈ 0.135 rad at
// Φ ≥ 1400; measured at Φ = 500: ≤ 2 mrad).
TEST(PaperRuns, RbfSmcDefaultTracksFromPerturbedStarts) {
  const config::RunConfig paper = config::load_run_config(kDir + "/runs/paper_nominal.yaml");
  ASSERT_EQ(paper.controller.type, "rbf_smc");
  struct Start { std::vector<double> q, qd; };
  const Start starts[] = {{{0.3, -0.4}, {0.5, -0.5}}, {{-1.0, -1.0}, {0.0, 0.0}}, {{1.5, 0.0}, {0.0, 0.0}},
                          {{0.1, -0.1}, {2.0, -2.0}}, {{0.8, 0.8}, {1.0, 1.0}}, {{-0.3, 0.3}, {0.0, 0.0}}};
  for (const auto& start : starts) {
    config::RunConfig run = paper;
    run.scenario.initial_q = start.q;
    run.scenario.initial_qd = start.qd;
    const RunResult r = run_closed_loop(run);
    const std::string label = "q(0) = [" + std::to_string(start.q[0]) + ", " + std::to_string(start.q[1]) + "]";
    ASSERT_FALSE(r.failed()) << label << ": " << r.metrics.failure;
    ASSERT_EQ(r.status, controller::StepStatus::Ok) << label;
    ASSERT_TRUE(r.final_q.allFinite() && r.final_qd.allFinite()) << label;
    EXPECT_LT(worst_rms(r), 0.05) << label;
  }
}

// The paper's disturbance case with K_s at the theory's bound (21 N·m) beside K_s = 1: the run file
// changes K_s alone, for every method, and the case still completes (figures: docs/control-law.md).
TEST(PaperRuns, KsAtTheTheorysBoundChangesOnlyKs) {
  for (const char* controller : kControllers) {
    const config::RunFiles files{"", kDir + "/controllers/" + controller + ".yaml", ""};
    const config::RunConfig base = config::load_run_config(kDir + "/runs/paper_disturbance.yaml", files);
    const config::RunConfig bound = config::load_run_config(kDir + "/runs/paper_disturbance_ks_bound.yaml", files);
    ASSERT_FALSE(bound.controller.frame.Ks.empty());
    EXPECT_EQ(base.controller.frame.Ks, std::vector<double>(base.controller.frame.Ks.size(), 1.0)) << controller;
    EXPECT_EQ(bound.controller.frame.Ks, std::vector<double>(bound.controller.frame.Ks.size(), 21.0)) << controller;
    EXPECT_EQ(bound.controller.frame.K, base.controller.frame.K) << controller;
    EXPECT_EQ(bound.controller.frame.lambda, base.controller.frame.lambda) << controller;
    EXPECT_EQ(bound.controller.frame.phi, base.controller.frame.phi) << controller;
    EXPECT_EQ(bound.scenario.name, base.scenario.name) << controller;
  }
  const RunResult r = run_closed_loop(config::load_run_config(kDir + "/runs/paper_disturbance_ks_bound.yaml"));
  ASSERT_FALSE(r.failed()) << r.metrics.failure;
  EXPECT_LT(worst_rms(r), 0.05);  // the bound of the tests above
}

// SPEC §10.1 target: RBF-SMC structured ≤ 0.01 rad RMS per joint after 5 s on the 7-DOF sine
// case, also with the payload change on the last link and the disturbance sized to the arm (the
// shipped runs, shipped controller file unchanged).
class SevenDof : public ::testing::TestWithParam<const char*> {};

TEST_P(SevenDof, RbfSmcMeetsTheTrackingTarget) {
  const config::RunConfig run = config::load_run_config(kDir + "/runs/seven_dof_" + GetParam() + ".yaml");
  ASSERT_EQ(run.controller.type, "rbf_smc");
  const RunResult r = run_closed_loop(run);
  ASSERT_FALSE(r.failed()) << r.metrics.failure;
  for (std::size_t i = 0; i < r.metrics.joints.size(); ++i)
    EXPECT_LE(r.metrics.joints[i].rms_error_after, 0.01) << "joint " << i + 1;
}

INSTANTIATE_TEST_SUITE_P(ShippedRuns, SevenDof, ::testing::Values("nominal", "payload", "disturbance"));

}  // namespace
}  // namespace adaptarm::sim
