// The plant's friction apart from the controllers' nominal (issue 19: a real arm's friction is an
// estimate, known to tens of %): a run's plant_friction (robot.plant.friction) is what the plant
// steps, the robot file's friction what every controller is told; a campaign's
// nominal_friction_error draws the nominal off the plant's from a random stream of its own.
#include <gtest/gtest.h>

#include <map>
#include <tuple>

#include "adaptarm/sim/campaign.hpp"
#include "adaptarm/sim/closed_loop.hpp"
#include "adaptarm/sim/plant_backend.hpp"

namespace adaptarm::sim {
namespace {

const std::string kDir = ADAPTARM_CONFIG_DIR;

config::RunConfig run_of(const std::string& arm, const std::string& controller, const std::string& scenario,
                         double duration) {
  config::RunConfig run = config::make_run_config(kDir + "/robots/" + arm + ".yaml", kDir + "/controllers/" + controller + ".yaml",
                                                  kDir + "/scenarios/" + scenario + ".yaml");
  run.scenario.duration = duration;
  return run;
}

// A plant friction well away from the robot file's on every joint.
std::vector<plant::JointFriction> heavier(std::vector<plant::JointFriction> friction) {
  for (plant::JointFriction& f : friction) {
    f.coulomb = 3 * f.coulomb + 0.1;
    f.viscous = 2 * f.viscous + 0.05;
  }
  return friction;
}

// computed_torque's f̂ holds F̂(q̇) of the friction it is given: at every step its friction norm is
// the nominal's at the measured q̇, while the RK4 plant's friction torque is its own plant_friction's.
TEST(PlantFriction, ThePlantStepsItsOwnAndComputedTorqueItsNominal) {
  config::RunConfig run = run_of("three_link", "computed_torque", "three_link_nominal", 0.5);
  const plant::FrictionModel nominal(run.robot.friction);
  const std::vector<plant::JointFriction> stepped = heavier(run.robot.friction);
  const plant::FrictionModel plant_model(stepped);
  config::set_plant_friction(run.robot, stepped);
  Eigen::VectorXd expected_plant, expected_nominal;
  int apart = 0;
  const RunResult r = run_closed_loop(run, [&](const StepView& v) {
    plant_model.evaluate(v.plant.qd(), expected_plant);
    nominal.evaluate(v.plant.qd(), expected_nominal);
    EXPECT_TRUE(v.plant.truth().friction == expected_plant) << "step " << v.seq;
    EXPECT_EQ(v.controller.controller().telemetry().model_norms.friction, expected_nominal.norm()) << "step " << v.seq;
    if (expected_plant.norm() > expected_nominal.norm() + 0.1) ++apart;
  });
  ASSERT_FALSE(r.failed()) << r.metrics.failure;
  EXPECT_GT(apart, 400) << "of 500 steps: the plant's friction and the nominal must differ where the arm moves";
}

// MuJoCo's damping (viscous) and frictionloss (Coulomb) are the plant's friction, not the nominal.
TEST(PlantFriction, MujocoDampingAndFrictionlossAreThePlantsFriction) {
  config::RobotConfig robot = config::load_robot_config(kDir + "/robots/seven_dof_mujoco.yaml");
  const plant::MujocoPlantOptions exact = mujoco_options(robot, 1e-4);
  const std::vector<plant::JointFriction> stepped = heavier(robot.friction);
  config::set_plant_friction(robot, stepped);
  const plant::MujocoPlantOptions own = mujoco_options(robot, 1e-4);
  ASSERT_EQ(own.damping.size(), 7u);
  ASSERT_EQ(own.frictionloss.size(), 7u);
  for (std::size_t j = 0; j < 7; ++j) {
    EXPECT_EQ(exact.damping[j], robot.friction[j].viscous);
    EXPECT_EQ(exact.frictionloss[j], robot.friction[j].coulomb);
    EXPECT_EQ(own.damping[j], stepped[j].viscous);
    EXPECT_EQ(own.frictionloss[j], stepped[j].coulomb);
  }
}

// A plant friction equal to the robot file's is the run without one, bit for bit, on both plants:
// the override takes the very path the robot's friction took.
TEST(PlantFriction, ThePlantsFrictionEqualToTheNominalIsTheRunWithout) {
  for (const auto& [arm, scenario] : {std::pair<std::string, std::string>{"three_link", "three_link_nominal"},
                                      std::pair<std::string, std::string>{"seven_dof_mujoco", "seven_dof_nominal"}}) {
    const config::RunConfig without = run_of(arm, "rbf_smc", scenario, 0.5);
    config::RunConfig with = without;
    config::set_plant_friction(with.robot, with.robot.friction);
    const RunResult a = run_closed_loop(without), b = run_closed_loop(with);
    ASSERT_FALSE(a.failed()) << arm << ": " << a.metrics.failure;
    EXPECT_TRUE(a.final_q == b.final_q && a.final_qd == b.final_qd) << arm;
    EXPECT_EQ(a.steps, b.steps) << arm;
    // ... and a different one moves the arm differently (the test can fail).
    config::set_plant_friction(with.robot, heavier(with.robot.friction));
    EXPECT_FALSE(run_closed_loop(with).final_q == a.final_q) << arm;
  }
}

config::CampaignConfig small_campaign() {
  config::CampaignConfig c;
  c.source_file = "nominal_friction_test";
  c.cases_per_arm = 3;
  c.plants = {"rk4", "mujoco"};
  c.arms = {kDir + "/robots/three_link.yaml", kDir + "/robots/public/kuka_iiwa14.yaml"};
  c.controllers = {kDir + "/controllers/rbf_smc.yaml"};
  c.friction = {{"low", {0.01, 0.03}, {0.005, 0.02}}, {"uniform", {0.2, 0.3}, {0.1, 0.5}}};
  return c;
}

// With nominal_friction_error the plant's friction, the trajectory and the start state of every
// case are the campaign's without it (the error has its own stream); the controllers' nominal is
// the plant's × (1 + u), u in [low, high] per joint and component, reproducible, and the same on
// every plant; without the key the plant has no friction of its own.
TEST(NominalFrictionError, PlantDrawsStayAndTheNominalIsOffByItsOwnDraw) {
  const config::CampaignConfig exact = small_campaign();
  config::CampaignConfig off = exact;
  off.nominal_friction_error = {-0.5, 0.25};
  const std::string controller = exact.controllers.front();
  std::map<std::tuple<int, int, int>, std::vector<plant::JointFriction>> nominal_of;  // (arm, level, draw)
  int factors = 0;
  for (const CampaignCase& c : campaign_cases(exact)) {
    const config::RunConfig a = campaign_run(exact, c, controller);
    const config::RunConfig b = campaign_run(off, c, controller);
    EXPECT_TRUE(a.robot.plant.friction.empty()) << c.name;
    const std::vector<plant::JointFriction>& stepped = config::plant_friction(b.robot);
    ASSERT_EQ(stepped.size(), a.robot.friction.size()) << c.name;
    EXPECT_EQ(a.scenario.initial_q, b.scenario.initial_q) << c.name;
    EXPECT_EQ(a.scenario.trajectory.amplitude, b.scenario.trajectory.amplitude) << c.name;
    EXPECT_EQ(a.scenario.trajectory.omega, b.scenario.trajectory.omega) << c.name;
    EXPECT_EQ(a.scenario.trajectory.phase, b.scenario.trajectory.phase) << c.name;
    EXPECT_EQ(a.scenario.trajectory.offset, b.scenario.trajectory.offset) << c.name;
    for (std::size_t j = 0; j < stepped.size(); ++j) {
      EXPECT_EQ(stepped[j].coulomb, a.robot.friction[j].coulomb) << c.name << " joint " << j + 1;
      EXPECT_EQ(stepped[j].viscous, a.robot.friction[j].viscous) << c.name << " joint " << j + 1;
      for (const double ratio : {b.robot.friction[j].coulomb / stepped[j].coulomb, b.robot.friction[j].viscous / stepped[j].viscous}) {
        EXPECT_GE(ratio, 1 - 0.5 - 1e-12) << c.name << " joint " << j + 1;
        EXPECT_LE(ratio, 1 + 0.25 + 1e-12) << c.name << " joint " << j + 1;
        EXPECT_NE(ratio, 1.0) << c.name << " joint " << j + 1;
        ++factors;
      }
      EXPECT_NE(b.robot.friction[j].coulomb / stepped[j].coulomb, b.robot.friction[j].viscous / stepped[j].viscous)
          << c.name << ": Coulomb and viscous draw their own errors";
    }
    // The controllers are sized from the nominal, not the plant's friction.
    EXPECT_FALSE(a.controller.arm.friction_max == b.controller.arm.friction_max) << c.name;
    // Reproducible, and the same nominal on every plant.
    const config::RunConfig again = campaign_run(off, c, controller);
    const auto [known, inserted] = nominal_of.emplace(std::make_tuple(c.arm, c.friction, c.draw), b.robot.friction);
    for (std::size_t j = 0; j < stepped.size(); ++j) {
      EXPECT_EQ(again.robot.friction[j].coulomb, b.robot.friction[j].coulomb) << c.name;
      EXPECT_EQ(again.robot.friction[j].viscous, b.robot.friction[j].viscous) << c.name;
      EXPECT_EQ(known->second[j].coulomb, b.robot.friction[j].coulomb) << c.name << " (the other plant's)";
      EXPECT_EQ(known->second[j].viscous, b.robot.friction[j].viscous) << c.name << " (the other plant's)";
    }
    (void)inserted;
  }
  EXPECT_EQ(factors, 2 * 3 * (3 + 7) * 2 * 2);  // levels × draws × joints × plants × components
  EXPECT_EQ(nominal_of.size(), 2u * 2u * 3u);
}

}  // namespace
}  // namespace adaptarm::sim
