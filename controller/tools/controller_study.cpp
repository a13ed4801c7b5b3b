// Tuning and boundary-layer study of docs/control-law.md: runs the paper case for every method
// over the pre-declared grid (same frame, same budget) and prints markdown tables.
// Usage: controller_study [grid|layer|centres|cases]   (default: all three)

#include <cstdio>
#include <string>

#include "paper_case.hpp"

using namespace adaptarm::controller;

namespace {

// The pre-declared grid (docs/control-law.md, "Comparison protocol"): 27 runs per method.
const double kGains[] = {1, 2, 5, 10, 20, 50, 100, 200, 500};
const double kLeakages[] = {0, 0.01, 0.1};
const char* kAdaptiveMethods[] = {"rbf_smc", "rbf_global", "adaptive_fuzzy", "wavelet"};

// Sets the method's adaptation gain(s) and leakage: the only tuned knobs.
void set_adaptation(ControllerConfig& config, double gain, double leakage) {
  auto& rbf = config.rbf_structured;
  rbf.gain_mass = rbf.gain_coriolis = rbf.gain_gravity = rbf.gain_friction = rbf.gain_coulomb = gain;
  rbf.leakage = leakage;
  config.rbf_global.gain = gain;
  config.rbf_global.leakage = leakage;
  config.fuzzy.gain = gain;
  config.fuzzy.leakage = leakage;
  config.wavelet.gain = gain;
  config.wavelet.leakage = leakage;
}

study::PaperCaseResult run(const ControllerConfig& config, const study::PaperCase& c) {
  const auto arm = std::make_shared<const adaptarm::plant::TwoLinkPaperArm>(adaptarm::plant::TwoLinkParams{});
  adaptarm::plant::JointFriction coulomb;
  coulomb.coulomb = 0.5;
  const auto friction = adaptarm::plant::FrictionModel::uniform(2, coulomb);
  ControllerConfig paper = config;
  const auto phi = config.frame.phi;
  const auto layer = config.frame.boundary_layer;
  study::use_paper_settings(paper);
  paper.frame.phi = phi;  // the layer study varies these
  paper.frame.boundary_layer = layer;
  auto controller = make_controller(paper, 2, arm, &friction);
  return study::run_paper_case(*controller, c);
}

void print_row(const std::string& label, const study::PaperCaseResult& r) {
  if (!r.completed) {
    std::printf("| %s | diverged | | | |\n", label.c_str());
    return;
  }
  std::printf("| %s | %.4f, %.4f | %.4f, %.4f | %.0f, %.0f | %.1f |\n", label.c_str(),
              r.rms_error[0], r.rms_error[1], r.max_error[0], r.max_error[1],
              r.torque_variation[0], r.torque_variation[1], r.max_abs_torque);
}

void header() {
  std::printf("| run | RMS e (t≥5 s) [rad] | max |e| (t≥5 s) [rad] | TV τ [N·m/s] | max |τ| [N·m] |\n");
  std::printf("|---|---|---|---|---|\n");
}

void grid() {
  study::PaperCase nominal;
  for (const char* method : kAdaptiveMethods) {
    std::printf("\n### %s\n", method);
    header();
    double best = INFINITY;
    std::string best_label;
    for (double gain : kGains)
      for (double leakage : kLeakages) {
        ControllerConfig config;
        config.type = method;
        set_adaptation(config, gain, leakage);
        const auto r = run(config, nominal);
        const std::string label = "Γ=" + std::to_string(gain).substr(0, 5) + " k=" + std::to_string(leakage).substr(0, 4);
        print_row(label, r);
        if (r.completed && r.rms_norm() < best) best = r.rms_norm(), best_label = label;
      }
    std::printf("best %s: %s (‖RMS‖ %.4f rad)\n", method, best_label.c_str(), best);
  }
}

void layer() {
  study::PaperCase nominal;
  std::printf("\n### boundary layer (rbf_smc defaults)\n");
  header();
  ControllerConfig config;
  config.frame.boundary_layer = BoundaryLayer::Sign;
  print_row("sign", run(config, nominal));
  for (double phi : {0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2}) {
    config.frame.boundary_layer = BoundaryLayer::Saturation;
    config.frame.phi = phi;
    print_row("sat φ=" + std::to_string(phi).substr(0, 5), run(config, nominal));
    config.frame.boundary_layer = BoundaryLayer::Tanh;
    print_row("tanh φ=" + std::to_string(phi).substr(0, 5), run(config, nominal));
  }
}

void centres() {
  study::PaperCase nominal;
  std::printf("\n### rbf_smc centre/width adaptation (defaults otherwise)\n");
  header();
  for (double rate : {0.0, 0.1, 0.5, 2.0}) {
    ControllerConfig config;
    config.rbf_structured.adapt_centres = rate > 0;
    config.rbf_structured.centre_rate = config.rbf_structured.width_rate = rate;
    print_row("Φ_c = Φ_d = " + std::to_string(rate).substr(0, 4), run(config, nominal));
  }
}

void cases() {
  const char* methods[] = {"rbf_smc", "rbf_global", "adaptive_fuzzy", "wavelet", "pd_robust", "computed_torque"};
  study::PaperCase nominal, payload, disturbance;
  payload.payload = 1;
  disturbance.strong_disturbance = true;
  for (const auto& [name, c] : {std::pair{"nominal", nominal}, std::pair{"+1 kg", payload},
                                std::pair{"20 sin 10t after 5 s", disturbance}}) {
    std::printf("\n### %s (defaults)\n", name);
    header();
    for (const char* method : methods) {
      ControllerConfig config;
      config.type = method;
      print_row(method, run(config, c));
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::string what = argc > 1 ? argv[1] : "all";
  if (what == "grid" || what == "all") grid();
  if (what == "layer" || what == "all") layer();
  if (what == "centres" || what == "all") centres();
  if (what == "cases" || what == "all") cases();
  return 0;
}
