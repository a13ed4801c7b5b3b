#pragma once
/// @file
/// Plain configuration aggregates of every controller, with the defaults chosen in
/// docs/control-law.md (paper gains λ = 5, K = 20; adaptation gains = best of the declared grid
/// Φ ∈ {1 … 500} × leakage ∈ {0, 0.01, 0.1} by RMS e over 5–10 s, paper nominal case).
/// Per-joint vectors are std::vector<double> of size 1 (broadcast to all joints) or n.
/// Validation happens in the constructors (std::invalid_argument naming field and value).

#include <string>
#include <vector>

#include "adaptarm/controller/basis.hpp"
#include "adaptarm/controller/sliding_frame.hpp"

namespace adaptarm::control {

/// The shared frame (SPEC §2.1); identical for every method in a comparison.
struct FrameConfig {
  std::vector<double> lambda = {5.0};  ///< Λ > 0 [1/s] (paper)
  std::vector<double> K = {20.0};      ///< K > 0 [N·m·s/rad] (paper)
  /// K_s ≥ 0 [N·m]; ≥ ε0 + bound of T_d (0.5) + Coulomb friction (0.5) no smooth net can fit.
  std::vector<double> Ks = {1.0};
  BoundaryLayer boundary_layer = BoundaryLayer::Tanh;
  double phi = 0.05;                   ///< boundary-layer width φ > 0 [rad/s]
  std::vector<double> effort_limit;    ///< |τ| clamp > 0 [N·m]; empty = no clamp (+inf)
};

/// RBF-SMC, structured (paper §4.1): networks for M̂(q), Ĉ(q, q̇), Ĝ(q), F̂(q̇).
/// Inputs: mass and gravity x = q (n); coriolis x = [q; q̇] (2n); friction x = q̇ (n).
struct RbfStructuredConfig {
  CentreLayout mass{CentreLayout::Kind::Diagonal, {-1.0, -0.5, 0.0, 0.5, 1.0}, {}, {1.0}};
  CentreLayout coriolis{CentreLayout::Kind::Diagonal, {-1.0, -0.5, 0.0, 0.5, 1.0}, {}, {1.0}};
  CentreLayout gravity{CentreLayout::Kind::Diagonal, {-1.0, -0.5, 0.0, 0.5, 1.0}, {}, {1.0}};
  CentreLayout friction{CentreLayout::Kind::Diagonal, {-1.0, -0.5, 0.0, 0.5, 1.0}, {}, {1.0}};
  double gain_mass = 500.0;      ///< Φ_M ≥ 0 (0 = that network is frozen)
  double gain_coriolis = 500.0;  ///< Φ_C ≥ 0
  double gain_gravity = 500.0;   ///< Φ_G ≥ 0
  double gain_friction = 500.0;  ///< Φ_F ≥ 0
  double leakage = 0.01;        ///< e-modification k ≥ 0 (Ŵ̇ ∋ −k Φ ‖s‖ Ŵ)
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
};

/// Adaptive fuzzy AF-A (SPEC §2.3): normalised Gaussian basis on x_i = [q_i, q̇_i] per joint,
/// memberships at `levels` on each input, product inference → levels² rules per joint.
struct FuzzyConfig {
  std::vector<double> levels = {-1.0, -0.5, 0.0, 0.5, 1.0};
  /// Membership standard deviation d > 0, μ = exp(−(x − c)²/(2d²)); notes' σ = 0.5 in
  /// exp(−((x − c)/σ)²) is d = σ/√2 ≈ 0.354.
  double width = 0.354;
  double gain = 200.0;          ///< Γ_f ≥ 0
  double leakage = 0.0;         ///< σ-modification σ ≥ 0 (θ̇ ∋ −σ Γ_f θ)
};

/// Wavelet network (notes §4): per joint, x_i = [q_i, q̇_i], product Mexican hats.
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
};

/// Everything make_controller() needs. `type` selects the estimator:
/// "rbf_smc", "rbf_global", "adaptive_fuzzy", "wavelet", "pd_robust", "computed_torque".
struct ControllerConfig {
  std::string type = "rbf_smc";
  FrameConfig frame;
  RbfStructuredConfig rbf_structured;
  RbfGlobalConfig rbf_global;
  FuzzyConfig fuzzy;
  WaveletConfig wavelet;
};

/// Per-joint vector from a size-1-or-n list; throws std::invalid_argument naming `field`.
Eigen::VectorXd broadcast(const std::vector<double>& values, int dof, const std::string& field);

/// FrameGains of a FrameConfig (sizes broadcast; values checked by SlidingFrame).
FrameGains make_frame_gains(const FrameConfig& config, int dof);

}  // namespace adaptarm::control
