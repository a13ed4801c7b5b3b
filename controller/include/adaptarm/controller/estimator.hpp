#pragma once
/// @file
/// The part that differs between controllers: the estimate f̂ of
/// f = M(q) q̈_r + C(q, q̇) q̇_r + G(q) + F(q̇) (paper eq 15) and its adaptation.
///
/// Step protocol (Controller::step): estimate() at the current signals (caches the basis), the
/// frame computes τ, then adapt() integrates the laws over the control period with that cached
/// basis (gradient terms explicit Euler, leakage implicit). The laws are driven by
/// FrameSignals::s_adapt, not s: zero on joints whose command is clamped in the direction the
/// adaptation would push (anti-windup). Neither call allocates.

#include <Eigen/Core>
#include <limits>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "adaptarm/common/parameters.hpp"
#include "adaptarm/controller/sliding_frame.hpp"

namespace adaptarm::controller {

/// One adaptive weight matrix Ŵ (nodes × outputs) and its adaptation gain Φ.
struct WeightSet {
  std::string name;           ///< e.g. "mass", "coriolis", "global"
  Eigen::MatrixXd weights;    ///< Ŵ, the running estimate
  Eigen::MatrixXd initial;    ///< Ŵ(0), restored by reset()
  Eigen::MatrixXd reference;  ///< W* used by the Lyapunov diagnostic W̃ = W* − Ŵ (default 0)
  double gain = 0;            ///< Φ ≥ 0 (0 = frozen)
  /// μ_c > 0 per column: column c adapts with Φ·μ_c (inertia scaling; default 1).
  Eigen::VectorXd column_gain;
  Eigen::VectorXd column_gain_inverse;  ///< 1/μ_c (the Lyapunov diagnostic's weights)
  /// ‖Ŵ[:, c]‖ ≤ column_bound_c after every step (projection onto the ball; default +inf).
  Eigen::VectorXd column_bound;
  /// ‖Ŵ[:, c]‖² after the last step, kept by the laws (integrate_weights updates it in O(1) per
  /// column from Ŵᵀh; exact again every kNormRefreshSteps steps): the ball test and the
  /// telemetry without a pass over the weights.
  Eigen::VectorXd column_norm2;
  bool reference_is_zero = true;  ///< W* = 0: the Lyapunov term needs only column_norm2
  int steps_since_refresh = 0;
};

/// Frobenius / Euclidean norms of the estimated model parts; NaN where a method has none.
struct ModelNorms {
  static constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
  double mass = kNone;      ///< ‖M̂‖_F [kg·m²]
  double coriolis = kNone;  ///< ‖Ĉ‖_F [kg·m²/s]
  double gravity = kNone;   ///< ‖Ĝ‖ [N·m]
  double friction = kNone;  ///< ‖F̂‖ [N·m]
};

class Estimator {
 public:
  virtual ~Estimator() = default;
  Estimator(const Estimator&) = delete;
  Estimator& operator=(const Estimator&) = delete;

  int dof() const { return dof_; }
  /// The ControllerConfig::type that builds this estimator.
  virtual std::string_view type() const = 0;

  /// f̂ (size n) at `signals`; caches what adapt() needs.
  virtual void estimate(const FrameSignals& signals, Eigen::VectorXd& f_hat) = 0;
  /// One explicit-Euler step of the adaptation laws over dt [s], using the basis cached by the
  /// last estimate(). Methods without adaptation do nothing.
  virtual void adapt(const FrameSignals& signals, double dt) = 0;
  /// Weights, centres, widths back to their initial values.
  virtual void reset();

  virtual ModelNorms model_norms() const { return {}; }

  /// Moves the weights (the minimum-norm change along the basis of the last estimate()) so that
  /// the estimate at those signals holds `gravity` (size n, the nominal G(q(0)), frame.start_blend):
  /// Ĝ of the structured networks, f̂_i itself of a per-joint network. `gravity_jacobian` (n × n,
  /// ∂G_k/∂q_a of the nominal model there): a network on q may also take G's slope (RBF-SMC's Ĝ,
  /// rbf_smc.gravity_seed_slope); the per-joint networks (inputs e, ė, q_d, … of their own joint)
  /// ignore it. Ŵ(0) is then the network's start, not a term added to the law. Default (no
  /// weights: PD + robust, computed torque): nothing.
  virtual void seed_gravity(const Eigen::VectorXd& /*gravity*/, const Eigen::MatrixXd& /*gravity_jacobian*/) {}
  /// True when f̂ already holds the arm model's G(q) (computed torque's inverse dynamics): the
  /// Controller then adds no frame.gravity_feedforward, so G is counted once.
  virtual bool estimate_holds_model_gravity() const { return false; }

