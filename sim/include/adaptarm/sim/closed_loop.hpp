#pragma once
// `adaptarm sim`: controller and plant in one process, no DDS. The reference every distributed
// lockstep run is compared against.
#include <cstdint>
#include <functional>

#include "adaptarm/config/run_config.hpp"
#include "adaptarm/metrics/run_metrics.hpp"
#include "adaptarm/sim/controller_runner.hpp"
#include "adaptarm/sim/plant_runner.hpp"

namespace adaptarm::sim {

/// What an observer sees after the controller computed τ_k for state k (before the plant steps).
struct StepView {
  std::uint64_t seq;
  double t;
  const PlantRunner& plant;
  const ControllerRunner& controller;
  const Eigen::VectorXd& tau;
};
using StepObserver = std::function<void(const StepView&)>;

struct RunResult {
  metrics::RunMetrics metrics;  ///< metrics.failure says why a failed run failed
  std::uint64_t steps = 0;
  controller::StepStatus status = controller::StepStatus::Ok;  ///< first non-Ok status, if the run stopped
  Eigen::VectorXd final_q, final_qd;
  bool failed() const { return metrics.failed(); }
};

/// Runs round(duration / period) steps of the scenario. A failed run (SPEC §11) stops early
/// with metrics.failure set: the state of step k breaks the robot's safety limits (what the
/// supervisor of a distributed run e-stops on, sim::safety_limits_for), the state is non-finite
/// (diverged), or the controller refuses it (status set, e.g. its estimate went non-finite).
RunResult run_closed_loop(const config::RunConfig& run, const StepObserver& observer = {});

}  // namespace adaptarm::sim
