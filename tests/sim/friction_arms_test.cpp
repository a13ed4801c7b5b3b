// Every controller file × every shipped arm (config/robots and config/robots/public, the second
// held-out set's Panda and UR3e included) × both
// friction levels of the held-out campaign (low, and the same Coulomb + viscous on every joint) on
// both plants (KDL/RK4 and MuJoCo, which steps the URDF arms): the campaign's first random case of
// each arm (SPEC §10.1).
#include <gtest/gtest.h>

#include <algorithm>

#include "adaptarm/sim/campaign.hpp"
#include "adaptarm/sim/closed_loop.hpp"

namespace adaptarm::sim {
namespace {

const std::string kDir = ADAPTARM_CONFIG_DIR;
const char* kControllers[] = {"rbf_smc", "rbf_global", "adaptive_fuzzy", "wavelet", "pd_robust", "computed_torque"};
const char* kArms[] = {"two_link_paper",     "two_link_paper_urdf", "three_link",          "seven_dof",
                       "public/kuka_iiwa14", "public/kuka_lwr4",    "public/ur5e",         "public/kinova_gen3",
                       "public/franka_panda", "public/ur3e"};
const char* kUrdfArms[] = {"two_link_paper_urdf", "three_link",         "seven_dof",          "public/kuka_iiwa14",
                           "public/kuka_lwr4",    "public/ur5e",        "public/kinova_gen3", "public/franka_panda",
                           "public/ur3e"};  // MuJoCo steps a URDF

// config/campaign/heldout.yaml's levels and trajectory ranges, one draw per arm.
config::CampaignConfig campaign(const std::string& arm, const std::string& plant) {
  config::CampaignConfig c;
  c.source_file = "friction_arms_test";
  c.cases_per_arm = 1;
  c.plants = {plant};
  c.arms = {kDir + "/robots/" + arm + ".yaml"};
  c.friction = {{"low", {0.01, 0.03}, {0.005, 0.02}}, {"uniform", {0.2, 0.3}, {0.1, 0.5}}};
  return c;
}

class FrictionLevels
    : public ::testing::TestWithParam<std::tuple<const char*, const char*, int, std::string>> {};

// ARM_CONTROLLER_LEVEL_PLANT, the arm's folder separator made a '_' (gtest names allow no '/').
std::string case_name(const ::testing::TestParamInfo<FrictionLevels::ParamType>& info) {
  std::string arm = std::get<0>(info.param);
  std::replace(arm.begin(), arm.end(), '/', '_');
  return arm + "_" + std::get<1>(info.param) + (std::get<2>(info.param) ? "_uniform_" : "_low_") + std::get<3>(info.param);
}

// Runs the baselines do not complete, measured on the first random case (rk4 plant) and not
// hidden: on the Kinova Gen3 at low friction its 0.87 rad/s joint 3 is crossed by RBF global while
// it learns (on both plants). Before the shipped files fed the nominal G(q) forward
// (docs/control-law.md, "Nominal gravity + learnt residual") PD + robust crossed it at 0.08 s
// (nothing held gravity), the wavelet network at 0.15 s and AF at 2.4 s; with it they complete. The exact
// model's sgn(q̇) feedforward chatters on the lightest wrists (UR5e 2.6e-4, Gen3 3.7e-4, UR3e 1.4e-4 kg·m²:
// 2 F_c T/m ≥ 1.3 rad/s per period) up to their velocity limit at uniform friction.
bool known_failure(const std::string& arm, const std::string& controller, int level) {
  if (arm == "public/kinova_gen3" && level == 0) return controller == "rbf_global";
  if (level == 1 && controller == "computed_torque")
    return arm == "public/ur5e" || arm == "public/kinova_gen3" || arm == "public/ur3e";
  return false;
}

TEST_P(FrictionLevels, ShippedFileTracksTheFirstRandomCase) {
  const auto [arm, controller, level, plant] = GetParam();
  const std::string name = controller;
  const config::CampaignConfig c = campaign(arm, plant);
  const CampaignCase which{0, level, 0, 0, arm};
  const config::RunConfig run = campaign_run(c, which, kDir + "/controllers/" + controller + ".yaml");
  const RunResult r = run_closed_loop(run);
  const std::string what = std::string(arm) + " × " + controller + " × " + c.friction[level].name + " × " + plant;
  if (known_failure(arm, name, level)) {
    // A measured failure is still asserted, not skipped: the safety limits must stop it (an e-stop,
    // never a divergence), and a case that starts to pass must leave known_failure().
    ASSERT_TRUE(r.failed()) << what << " now completes: remove it from known_failure()";
    EXPECT_EQ(r.metrics.failure.rfind("e-stop", 0), 0u) << what << ": " << r.metrics.failure;
    return;
  }
  ASSERT_FALSE(r.failed()) << what << ": " << r.metrics.failure;  // no divergence, no e-stop
  ASSERT_TRUE(r.final_q.allFinite() && r.final_qd.allFinite()) << what;
  double worst = 0;
  for (const auto& j : r.metrics.joints) worst = std::max(worst, j.rms_error_after);
  // RBF-SMC: 0.0125 rad, the campaign's worst run (10.2 mrad, Gen3 low friction draw 9, joint 3)
  // + 25 % (a 25 % regression fails): SPEC §10.1's 0.01 rad holds on 319 of its 320 runs and on
  // every case here (docs/control-law.md, "The dead zone is an error budget"). The exact model (computed torque):
  // 0.01 rad at low friction (the ideal; uniform friction makes its sgn(q̇) feedforward chatter,
  // above). The other baselines have no Coulomb model: bounded only, the robot files' 1 rad
  // tracking limit (their accuracy is the campaign's table, docs/control-law.md).
  double bound = 1.0;
  if (name == "rbf_smc") bound = 0.0125;
  // On MuJoCo the exact model is not the plant's: its frictionloss is a soft constraint, not the
  // model's Coulomb term (UR3e's first low case 11.3 mrad, wrist 3).
  if (name == "computed_torque" && level == 0) bound = plant == "rk4" ? 0.01 : 0.02;
  EXPECT_LT(worst, bound) << what;
}

INSTANTIATE_TEST_SUITE_P(Shipped, FrictionLevels,
                         ::testing::Combine(::testing::ValuesIn(kArms), ::testing::ValuesIn(kControllers),
                                            ::testing::Values(0, 1), ::testing::Values(std::string("rk4"))),
                         case_name);

// Every controller on the second plant (MuJoCo: its own frictionloss and damping stepping the URDF).
INSTANTIATE_TEST_SUITE_P(MuJoCo, FrictionLevels,
                         ::testing::Combine(::testing::ValuesIn(kUrdfArms), ::testing::ValuesIn(kControllers),
                                            ::testing::Values(0, 1), ::testing::Values(std::string("mujoco"))),
                         case_name);

// The held-out campaign's RBF-SMC runs that missed SPEC §10.1's 0.01 rad with the 2 mrad dead zone
// (φ = 0.05 rad/s at Λ = 25 rad/s: 10.2–10.6 mrad, Gen3 joints 3 and 5, their loads learnt
// too slowly; docs/control-law.md, "The dead zone is an error budget") meet it with the shipped
// φ (9.2–9.4 mrad). A wider dead zone or a slower load estimate fails this.
TEST(HeldOutCampaign, RbfSmcMeetsTheTargetOnTheDrawsThatMissedIt) {
  config::CampaignConfig c = config::load_campaign_config(kDir + "/campaign/heldout.yaml");
  c.nominal_friction_error = {};  // these draws were measured with the plant's exact friction as the nominal
  ASSERT_EQ(config::load_campaign_config(kDir + "/campaign/heldout.yaml").nominal_friction_error.high, 0.5)
      << "heldout.yaml's nominal_friction_error changed: re-measure these draws with it";
  const std::vector<CampaignCase> cases = campaign_cases(c);
  for (const std::string name : {"kinova_gen3/uniform/02/mujoco", "kinova_gen3/uniform/15/rk4", "kinova_gen3/low/02/rk4"}) {
    const auto which = std::find_if(cases.begin(), cases.end(), [&](const CampaignCase& k) { return k.name == name; });
    ASSERT_NE(which, cases.end()) << name << " is not a case of config/campaign/heldout.yaml";
    const RunResult r = run_closed_loop(campaign_run(c, *which, kDir + "/controllers/rbf_smc.yaml"));
    ASSERT_FALSE(r.failed()) << name << ": " << r.metrics.failure;
    double worst = 0;
    for (const auto& j : r.metrics.joints) worst = std::max(worst, j.rms_error_after);
    EXPECT_LT(worst, 0.01) << name;
  }
}

}  // namespace
}  // namespace adaptarm::sim
