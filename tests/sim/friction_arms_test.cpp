// Every controller file × every shipped arm (config/robots and config/robots/public) × both
// friction levels of the held-out campaign (low, and the same Coulomb + viscous on every joint) ×
// every plant backend of this build: the campaign's first random case of each arm (SPEC §10.1).
#include <gtest/gtest.h>

#include <algorithm>

#include "adaptarm/sim/campaign.hpp"
#include "adaptarm/sim/closed_loop.hpp"

namespace adaptarm::sim {
namespace {

const std::string kDir = ADAPTARM_CONFIG_DIR;
const char* kControllers[] = {"rbf_smc", "rbf_global", "adaptive_fuzzy", "wavelet", "pd_robust", "computed_torque"};
const char* kArms[] = {"two_link_paper", "two_link_paper_urdf", "three_link",       "seven_dof",
                       "public/kuka_iiwa14", "public/kuka_lwr4", "public/ur5e", "public/kinova_gen3"};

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

TEST_P(FrictionLevels, ShippedFileTracksTheFirstRandomCase) {
  const auto [arm, controller, level, plant] = GetParam();
  const config::CampaignConfig c = campaign(arm, plant);
  const CampaignCase which{0, level, 0, 0, arm};
  const config::RunConfig run = campaign_run(c, which, kDir + "/controllers/" + controller + ".yaml");
  const RunResult r = run_closed_loop(run);
  const std::string what = std::string(arm) + " × " + controller + " × " + c.friction[level].name + " × " + plant;
  ASSERT_FALSE(r.failed()) << what << ": " << r.metrics.failure;  // no divergence, no e-stop
  ASSERT_TRUE(r.final_q.allFinite() && r.final_qd.allFinite()) << what;
  double worst = 0;
  for (const auto& j : r.metrics.joints) worst = std::max(worst, j.rms_error_after);
  // As tests/sim/arms_test.cpp: the PD + robust floor has no gravity model (static deflection up
  // to ~0.5 rad), so only the robot files' 1 rad tracking limit; every other method has a model or
  // learns one: 0.05 rad, a tenth of the floor's deflection and half the smallest amplitude (0.1 rad),
  // fails on divergence or an unlearnt term, not on tuning. RBF global learns little on the
  // 3-link arm (measured in arms_test.cpp): bounded only there.
  const std::string name = controller;
  const bool floor_only = name == "pd_robust" || (name == "rbf_global" && std::string(arm) == "three_link");
  EXPECT_LT(worst, floor_only ? 1.0 : 0.05) << what;
}

std::vector<std::string> plants() { return config::campaign_plants(); }

INSTANTIATE_TEST_SUITE_P(Shipped, FrictionLevels,
                         ::testing::Combine(::testing::ValuesIn(kArms), ::testing::ValuesIn(kControllers),
                                            ::testing::Values(0, 1), ::testing::ValuesIn(plants())),
                         [](const auto& info) {
                           std::string arm = std::get<0>(info.param);
                           std::replace(arm.begin(), arm.end(), '/', '_');
                           return arm + "_" + std::get<1>(info.param) + (std::get<2>(info.param) ? "_uniform_" : "_low_") +
                                  std::get<3>(info.param);
                         });

}  // namespace
}  // namespace adaptarm::sim
