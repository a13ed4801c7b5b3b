#pragma once
// Closed loop of the paper's simulation (§5): two-link arm, F = 0.5 sgn(q̇), T_d = 0.5 sin t,
// q_d = 0.5 sin t, q(0) = [0.1, −0.1], 1 ms control (zero-order hold), RK4 plant at 0.1 ms.
// Shared by the controller tests and the tuning/study tool; not a public header.

#include <cmath>
#include <memory>
#include <vector>

#include "adaptarm/controller/controller.hpp"
#include "adaptarm/plant/simulator.hpp"
#include "adaptarm/plant/two_link_paper_arm.hpp"

namespace adaptarm::controller::study {

struct PaperCase {
  double duration = 10;         ///< [s]
  double dt = 1e-3;             ///< control period [s]
  double metrics_from = 5;      ///< start of the metrics window [s]
  double payload = 0;           ///< extra mass on link 2 [kg] (paper case a: 1)
  bool strong_disturbance = false;  ///< paper case b: + 20 sin 10t on both joints after 5 s
  bool paper_disturbance = true;    ///< T_d = 0.5 sin t (off: disturbance-free plant)
};

struct PaperCaseResult {
  bool completed = false;                 ///< every step Ok and the state stayed finite
  double rms_error[2] = {0, 0};           ///< RMS e_i over [metrics_from, duration] [rad]
  double max_error[2] = {0, 0};           ///< max |e_i| over the metrics window [rad]
  double torque_variation[2] = {0, 0};    ///< Σ|Δτ_i| / window length [N·m/s]
  double max_abs_torque = 0;              ///< over the whole run [N·m]
  double max_abs_velocity = 0;            ///< over the whole run [rad/s]
  std::vector<double> window_rms_error;   ///< ‖e‖ RMS per 1 s window over the whole run [rad]
  double rms_norm() const { return std::hypot(rms_error[0], rms_error[1]); }
};

/// The settings the paper table is reported with (as config/runs/paper_*.yaml): λ = 5, K = 20,
/// K_s = 1, tanh φ = 0.05, adaptation on s; RBF-SMC with diagonal layouts and the plain law;
/// no inertia scaling. Adaptation gains are left as they are.
inline void use_paper_settings(ControllerConfig& config) {
  config.frame.lambda = {5.0};
  config.frame.K = {20.0};
  config.frame.Ks = {1.0};
  config.frame.boundary_layer = BoundaryLayer::Tanh;
  config.frame.phi = 0.05;
  config.frame.dead_zone = false;
  auto& rbf = config.rbf_structured;
  const CentreLayout diagonal{CentreLayout::Kind::Diagonal, {-1.0, -0.5, 0.0, 0.5, 1.0}, {}, {1.0}};
  rbf.mass = rbf.coriolis = rbf.gravity = rbf.friction = diagonal;
  rbf.scale_by_inertia = false;
  rbf.normalisation = 0;
  rbf.project_mass = false;
  rbf.weight_bound_margin = 0;
  rbf.coulomb_width = 0;  // the paper's smooth F̂
  rbf.friction_at_reference = false;  // the paper's F̂(q̇)
  rbf.symmetric_mass = false;  // and its n² M̂ columns
  config.rbf_global.scale_by_inertia = config.fuzzy.scale_by_inertia = config.wavelet.scale_by_inertia = false;
}

inline plant::ArmSimulator make_paper_simulator(const PaperCase& c) {
  auto arm = std::make_unique<plant::TwoLinkPaperArm>(plant::TwoLinkParams{});
  plant::JointFriction coulomb;
  coulomb.coulomb = 0.5;
  plant::ArmSimulator sim(std::move(arm), plant::FrictionModel::uniform(2, coulomb), {});
  plant::DisturbanceProfile paper;
  paper.id = "paper";
  paper.amplitude = Eigen::Vector2d(0.5, 0.5);
  if (c.paper_disturbance) sim.disturbances().add(paper);
  if (c.strong_disturbance) {
    plant::DisturbanceProfile strong;
    strong.id = "case_b";
    strong.amplitude = Eigen::Vector2d(20, 20);
    strong.omega = 10;
    strong.start = 5;
    sim.disturbances().add(strong);
  }
  if (c.payload > 0) sim.set_payload(1, c.payload);
  sim.reset(Eigen::Vector2d(0.1, -0.1), Eigen::Vector2d::Zero(), 0);
  return sim;
}

inline PaperCaseResult run_paper_case(Controller& controller, const PaperCase& c) {
  plant::ArmSimulator sim = make_paper_simulator(c);
  const SineTrajectory reference = SineTrajectory::paper(2);
  Reference ref(2);
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(2), previous_tau = tau;
  PaperCaseResult result;
  const int steps = static_cast<int>(std::lround(c.duration / c.dt));
  const int window_steps = static_cast<int>(std::lround(1.0 / c.dt));
  const int first_metric_step = static_cast<int>(std::lround(c.metrics_from / c.dt));
  double sum_e2[2] = {0, 0}, sum_tv[2] = {0, 0}, window_e2 = 0;
  for (int k = 0; k < steps; ++k) {
    const double t = k * c.dt;
    reference.evaluate(t, ref);
    if (controller.step(t, sim.q(), sim.qd(), ref, c.dt, tau) != StepStatus::Ok) return result;
    const Eigen::VectorXd& e = controller.telemetry().e;
    window_e2 += e.squaredNorm();
    if ((k + 1) % window_steps == 0) {
      result.window_rms_error.push_back(std::sqrt(window_e2 / window_steps));
      window_e2 = 0;
    }
    if (k >= first_metric_step) {
      for (int i = 0; i < 2; ++i) {
        sum_e2[i] += e[i] * e[i];
        result.max_error[i] = std::max(result.max_error[i], std::abs(e[i]));
        if (k > first_metric_step) sum_tv[i] += std::abs(tau[i] - previous_tau[i]);
      }
    }
    previous_tau = tau;
    result.max_abs_torque = std::max(result.max_abs_torque, tau.cwiseAbs().maxCoeff());
    sim.step(tau, c.dt);
    if (!sim.q().allFinite() || !sim.qd().allFinite()) return result;
    result.max_abs_velocity = std::max(result.max_abs_velocity, sim.qd().cwiseAbs().maxCoeff());
  }
  const int metric_steps = steps - first_metric_step;
  for (int i = 0; i < 2; ++i) {
    result.rms_error[i] = std::sqrt(sum_e2[i] / metric_steps);
    result.torque_variation[i] = sum_tv[i] / (c.duration - c.metrics_from);
  }
  result.completed = true;
  return result;
}

}  // namespace adaptarm::controller::study
