// One 1 ms control period (10 MuJoCo steps of 0.1 ms, semi-implicit Euler) of the MuJoCo plant,
// the arm as the shipped URDFs give it, with damping and frictionloss on every joint (the
// frictionloss constraints make MuJoCo's solver run each step) and a sine disturbance, beside
// bench_plant's RK4 periods of the same arms.
#include "adaptarm/plant/mujoco_simulator.hpp"
#include "adaptarm/plant/urdf_arm.hpp"

#include <benchmark/benchmark.h>

#include "plant_period.hpp"

namespace {

using adaptarm::plant::MujocoSimulator;

void BM_MujocoPeriod(benchmark::State& state, const char* urdf, const char* tip, double g) {
  adaptarm::plant::UrdfArmOptions urdf_options;
  urdf_options.gravity = {0, 0, g};
  adaptarm::plant::UrdfArm arm =
      adaptarm::plant::load_urdf(std::string(ADAPTARM_ROBOTS_DIR "/") + urdf + ".urdf", "base_link", tip, urdf_options);
  adaptarm::plant::MujocoPlantOptions options;
  options.urdf_text = arm.chain_urdf;
  options.payload_sites = arm.payload_sites;
  options.gravity = urdf_options.gravity;
  options.damping = {0.1};
  options.frictionloss = {0.5};
  MujocoSimulator sim(std::move(arm.model), options);
  run_plant_period(state, sim);
  state.counters["dof"] = sim.model().dof();
}
BENCHMARK_CAPTURE(BM_MujocoPeriod, two_link_paper, "two_link_paper", "tip", -10.0);
BENCHMARK_CAPTURE(BM_MujocoPeriod, seven_dof, "seven_dof", "flange", -9.81);
BENCHMARK_CAPTURE(BM_MujocoPeriod, sixteen_dof, "sixteen_dof", "flange", -9.81);

}  // namespace

BENCHMARK_MAIN();
