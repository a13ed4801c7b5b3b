// One 1 ms control period of the plant simulator: RK4 at the default 0.1 ms sub-step (10
// sub-steps, 40 dynamics evaluations), τ = 0, the paper's 0.5 sin t disturbance on every joint,
// for the paper's analytic two-link arm and the shipped URDF arms (2, 3, 7, 16 joints).
#include "adaptarm/plant/simulator.hpp"
#include "adaptarm/plant/two_link_paper_arm.hpp"
#include "adaptarm/plant/urdf_arm.hpp"

#include <benchmark/benchmark.h>

#include <string>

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

void urdf_period(benchmark::State& state, const std::string& file, const std::string& tip) {
  auto model = adaptarm::plant::load_urdf_arm(ADAPTARM_ROBOTS_DIR "/" + file, "base_link", tip);
  const int n = model->dof();
  ArmSimulator sim(std::move(model), adaptarm::plant::FrictionModel::uniform(n, {0.5, 0.1}));
  run_period(state, sim);
}

void BM_TwoLinkUrdfPeriod(benchmark::State& state) { urdf_period(state, "two_link_paper.urdf", "tip"); }
BENCHMARK(BM_TwoLinkUrdfPeriod);
void BM_ThreeLinkUrdfPeriod(benchmark::State& state) { urdf_period(state, "three_link.urdf", "tool"); }
BENCHMARK(BM_ThreeLinkUrdfPeriod);
void BM_SevenDofUrdfPeriod(benchmark::State& state) { urdf_period(state, "seven_dof.urdf", "flange"); }
BENCHMARK(BM_SevenDofUrdfPeriod);
void BM_SixteenDofUrdfPeriod(benchmark::State& state) { urdf_period(state, "sixteen_dof.urdf", "flange"); }
BENCHMARK(BM_SixteenDofUrdfPeriod);

}  // namespace

BENCHMARK_MAIN();
