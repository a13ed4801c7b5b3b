// One 1 ms control period of the plant simulator, τ = 0, the paper's 0.5 sin t disturbance on
// every joint, for the paper's analytic two-link arm and the shipped URDF arms (2, 3, 7, 16
// joints). The argument is the RK4 sub-steps per period: 10 (the former fixed 0.1 ms, 40
// dynamics evaluations), and for the 3-, 7- and 16-joint arms also the count their runs derive
// (docs/plant.md "Sub-step": 2 for three_link and seven_dof, 11 for sixteen_dof).
#include "adaptarm/plant/simulator.hpp"
#include "adaptarm/plant/two_link_paper_arm.hpp"
#include "adaptarm/plant/urdf_arm.hpp"

#include <benchmark/benchmark.h>

#include <string>

#include "plant_period.hpp"

namespace {

using adaptarm::plant::ArmSimulator;

void BM_TwoLinkPaperPeriod(benchmark::State& state) {
  ArmSimulator sim(std::make_unique<adaptarm::plant::TwoLinkPaperArm>(adaptarm::plant::TwoLinkParams{}),
                   adaptarm::plant::FrictionModel::uniform(2, {0.5, 0.0}));
  run_plant_period(state, sim);
}
BENCHMARK(BM_TwoLinkPaperPeriod);

void urdf_period(benchmark::State& state, const std::string& file, const std::string& tip) {
  auto model = adaptarm::plant::load_urdf_arm(ADAPTARM_ROBOTS_DIR "/" + file, "base_link", tip);
  const int n = model->dof();
  const double substep = 1e-3 / static_cast<double>(state.range(0));
  ArmSimulator sim(std::move(model), adaptarm::plant::FrictionModel::uniform(n, {0.5, 0.1}),
                   adaptarm::plant::SimulatorOptions{substep});
  run_plant_period(state, sim);
}

void BM_TwoLinkUrdfPeriod(benchmark::State& state) { urdf_period(state, "two_link_paper.urdf", "tip"); }
BENCHMARK(BM_TwoLinkUrdfPeriod)->Arg(10);
void BM_ThreeLinkUrdfPeriod(benchmark::State& state) { urdf_period(state, "three_link.urdf", "tool"); }
BENCHMARK(BM_ThreeLinkUrdfPeriod)->Arg(10)->Arg(2);
void BM_SevenDofUrdfPeriod(benchmark::State& state) { urdf_period(state, "seven_dof.urdf", "flange"); }
BENCHMARK(BM_SevenDofUrdfPeriod)->Arg(10)->Arg(2);
void BM_SixteenDofUrdfPeriod(benchmark::State& state) { urdf_period(state, "sixteen_dof.urdf", "flange"); }
BENCHMARK(BM_SixteenDofUrdfPeriod)->Arg(10)->Arg(11);

}  // namespace

BENCHMARK_MAIN();
