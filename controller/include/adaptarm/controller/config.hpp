#pragma once
/// @file
/// Plain configuration aggregates of every controller, with the defaults chosen in
/// docs/control-law.md. Frame gains left empty are derived from the arm (resolve_for_arm());
/// the paper's numbers (λ = 5, K = 20, …) live in config/runs/paper_*.yaml.
/// Per-joint vectors are std::vector<double> of size 1 (broadcast to all joints) or n.
/// Validation happens in the constructors (std::invalid_argument naming field and value).

#include <string>
#include <vector>

#include "adaptarm/controller/arm_scales.hpp"
#include "adaptarm/controller/basis.hpp"
#include "adaptarm/controller/sliding_frame.hpp"

namespace adaptarm::controller {

/// The shared frame (SPEC §2.1); identical for every method in a comparison.
/// Λ, K, K_s empty = derived from the arm's inertia and the control period (derive_frame_gains).
struct FrameConfig {
  std::vector<double> lambda;          ///< Λ > 0 [1/s]
  std::vector<double> K;               ///< K > 0 [N·m·s/rad]
  /// K_s ≥ 0 [N·m]; theory: ≥ ε0 + bound of T_d (+ the Coulomb step no smooth net can fit).
  std::vector<double> Ks;
  BoundaryLayer boundary_layer = BoundaryLayer::Tanh;
  double phi = 0.05;                   ///< boundary-layer width φ > 0 [rad/s]
  /// Adapt on s_Δ = s − φ sat(s/φ) (no adaptation inside the layer, where the robust term and
  /// the chatter of a discrete loop live) instead of s.
  bool dead_zone = true;
  std::vector<double> effort_limit;    ///< |τ| clamp > 0 [N·m]; empty = the arm's (or none)
  /// T_b ≥ 0 [s]: start from the measured state. The tracked reference starts at the state of
  /// the first step and blends into q_d over T_b (StartBlend), and that step's weights are moved
  /// so that the estimate holds the nominal model's G(q(0)) (Estimator::seed_gravity; needs the
  /// arm's model; not with gravity_feedforward, which adds G itself). 0 = track q_d from the first
  /// step with the initial weights (the paper).
  double start_blend = 0;
  /// Nominal gravity + learnt residual: f̂ = G_nom(q) + the estimator's output at every step, G_nom
  /// of the arm's nominal model (needs it), so the networks learn f − G_nom and start from their
  /// initial weights (no gravity seed of start_blend, value or slope; the Coulomb seed stays).
  /// computed_torque's f̂ already holds the model's G: a no-op there. Off = the paper's f̂.
  bool gravity_feedforward = false;
};

/// RBF-SMC, structured (paper §4.1): networks for M̂(q), Ĉ(q, q̇), Ĝ(q), F̂(q̇).
/// Inputs: mass and gravity x = q (n); coriolis x = [q; q̇] (2n); friction x = q̇_r (n; q̇ with
/// friction_at_reference off).
struct RbfStructuredConfig {
  /// Per-input layouts on the normalised inputs: 5 levels per joint angle, 3 per velocity.
  CentreLayout mass{CentreLayout::Kind::PerInput, {-1.0, -0.5, 0.0, 0.5, 1.0}, {}, {0.5}};
  CentreLayout coriolis{CentreLayout::Kind::PerInput, {-1.0, 0.0, 1.0}, {}, {0.7}};
  CentreLayout gravity{CentreLayout::Kind::PerInput, {-1.0, -0.5, 0.0, 0.5, 1.0}, {}, {0.5}};
  CentreLayout friction{CentreLayout::Kind::PerInput, {-1.0, 0.0, 1.0}, {}, {0.7}};
  double gain_mass = 500.0;      ///< Φ_M ≥ 0 (0 = that network is frozen)
  double gain_coriolis = 500.0;  ///< Φ_C ≥ 0
  double gain_gravity = 500.0;   ///< Φ_G ≥ 0
  double gain_friction = 500.0;  ///< Φ_F ≥ 0
  /// Φ_Fc ≥ 0 of the Coulomb feature (× μ_k, not normalised). With the frame's s-loop its learning
  /// loop is λ² + ω_s λ + Φ_Fc = 0 (ω_s = K_k/m_k = 100/s at the derived 1 kHz frame), damped
  /// ζ = ω_s/(2√Φ_Fc) = 2.2 at 500 (docs/control-law.md, "The second held-out set").
  double gain_coulomb = 500.0;
  double leakage = 0.01;        ///< e-modification k ≥ 0 (Ŵ̇ ∋ −k Φ ‖s‖ Ŵ)
  /// Row k's columns adapt with Φ·m_k (m_k the joint's effective inertia, ArmScales): the same
  /// adaptation speed on a 3 kg·m² shoulder and a 0.001 kg·m² wrist. Off: Φ for every row.
  bool scale_by_inertia = true;
  /// γ ≥ 0 of the normalised gradient Ŵ̇ = Φ m_k h gᵀ/(1 + γ N), N the regressor's squared norm
  /// ‖h_M‖²‖q̈_r‖² + ‖h_C‖²‖q̇_r‖² + ‖h_G‖² + ‖h_F‖²; 0 = plain gradient.
  double normalisation = 1.0;
  /// Inputs q, q̇ divided by the arm's position/velocity ranges (centred), so the levels ±1 span
  /// the joint range whatever the arm. Off: raw rad, rad/s.
  bool normalise_inputs = true;
  /// M̂ used in f̂ projected onto {α I ⪯ D^{-1/2} M̂ D^{-1/2} ⪯ β I} (symmetric, SPD), α, β the
  /// arm's normalised eigenvalue range divided/multiplied by mass_bound_margin.
  bool project_mass = true;
  double mass_bound_margin = 4.0;  ///< ≥ 1
  /// Every weight column kept at ‖Ŵ[:, c]‖ ≤ W_max,c = weight_bound_margin × the arm's bound of
  /// that element (max |M_kl|, |C_kl|, |G_k|, |F_k| over the sample); 0 = no bound.
  double weight_bound_margin = 4.0;
  /// M̂ parametrised symmetric, as M is: one weight column per element of the upper triangle,
  /// n(n + 1)/2 (docs/control-law.md). Off: the paper's n² columns, one per element (its runs).
  bool symmetric_mass = true;
  /// The Coulomb feature of F̂ (docs/control-law.md, "Friction that learns"): F̂_k gains
  /// ŵ_k tanh(q̇_k/ε_k), one weight per joint on its own velocity, ε_k = coulomb_width × the
  /// joint's velocity range (1 rad/s on an unknown arm): a smooth network cannot represent the
  /// step F_c sgn(q̇) (its error near q̇ = 0 is F_c), this feature can (error only at |q̇| ≲ 3ε).
  /// Adapted with gain_coulomb (× μ_k), not normalised (|tanh| ≤ 1 bounds its rate). 0 = off
  /// (the paper's F̂).
  double coulomb_width = 0.005;
  /// ŵ_c,k(0) = coulomb_seed × the robot file's Coulomb friction F_c,k (the controller's nominal,
  /// never the plant's; 0 where the file gives none): a start that does not stick (docs/
  /// control-law.md, "A start from the nominal model"). 0 = from zero, as every other weight.
  double coulomb_seed = 1.0;
  /// A light joint's Coulomb weight learns faster: joint k's rate is gain_coulomb × μ_k with
  /// μ_k = min(4 m_k, max(m_k, F_c,k / a_c)), a_c this value [rad/s²], m_k its effective inertia,
  /// F_c,k the nominal Coulomb friction. The inertia-scaled rate starves a joint whose friction
  /// outweighs its inertia (a harmonic-drive wrist: F_c/m ≈ 10³ rad/s²), which sticks for a
  /// second where the nominal F_c is low; 4× keeps its learning loop damped (ζ ≥ 1.1 at gain 500;
  /// docs/control-law.md, "Friction that learns"). 144 rad/s²: the UR wrists (F_c/m ≈ 10³ at
  /// uniform friction) take the full 4×, the other joints of the campaign arms little or nothing;
  /// measured on the four campaign sets. 0 = the inertia-scaled rate everywhere (the paper runs
  /// have no Coulomb feature).
  double coulomb_reference_acceleration = 144.0;
  /// With frame.start_blend (and no frame.gravity_feedforward, which seeds nothing), Ĝ's start
  /// holds the nominal G(q(0)) and its slope ∂G/∂q there (the
  /// minimum-norm weights for both): G to first order over the sine's few tenths of a radian
  /// before any reversal has told gravity and Coulomb friction apart (docs/control-law.md,
  /// "A start from the nominal model"). Off: G(q(0)) only.
  bool gravity_seed_slope = true;
  /// F̂ (its network and the Coulomb feature) evaluated at the reference velocity q̇_r = q̇_d + Λe
  /// instead of the measured q̇ (docs/control-law.md, "Friction at the reference velocity"): the
  /// residual F(q̇) − F(q̇_r) of a monotone friction is dissipative (sᵀ(F(q̇_r) − F(q̇)) ≥ 0, since
  /// s = q̇_r − q̇), and a stuck joint (q̇ = 0) still gets its breakaway torque. Off: F̂(q̇), the
  /// paper's (its runs).
  bool friction_at_reference = true;
  double initial_weight = 0.0;  ///< Ŵ(0), every entry (paper §4.2: zero)
  bool adapt_centres = false;   ///< gradient laws on centres and widths (off: measured no merit)
  double centre_rate = 0.5;     ///< Φ_c ≥ 0
  double width_rate = 0.5;      ///< Φ_d ≥ 0
  double width_min = 0.1;       ///< projection d ≥ width_min > 0
  double centre_margin = 0.5;   ///< centres kept in the initial bounding box ± margin ≥ 0
};

/// RBF-SMC, global (option): one network per joint on z_i = [e_i, ė_i, q_d,i, q̇_d,i, q̈_d,i].
struct RbfGlobalConfig {
  CentreLayout layout{CentreLayout::Kind::Diagonal,
                      {-1.5, -1.0, -0.5, 0.0, 0.5, 1.0, 1.5}, {}, {1.0}};
  double gain = 500.0;          ///< Φ_w ≥ 0
  double leakage = 0.0;         ///< e-modification k ≥ 0
  double initial_weight = 0.0;  ///< Ŵ(0)
  bool scale_by_inertia = true; ///< joint i adapts with Φ_w·m_i (as RbfStructuredConfig)
};

/// Adaptive fuzzy AF-A (SPEC §2.3): normalised Gaussian basis on x_i = [q_i, q̇_i] per joint,
/// memberships at `levels` on each input, product inference → levels² rules per joint.
struct FuzzyConfig {
  std::vector<double> levels = {-1.0, -0.5, 0.0, 0.5, 1.0};
  /// Membership standard deviation d > 0, μ = exp(−(x − c)²/(2d²)); the literature's σ = 0.5 in
  /// exp(−((x − c)/σ)²) is d = σ/√2 ≈ 0.354.
  double width = 0.354;
  double gain = 200.0;          ///< Γ_f ≥ 0
  double leakage = 0.0;         ///< σ-modification σ ≥ 0 (θ̇ ∋ −σ Γ_f θ)
  bool scale_by_inertia = true; ///< joint i adapts with Γ_f·m_i
};

/// Wavelet network: per joint, x_i = [q_i, q̇_i], product Mexican hats.
struct WaveletConfig {
  /// Initial translations: node j at (levels_j, levels_j) (diagonal layout).
  std::vector<double> levels = {-1.0, -0.5, 0.0, 0.5, 1.0};
  double dilation = 1.0;           ///< d(0) > 0
  double dilation_min = 0.2;       ///< projection d ≥ dilation_min > 0
  double translation_margin = 0.5; ///< translations kept in the initial box ± margin ≥ 0
  double gain = 200.0;             ///< Γ_w ≥ 0 (weights)
  double translation_rate = 0.5;   ///< Γ_m ≥ 0
  double dilation_rate = 0.5;      ///< Γ_d ≥ 0
  double leakage = 0.0;            ///< e-modification k ≥ 0 on the weights
  bool scale_by_inertia = true;    ///< joint i's weights adapt with Γ_w·m_i
};

// The estimators' parameter tables (adaptarm/common/parameters.hpp): `visit(spec, &Config::m)`
// for each number and flag of the config, in the order `adaptarm param` lists the live ones. The
// YAML section of the type (config/), the estimator's constructor (validation, "<section>.<name>
// = <value>: <why>") and, for the live entries, its declare_parameters() all walk them. The
// layouts and levels (lists) are read and checked with the basis; mass_bound_margin's >= 1 is
// checked beside its Positive. Defaults: the members' initial values above.
template <class Visit>
void visit_rbf_structured_parameters(Visit&& visit) {
  using C = RbfStructuredConfig;
  using common::at_construction;
  using common::Constraint;
  using common::flag;
  using common::number;
  visit(number("gain_mass", Constraint::NonNegative), &C::gain_mass);
  visit(number("gain_coriolis", Constraint::NonNegative), &C::gain_coriolis);
  visit(number("gain_gravity", Constraint::NonNegative), &C::gain_gravity);
  visit(number("gain_friction", Constraint::NonNegative), &C::gain_friction);
  visit(number("gain_coulomb", Constraint::NonNegative), &C::gain_coulomb);
  visit(number("leakage", Constraint::NonNegative), &C::leakage);
  visit(at_construction(flag("scale_by_inertia")), &C::scale_by_inertia);
  visit(number("normalisation", Constraint::NonNegative), &C::normalisation);
  visit(at_construction(flag("normalise_inputs")), &C::normalise_inputs);
  visit(at_construction(flag("project_mass")), &C::project_mass);
  visit(at_construction(number("mass_bound_margin", Constraint::Positive)), &C::mass_bound_margin);
  visit(at_construction(number("weight_bound_margin", Constraint::NonNegative)), &C::weight_bound_margin);
  visit(at_construction(flag("symmetric_mass")), &C::symmetric_mass);
  visit(at_construction(number("coulomb_width", Constraint::NonNegative)), &C::coulomb_width);
  visit(at_construction(number("coulomb_seed", Constraint::NonNegative)), &C::coulomb_seed);
  visit(at_construction(number("coulomb_reference_acceleration", Constraint::NonNegative)),
        &C::coulomb_reference_acceleration);
  visit(at_construction(flag("gravity_seed_slope")), &C::gravity_seed_slope);
  visit(at_construction(flag("friction_at_reference")), &C::friction_at_reference);
  visit(at_construction(number("initial_weight", Constraint::Finite)), &C::initial_weight);
  visit(flag("adapt_centres"), &C::adapt_centres);
  visit(number("centre_rate", Constraint::NonNegative), &C::centre_rate);
  visit(number("width_rate", Constraint::NonNegative), &C::width_rate);
  visit(number("width_min", Constraint::Positive), &C::width_min);
  visit(at_construction(number("centre_margin", Constraint::NonNegative)), &C::centre_margin);
}

/// The weight update terms the global-basis estimators (RBF, fuzzy, wavelet) share: adaptation
/// gain and leakage (live), and whether the update is scaled by the inertia estimate.
template <class Config, class Visit>
void visit_weight_update_parameters(Visit&& visit) {
  using common::Constraint;
  visit(common::number("gain", Constraint::NonNegative), &Config::gain);
  visit(common::number("leakage", Constraint::NonNegative), &Config::leakage);
  visit(common::at_construction(common::flag("scale_by_inertia")), &Config::scale_by_inertia);
}

template <class Visit>
void visit_rbf_global_parameters(Visit&& visit) {
  visit_weight_update_parameters<RbfGlobalConfig>(visit);
  visit(common::at_construction(common::number("initial_weight", common::Constraint::Finite)), &RbfGlobalConfig::initial_weight);
}

template <class Visit>
void visit_fuzzy_parameters(Visit&& visit) {
  visit_weight_update_parameters<FuzzyConfig>(visit);
  visit(common::at_construction(common::number("width", common::Constraint::Positive)), &FuzzyConfig::width);
}

template <class Visit>
void visit_wavelet_parameters(Visit&& visit) {
  using C = WaveletConfig;
  visit_weight_update_parameters<C>(visit);
  visit(common::number("translation_rate", common::Constraint::NonNegative), &C::translation_rate);
  visit(common::number("dilation_rate", common::Constraint::NonNegative), &C::dilation_rate);
  visit(common::number("dilation_min", common::Constraint::Positive), &C::dilation_min);
  visit(common::at_construction(common::number("dilation", common::Constraint::Positive)), &C::dilation);
  visit(common::at_construction(common::number("translation_margin", common::Constraint::NonNegative)), &C::translation_margin);
}

/// Everything make_controller() needs. `type` selects the estimator:
/// "rbf_smc", "rbf_global", "adaptive_fuzzy", "wavelet", "pd_robust", "computed_torque".
struct ControllerConfig {
  std::string type = "rbf_smc";
  FrameConfig frame;
  RbfStructuredConfig rbf_structured;
  RbfGlobalConfig rbf_global;
  FuzzyConfig fuzzy;
  WaveletConfig wavelet;
  /// The arm the controller drives (resolve_for_arm); unknown = unit scales, no model bounds.
  ArmScales arm;
};

/// Per-joint vector from a size-1-or-n list; throws std::invalid_argument naming `field`.
Eigen::VectorXd broadcast(const std::vector<double>& values, int dof, const std::string& field);

/// FrameGains of a FrameConfig (sizes broadcast; values checked by SlidingFrame). Throws
/// std::invalid_argument if Λ, K or K_s is empty (not resolved for an arm).
FrameGains make_frame_gains(const FrameConfig& config, int dof);

/// `config` made concrete for one arm at one control period: `arm` sampled from the nominal
/// model (if not known yet), empty Λ, K, K_s derived (derive_frame_gains), empty effort limits
/// taken from the model's, every gain checked against the discrete-time bound
/// (check_discrete_gains). Idempotent. Throws std::invalid_argument with the figure and a
/// suggested value.
ControllerConfig resolve_for_arm(ControllerConfig config, const plant::ArmModel& model,
                                 const plant::FrictionModel* friction, double period);

}  // namespace adaptarm::controller