  // Adaptive weights, explicit so tests and tools can read, set and compare them.
  int weight_set_count() const { return static_cast<int>(weight_sets_.size()); }
  const WeightSet& weight_set(int index) const;
  /// Throws std::invalid_argument on a bad index, a shape mismatch or a non-finite entry.
  void set_weights(int index, const Eigen::MatrixXd& weights);
  void set_reference_weights(int index, const Eigen::MatrixXd& reference);
  /// ‖Ŵ_i‖_F of set `index` from the kept column norms (telemetry; relative error ≲ 1e-12).
  double weight_norm(int index) const;
  /// The step's telemetry in one pass over the sets: returns the weight part of paper eq 20,
  /// ½ Σ_i tr(W̃_iᵀ Γ_i⁻¹ W̃_i) = ½ Σ_i Σ_c ‖W*_i − Ŵ_i‖²_c/(Φ_i μ_c) over the sets with Φ_i > 0
  /// (Γ_i = Φ_i diag(μ)), and writes every set's weight_norm() (to rounding) into
  /// norms[0 … weight_set_count()).
  double weight_telemetry(double* norms) const;
  /// Steps between exact recomputations of the incrementally kept norms (bounds their drift
  /// to ~kNormRefreshSteps·ε relative).
  static constexpr int kNormRefreshSteps = 256;

  /// Declares the estimator-specific live parameters (gains, leakage, ...) in the Controller's
  /// registry, after the frame's; the entries are bound to this estimator. Default: none.
  virtual void declare_parameters(common::ParameterRegistry& /*registry*/) {}

 protected:
  explicit Estimator(int dof);
  /// Adds a nodes × outputs set filled with `initial`; returns its index.
  int add_weight_set(std::string name, int nodes, int outputs, double initial, double gain);
  /// Ŵ̇ = Φ (basis gradᵀ − leak Ŵ) over dt, the gradient explicit and the leakage implicit:
  /// Ŵ ← (Ŵ + dt Φ basis gradᵀ)/(1 + dt Φ leak), stable for any dt Φ leak. One basis (nodes)
  /// shared by all outputs, grad the output gradient (outputs), `projection` = Ŵᵀ basis before
  /// the step (what estimate() computed; it keeps column_norm2 without a pass over Ŵ).
  /// leak = k ‖s‖ (e-modification) or σ (σ-modification).
  /// `rate_scale` multiplies Φ this step (the normalised gradient's 1/(1 + γN)); column c uses
  /// Φ μ_c; columns are then projected onto ‖Ŵ[:, c]‖ ≤ column_bound_c (to ≲ 1e-12 relative:
  /// the ball test uses the kept norm). `extra_step` (outputs, or null) adds extra_step_c·basis
  /// to column c before the leakage, in the same pass (the M̂ projection's weight correction).
  /// `basis2` = ‖basis‖² (the caller has it).
  void integrate_weights(int index, const Eigen::VectorXd& basis, double basis2, const Eigen::VectorXd& grad,
                         const Eigen::VectorXd& projection, double leak, double dt,
                         double rate_scale = 1.0, const double* extra_step = nullptr);
  /// Ŵ̇[:, i] = Φ μ_i (basis[:, i] s_i − leak Ŵ[:, i]), integrated as integrate_weights: one
  /// network per joint i.
  void integrate_joint_weights(int index, const Eigen::MatrixXd& basis, const Eigen::VectorXd& s,
                               double leak, double dt);
  /// seed_gravity of set `index` whose column i is joint i's output with basis[:, i] (or
  /// basis[:, 0] for every column when basis has one column): Ŵ[:, i] += h (target_i − Ŵ[:, i]ᵀh)/‖h‖².
  void seed_columns(int index, const Eigen::Ref<const Eigen::MatrixXd>& basis, const Eigen::VectorXd& target);
  /// column_gain of a set from per-joint μ (size n): column c gets μ[c / per_joint].
  void set_row_gains(int index, const Eigen::VectorXd& joint_gain, int columns_per_joint);
  /// Projection of every column onto its ball, with exact column norms.
  void bound_columns(WeightSet& set);
  /// Exact column_norm2 of a set whose weights changed outside the laws.
  static void refresh_norms(WeightSet& set);

  /// The registry half of a table walk (controller/config.hpp): a visitor that declares each live
  /// entry as the variable the law reads, `config.*member` (the estimator's own copy), or the
  /// gain of weight set k for the k-th member of `set_gains`.
  template <class Config>
  auto live_parameters(common::ParameterRegistry& registry, Config& config, std::vector<double Config::*> set_gains) {
    return [this, &registry, &config, set_gains](const common::ParameterSpec& spec, auto member) {
      if (!spec.live) return;
      if constexpr (std::is_same_v<decltype(member), bool Config::*>) {
        registry.add_flag(spec.name, config.*member);
      } else {
        double* variable = &(config.*member);
        for (std::size_t k = 0; k < set_gains.size(); ++k)
          if (set_gains[k] == member) variable = &weight_sets_[k].gain;
        registry.add_number(spec.name, spec.constraint, spec.units, *variable);
      }
    };
  }
  /// The validation half: each entry of the table in `config` checked, "<section>.<name> =
  /// <value>: <why>" (std::invalid_argument).
  template <class Config>
  static auto valid_parameters(const Config& config, const std::string& section) {
    return [&config, section](const common::ParameterSpec& spec, auto member) {
      common::require_valid(spec, section + ".", config.*member, 1);
    };
  }

  std::vector<WeightSet> weight_sets_;

 private:
  int dof_;
  // integrate_weights(): per column the step along the basis and the factor after it (leakage, ball).
  Eigen::VectorXd column_step_, column_scale_;
};

}  // namespace adaptarm::controller
