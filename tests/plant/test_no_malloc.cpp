// Built into test_plant_no_malloc together with the plant sources, all with
// EIGEN_RUNTIME_NO_MALLOC and without NDEBUG, so any Eigen heap allocation inside
// ArmSimulator::step() or MujocoSimulator::step() trips Eigen's assertion and aborts the test
// (MuJoCo's own C code is not instrumented: mj_step works in the mjData's preallocated stack).
#include "adaptarm/plant/mujoco_simulator.hpp"
#include "adaptarm/plant/simulator.hpp"
#include "adaptarm/plant/two_link_paper_arm.hpp"
#include "adaptarm/plant/urdf_arm.hpp"

#include <gtest/gtest.h>

#include "eigen_no_malloc.hpp"

namespace adaptarm::plant {
namespace {

void expect_step_allocation_free(PlantSimulator& sim) {
  const int n = sim.model().dof();
  DisturbanceProfile noise;
  noise.kind = DisturbanceProfile::Kind::Noise;
  noise.amplitude = Eigen::VectorXd::Constant(n, 0.1);
  sim.disturbances().add(noise);
  sim.reset(Eigen::VectorXd::Constant(n, 0.2), Eigen::VectorXd::Constant(n, -0.1));
  const Eigen::VectorXd tau = Eigen::VectorXd::Constant(n, 1.0);
  double energy = 0;
  {
    const testing::NoEigenMalloc guard;
    for (int k = 0; k < 10; ++k) sim.step(tau, 1e-3);
    sim.step(tau, 1.05e-3);  // the shortened-last-substep path too
    energy = sim.energy();
  }
  EXPECT_TRUE(std::isfinite(energy));
  EXPECT_TRUE(sim.q().allFinite());
}

TEST(NoMalloc, TwoLinkStep) {
  ArmSimulator sim(std::make_unique<TwoLinkPaperArm>(TwoLinkParams{}),
                   FrictionModel::uniform(2, {0.5, 0.1, 0.2, 0.1}));
  expect_step_allocation_free(sim);
}

TEST(NoMalloc, SevenDofUrdfStep) {
  ArmSimulator sim(load_urdf_arm(ADAPTARM_ROBOTS_DIR "/seven_dof.urdf", "base_link", "flange"),
                   FrictionModel::uniform(7, {0.5, 0.1}));
  expect_step_allocation_free(sim);
}

TEST(NoMalloc, SevenDofMujocoStep) {
  UrdfArm arm = load_urdf(ADAPTARM_ROBOTS_DIR "/seven_dof.urdf", "base_link", "flange");
  MujocoPlantOptions options;
  options.urdf_text = arm.chain_urdf;
  options.payload_sites = arm.payload_sites;
  options.damping = {0.1};
  options.frictionloss = {0.5};  // the constraint solver runs every step
  MujocoSimulator sim(std::move(arm.model), options);
  expect_step_allocation_free(sim);
}

// G(q) alone, as the controller's frame.gravity_feedforward asks the nominal model every step.
TEST(NoMalloc, GravityQuery) {
  const TwoLinkPaperArm two_link(TwoLinkParams{});
  const auto seven_dof = load_urdf_arm(ADAPTARM_ROBOTS_DIR "/seven_dof.urdf", "base_link", "flange");
  for (const ArmModel* model : {static_cast<const ArmModel*>(&two_link), static_cast<const ArmModel*>(seven_dof.get())}) {
    ArmData data = model->make_data();
    const Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(model->dof(), -0.6, 0.6);
    Eigen::VectorXd gravity = Eigen::VectorXd::Zero(model->dof());
    {
      const testing::NoEigenMalloc guard;
      for (int k = 0; k < 3; ++k) model->gravity(data, q, gravity);
    }
    EXPECT_TRUE(gravity.allFinite());
    EXPECT_GT(gravity.norm(), 0.0);
  }
}

TEST(NoMalloc, GuardIsActive) { testing::expect_guard_aborts_an_allocation(); }

}  // namespace
}  // namespace adaptarm::plant
