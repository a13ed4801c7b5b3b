#include "adaptarm/sim/closed_loop.hpp"

#include <cmath>
#include <string>

#include "adaptarm/sim/safety.hpp"

namespace adaptarm::sim {
namespace {

Eigen::VectorXd to_vector(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

// "diverged at step 12: non-finite state on joint 7 (q̇ = nan)", or "" if q, q̇ are finite.
std::string describe_non_finite(std::uint64_t step, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  for (Eigen::Index j = 0; j < q.size(); ++j) {
    const bool bad_q = !std::isfinite(q[j]);
    if (bad_q || !std::isfinite(qd[j])) {
      return "diverged at step " + std::to_string(step) + ": non-finite state on joint " + std::to_string(j + 1) +
             " (" + (bad_q ? "q = " + std::to_string(q[j]) : "q̇ = " + std::to_string(qd[j])) + ")";
    }
  }
  return "";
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
  const supervisor::SafetyMonitor safety(safety_limits_for(run.robot));
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(plant.dof());
  RunResult result;
  std::string failure;
  for (std::uint64_t k = 0; k < steps; ++k) {
    // The order of a distributed run: the supervisor checks the state (and the torque applied
    // to reach it), the controller answers it, the supervisor checks its tracking error.
    failure = describe_non_finite(k, plant.q(), plant.qd());
    if (!failure.empty()) {
      result.status = controller::StepStatus::NonFiniteState;  // what the controller would answer
      break;
    }
    if (auto breach = safety.check_state(plant.q(), plant.qd(), plant.applied_torque())) {
      failure = "e-stop at step " + std::to_string(k) + ": " + breach->describe();
      break;
    }
    const controller::StepStatus status = controller.step(plant.seq(), plant.q(), plant.qd(), tau);
    if (status != controller::StepStatus::Ok) {
      result.status = status;
      failure = "diverged at step " + std::to_string(k) + ": controller refused the state: " +
                std::string(controller::to_string(status));
      break;
    }
    const Eigen::VectorXd& e = controller.controller().telemetry().e;
    if (auto breach = safety.check_tracking(e)) {
      failure = "e-stop at step " + std::to_string(k) + ": " + breach->describe();
      break;
    }
    metrics.add(plant.time(), e, tau);
    if (observer) observer(StepView{plant.seq(), plant.time(), plant, controller, tau});
    plant.step(tau);
    ++result.steps;
  }
  result.metrics = metrics.finish(run.controller.type, sc.name);
  result.metrics.failure = failure;
  result.final_q = plant.q();
  result.final_qd = plant.qd();
  return result;
}

}  // namespace adaptarm::sim
