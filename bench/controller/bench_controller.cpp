// Controller step time (SPEC §10: RBF-SMC structured ≤ 1 µs median at 2 links; at 7 within 2× the
// arithmetic floor of its weights, which the weight_passes rows measure).
// The controllers are ControllerConfig's defaults resolved for the paper arm (2 links) and
// config/robots/seven_dof.urdf (7 links): derived gains, inertia scaling, M̂ projection. The
// shipped files differ in frame.phi (0.025) and start_blend (1 s), which change no step's work
// (measured: 2.48/2.53 µs with φ = 0.025 against 2.49/2.55 at 7 links), and in
// frame.gravity_feedforward (on), which does: the *_gravity_feedforward rows are the shipped step
// (one G-only chain sweep more per step).
// Run: bench_controller --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "adaptarm/controller/controller.hpp"
#include "adaptarm/plant/two_link_paper_arm.hpp"
#include "adaptarm/plant/urdf_arm.hpp"
#include "weight_kernels.hpp"  // controller/src: the laws' per-weight passes

using namespace adaptarm::controller;

namespace {
/// The default controller of `type` resolved for the paper arm (n = 2) or seven_dof.urdf (n = 7).
std::unique_ptr<Controller> shipped_controller(const std::string& type, int n, bool gravity_feedforward = false) {
  std::shared_ptr<const adaptarm::plant::ArmModel> arm;
  if (n == 2) arm = std::make_unique<adaptarm::plant::TwoLinkPaperArm>(adaptarm::plant::TwoLinkParams{});
  else arm = adaptarm::plant::load_urdf_arm(ADAPTARM_CONFIG_DIR "/robots/seven_dof.urdf", "base_link", "flange",
                                            Eigen::Vector3d(0, 0, -9.81));
  const adaptarm::plant::FrictionModel friction;
  ControllerConfig config;
  config.type = type;
  config.frame.gravity_feedforward = gravity_feedforward;
  config = resolve_for_arm(config, *arm, &friction, 1e-3);
  return make_controller(config, n, arm, &friction);
}

void step_loop(benchmark::State& state, const std::string& type, int n, bool gravity_feedforward = false) {
  auto controller = shipped_controller(type, n, gravity_feedforward);
  // The reference is an input of the step (the node evaluates it): one period of the paper's
  // sine (ω = 1 rad/s, 6283 steps) is computed before the loop; its own cost is the reference_* rows.
  const SineTrajectory reference = SineTrajectory::paper(n);
  std::vector<Reference> refs(static_cast<std::size_t>(std::round(2 * M_PI / 1e-3)));
  for (std::size_t k = 0; k < refs.size(); ++k) reference.evaluate(1e-3 * static_cast<double>(k), refs[k]);
  // The weights the step passes over (docs/performance.md, "Controller step": their arithmetic
  // floor); with M̂ symmetric, n(n + 1)/2 of its columns.
  double weights = 0;
  for (int i = 0; i < controller->estimator().weight_set_count(); ++i)
    weights += static_cast<double>(controller->estimator().weight_set(i).weights.size());
  state.counters["weights"] = weights;
  Eigen::VectorXd q = Eigen::VectorXd::Constant(n, 0.1), qd = Eigen::VectorXd::Zero(n), tau(n);
  std::size_t k = 0;
  for (auto _ : state) {
    const double t = 1e-3 * static_cast<double>(k);
    controller->step(t, q, qd, refs[k % refs.size()], 1e-3, tau);
    q += 1e-3 * qd;  // keep the inputs moving so nothing is hoisted out of the loop
    qd = 0.9 * qd + 0.01 * tau.cwiseMin(1).cwiseMax(-1);
    ++k;
    benchmark::DoNotOptimize(tau.data());
  }
}

// The step's floor on this CPU: only its two passes over every weight of the shipped RBF-SMC
// (Ŵᵀh, and the gradient step with the leakage/ball scale), the laws' own kernels on weight sets
// of the step's shapes; no basis, no coefficients, no projection.
void weight_passes(benchmark::State& state, int n) {
  auto controller = shipped_controller("rbf_smc", n);
  std::vector<Eigen::MatrixXd> weights;
  std::vector<Eigen::VectorXd> basis, out, step, scale;
  double count = 0;
  for (int i = 0; i < controller->estimator().weight_set_count(); ++i) {
    const Eigen::MatrixXd& w = controller->estimator().weight_set(i).weights;
    weights.push_back(Eigen::MatrixXd::Constant(w.rows(), w.cols(), 0.01));
    basis.push_back(Eigen::VectorXd::LinSpaced(w.rows(), 0.1, 1.0));
    out.push_back(Eigen::VectorXd::Zero(w.cols()));
    step.push_back(Eigen::VectorXd::Constant(w.cols(), 1e-6));
    scale.push_back(Eigen::VectorXd::Constant(w.cols(), 1.0));
    count += static_cast<double>(w.size());
  }
  for (auto _ : state) {
    for (std::size_t i = 0; i < weights.size(); ++i) {
      const int rows = static_cast<int>(weights[i].rows()), cols = static_cast<int>(weights[i].cols());
      kernels::column_dots(weights[i].data(), rows, cols, basis[i].data(), out[i].data());
      kernels::rank_one_step(weights[i].data(), rows, cols, basis[i].data(), step[i].data(), scale[i].data());
      benchmark::DoNotOptimize(out[i].data());
    }
    benchmark::ClobberMemory();
  }
  state.counters["weights"] = count;
}

void reference_loop(benchmark::State& state, int n) {
  const SineTrajectory reference = SineTrajectory::paper(n);
  Reference ref;
  double t = 0;
  for (auto _ : state) {
    reference.evaluate(t, ref);
    t += 1e-3;
    benchmark::DoNotOptimize(ref.qdd.data());
  }
}
}  // namespace

BENCHMARK_CAPTURE(step_loop, rbf_smc_2link, std::string("rbf_smc"), 2);
BENCHMARK_CAPTURE(step_loop, rbf_smc_7link, std::string("rbf_smc"), 7);
BENCHMARK_CAPTURE(step_loop, rbf_smc_gravity_feedforward_2link, std::string("rbf_smc"), 2, true);
BENCHMARK_CAPTURE(step_loop, rbf_smc_gravity_feedforward_7link, std::string("rbf_smc"), 7, true);
BENCHMARK_CAPTURE(step_loop, rbf_global_2link, std::string("rbf_global"), 2);
BENCHMARK_CAPTURE(step_loop, adaptive_fuzzy_2link, std::string("adaptive_fuzzy"), 2);
BENCHMARK_CAPTURE(step_loop, wavelet_2link, std::string("wavelet"), 2);
BENCHMARK_CAPTURE(step_loop, pd_robust_2link, std::string("pd_robust"), 2);
BENCHMARK_CAPTURE(step_loop, computed_torque_2link, std::string("computed_torque"), 2);
BENCHMARK_CAPTURE(weight_passes, rbf_smc_weights_2link, 2);
BENCHMARK_CAPTURE(weight_passes, rbf_smc_weights_7link, 7);
BENCHMARK_CAPTURE(reference_loop, reference_2link, 2);
BENCHMARK_CAPTURE(reference_loop, reference_7link, 7);

BENCHMARK_MAIN();
