#include "adaptarm/sim/closed_loop.hpp"

#include <cmath>

namespace adaptarm::sim {
namespace {

Eigen::VectorXd to_vector(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

}  // namespace

RunResult run_closed_loop(const config::RunConfig& run, const StepObserver& observer) {
  const auto& sc = run.scenario;
  PlantRunner plant(run.robot, run.control_period, run.plant_substep, to_vector(sc.initial_q),
                    to_vector(sc.initial_qd));
  plant.add_scenario(sc);
  ControllerRunner controller(run.robot, run.controller, sc.trajectory, run.control_period);

  const auto steps = static_cast<std::uint64_t>(std::llround(sc.duration / run.control_period));
  metrics::MetricsAccumulator metrics(plant.dof(), run.control_period, sc.metrics_window_start);
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(plant.dof());
  RunResult result;
  for (std::uint64_t k = 0; k < steps; ++k) {
    const control::StepStatus status = controller.step(plant.seq(), plant.q(), plant.qd(), tau);
    if (status != control::StepStatus::Ok) {
      result.status = status;
      break;
    }
    metrics.add(plant.time(), controller.controller().telemetry().e, tau);
    if (observer) observer(StepView{plant.seq(), plant.time(), plant, controller, tau});
    plant.step(tau);
    ++result.steps;
  }
  result.metrics = metrics.finish(run.controller.type, sc.name);
  result.final_q = plant.q();
  result.final_qd = plant.qd();
  return result;
}

}  // namespace adaptarm::sim
