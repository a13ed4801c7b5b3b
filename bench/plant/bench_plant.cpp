// One 1 ms control period (10 RK4 sub-steps of 0.1 ms) of the plant simulator.
#include "adaptarm/plant/simulator.hpp"
#include "adaptarm/plant/two_link_paper_arm.hpp"
#include "adaptarm/plant/urdf_arm.hpp"

#include <benchmark/benchmark.h>

namespace {

using adaptarm::plant::ArmSimulator;

void run_period(benchmark::State& state, ArmSimulator& sim) {
  const int n = sim.model().dof();
  adaptarm::plant::DisturbanceProfile sine;
  sine.id = "paper";
  sine.amplitude = Eigen::VectorXd::Constant(n, 0.5);
  sim.disturbances().add(sine);
  sim.reset(Eigen::VectorXd::Constant(n, 0.1), Eigen::VectorXd::Zero(n));
  const Eigen::VectorXd tau = Eigen::VectorXd::Zero(n);
  for (auto _ : state) {
    sim.step(tau, 1e-3);
    benchmark::DoNotOptimize(sim.q().data());
  }
}

void BM_TwoLinkPaperPeriod(benchmark::State& state) {
  ArmSimulator sim(std::make_unique<adaptarm::plant::TwoLinkPaperArm>(adaptarm::plant::TwoLinkParams{}),
                   adaptarm::plant::FrictionModel::uniform(2, {0.5, 0.0}));
  run_period(state, sim);
}
BENCHMARK(BM_TwoLinkPaperPeriod);

void BM_SevenDofUrdfPeriod(benchmark::State& state) {
  ArmSimulator sim(adaptarm::plant::load_urdf_arm(ADAPTARM_ROBOTS_DIR "/seven_dof.urdf", "base_link", "flange"),
                   adaptarm::plant::FrictionModel::uniform(7, {0.5, 0.1}));
  run_period(state, sim);
}
BENCHMARK(BM_SevenDofUrdfPeriod);

}  // namespace

BENCHMARK_MAIN();
