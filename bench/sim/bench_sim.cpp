// In-process `adaptarm sim` of the 10 s paper scenario at 1 kHz control / 10 kHz plant (SPEC §10:
// ≥ 200× real time). Counter "realtime_factor" = simulated seconds per wall second.
#include <benchmark/benchmark.h>

#include "adaptarm/config/run_config.hpp"
#include "adaptarm/sim/closed_loop.hpp"

namespace {

const std::string kDir = ADAPTARM_CONFIG_DIR;

void run_paper_case(benchmark::State& state, const std::string& scenario, const std::string& controller) {
  const auto run = adaptarm::config::make_run_config(kDir + "/robots/two_link_paper.yaml",
                                                     kDir + "/controllers/" + controller + ".yaml",
                                                     kDir + "/scenarios/" + scenario + ".yaml");
  for (auto _ : state) {
    auto result = adaptarm::sim::run_closed_loop(run);
    benchmark::DoNotOptimize(result.final_q.data());
  }
  state.counters["realtime_factor"] =
      benchmark::Counter(run.scenario.duration * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK_CAPTURE(run_paper_case, nominal_rbf_smc, "paper_nominal", "rbf_smc")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(run_paper_case, disturbance_rbf_smc, "paper_disturbance", "rbf_smc")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(run_paper_case, nominal_wavelet, "paper_nominal", "wavelet")->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
