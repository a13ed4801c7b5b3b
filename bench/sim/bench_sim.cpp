// In-process `adaptarm sim` of the 10 s paper scenario at 1 kHz control / 10 kHz plant (SPEC §10:
// ≥ 300× real time, reported against its floor). Counters:
//   realtime_factor        simulated seconds per wall second of run_closed_loop (what `sim` does:
//                          construction, safety checks, metrics, every step)
//   cpu_realtime_factor    the same per second of the thread's CPU time (what a loaded VM's wall
//                          clock hides: other processes' time is not the run's)
//   floor_cpu_realtime_factor  the same periods with only the controller step and the plant's RK4
//                          period (PlantRunner::step: 10 sub-steps), timed in the same benchmark
//   ratio_to_floor         cpu_realtime_factor / floor_cpu_realtime_factor (1 = nothing but the floor)
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>

#include "adaptarm/config/run_config.hpp"
#include "adaptarm/sim/closed_loop.hpp"

namespace {

const std::string kDir = ADAPTARM_CONFIG_DIR;

double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

/// CPU seconds of the floor loop over the run's whole scenario: the controller answers each
/// state and the plant integrates the period, nothing else.
double floor_seconds(const adaptarm::config::RunConfig& run) {
  const auto& sc = run.scenario;
  const auto vector = [](const std::vector<double>& v) {
    return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())));
  };
  adaptarm::sim::PlantRunner plant(run.robot, run.control_period, run.plant_substep, vector(sc.initial_q),
                                   vector(sc.initial_qd));
  plant.add_scenario(sc);
  adaptarm::sim::ControllerRunner controller(run.robot, run.controller, sc.trajectory, run.control_period);
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(plant.dof());
  const auto steps = static_cast<std::uint64_t>(std::llround(sc.duration / run.control_period));
  const double start = thread_cpu_seconds();
  for (std::uint64_t k = 0; k < steps; ++k) {
    controller.step(plant.seq(), plant.q(), plant.qd(), tau);
    plant.step(tau);
  }
  benchmark::DoNotOptimize(plant.q().data());
  return thread_cpu_seconds() - start;
}

void run_paper_case(benchmark::State& state, const std::string& run_file, const std::string& controller) {
  adaptarm::config::RunFiles files;
  if (!controller.empty()) files.controller = kDir + "/controllers/" + controller + ".yaml";
  const auto run = adaptarm::config::load_run_config(kDir + "/runs/" + run_file + ".yaml", files);
  double wall_seconds = 0, cpu_seconds = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    const double cpu_start = thread_cpu_seconds();
    auto result = adaptarm::sim::run_closed_loop(run);
    cpu_seconds += thread_cpu_seconds() - cpu_start;
    wall_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    benchmark::DoNotOptimize(result.final_q.data());
    if (result.failed()) state.SkipWithError(result.metrics.failure.c_str());
  }
  // The floor in the same minutes, best of 3 (the VM's speed drifts; the best is the floor).
  double floor = INFINITY;
  for (int i = 0; i < 3; ++i) floor = std::min(floor, floor_seconds(run));
  const double simulated = run.scenario.duration * static_cast<double>(state.iterations());
  state.counters["realtime_factor"] = simulated / wall_seconds;
  state.counters["cpu_realtime_factor"] = simulated / cpu_seconds;
  state.counters["floor_cpu_realtime_factor"] = run.scenario.duration / floor;
  state.counters["ratio_to_floor"] = (simulated / cpu_seconds) / (run.scenario.duration / floor);
}

}  // namespace

// The paper runs with their own gains (config/runs/: the paper's frame and layouts, 10 kHz RK4).
BENCHMARK_CAPTURE(run_paper_case, paper_nominal_rbf_smc, "paper_nominal", "")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(run_paper_case, paper_disturbance_rbf_smc, "paper_disturbance", "")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(run_paper_case, paper_nominal_wavelet, "paper_nominal", "wavelet")->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
