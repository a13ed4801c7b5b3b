#pragma once
// Tracking and effort metrics of one closed-loop run, computed streaming from the per-step
// samples so a 10 s / 1 kHz run needs no stored series.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace adaptarm::metrics {

/// Metrics of one joint. Units: rad for errors, rad·s for IAE, N·m for torques, N·m/s for TV.
struct JointMetrics {
  double rms_error = 0;         ///< √(mean e²) over the whole run
  double rms_error_after = 0;   ///< √(mean e²) for t ≥ window_start (the steady part)
  double max_error = 0;         ///< max |e| over the whole run (the transient peak)
  double max_error_after = 0;   ///< max |e| for t ≥ window_start
  double iae = 0;               ///< ∫|e| dt over the whole run (rectangle rule at the sample period)
  double rms_torque = 0;        ///< √(mean τ²) over the whole run
  double torque_tv = 0;         ///< Σ|τ[k] − τ[k−1]| / duration: chattering; depends on the sample period
  double peak_torque = 0;       ///< max |τ|
};

struct RunMetrics {
  std::string controller;       ///< e.g. "rbf_smc"
  std::string scenario;         ///< e.g. "paper_nominal"
  double sample_period = 0;     ///< s; the control period the samples were taken at
  double window_start = 0;      ///< s; start of the "after" window
  double duration = 0;          ///< s; time between the first and the last sample
  long samples = 0;
  std::vector<JointMetrics> joints;
  /// Empty for a run that completed; otherwise why it failed (SPEC §11: diverged or e-stopped),
  /// e.g. "e-stop at step 2: velocity limit on joint 7: |q̇| = 32 rad/s > 20 rad/s".
  std::string failure;
  bool failed() const { return !failure.empty(); }
};

/// Accumulates samples (t, e, τ) in time order. One sample per control step.
class MetricsAccumulator {
 public:
  /// window_start: start of the steady window (paper: 5 s); sample_period > 0.
  MetricsAccumulator(int dof, double sample_period, double window_start);

  void add(double t, const Eigen::VectorXd& error, const Eigen::VectorXd& torque);
  RunMetrics finish(std::string controller, std::string scenario) const;

 private:
  int dof_;
  double sample_period_;
  double window_start_;
  long n_ = 0, n_after_ = 0;
  double t_first_ = 0, t_last_ = 0;
  Eigen::VectorXd sum_e2_, sum_e2_after_, max_e_, max_e_after_, sum_abs_e_, sum_tau2_, tv_, peak_tau_,
      last_tau_;
};

}  // namespace adaptarm::metrics
