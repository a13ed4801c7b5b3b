#pragma once
/// @file
/// The estimators: RBF structured (default), RBF global, adaptive fuzzy, wavelet network,
/// none (PD + robust) and the exact model (computed torque). Laws: docs/control-law.md.

#include <Eigen/Core>
#include <memory>
#include <utility>

#include "adaptarm/controller/basis.hpp"
#include "adaptarm/controller/config.hpp"
#include "adaptarm/controller/estimator.hpp"
#include "adaptarm/plant/arm_model.hpp"
#include "adaptarm/plant/friction.hpp"

namespace adaptarm::controller {

/// Paper §4.1: f̂ = M̂(q) q̈_r + Ĉ(q, q̇) q̇_r + Ĝ(q) + F̂(q̇), one RBF layer per part and one
/// weight column per matrix/vector element (M̂_kl = M̂_lk = Ŵ_M[:, mass_column(k, l)]ᵀ h_M,
/// Ĉ_kl = Ŵ_C[:, k n + l]ᵀ h_C, …). M is symmetric: M̂ has one column per element of the upper
/// triangle, n(n + 1)/2. Weight sets 0..3: "mass" (m_M × n(n+1)/2), "coriolis" (m_C × n²),
/// "gravity" (m_G × n), "friction" (m_F × n); set 4 "coulomb" (1 × n, with coulomb_width > 0):
/// F̂_k += ŵ_k tanh(q̇_k/ε_k). Law (docs/control-law.md): Ŵ̇ = Φ μ_c (h gᵀ − k ‖s_Δ‖ Ŵ)/(1 + γN),
/// e.g. Ŵ̇_M[:, c(k,l)] = Φ_M μ_c (h_M (s_Δ,k q̈_r,l + s_Δ,l q̈_r,k) − k ‖s_Δ‖ Ŵ_M[:, c])/(1 + γN)
/// (one term on the diagonal), with the weight columns kept in balls and the M̂ used in f̂
/// projected onto an SPD band from the arm.
class RbfStructured final : public Estimator {
 public:
  enum Part { kMass = 0, kCoriolis = 1, kGravity = 2, kFriction = 3 };
  static constexpr int kCoulomb = 4;  ///< weight set of the Coulomb feature (when coulomb_width > 0)
  /// Column of M̂_kl = M̂_lk in the "mass" set of a symmetric M̂ (the default): the upper
  /// triangle row by row, c = k n − k(k − 1)/2 + (l − k) for k ≤ l. (symmetric_mass off, the
  /// paper's layout: c = k n + l.)
  static int mass_column(int dof, int k, int l) {
    if (k > l) std::swap(k, l);
    return k * dof - k * (k - 1) / 2 + (l - k);
  }
  static int mass_columns(int dof) { return dof * (dof + 1) / 2; }
  /// Throws std::invalid_argument naming the field ("rbf_structured.<field>") and value. `arm`
  /// (may be unknown) gives the inertia scaling, input ranges and projection bounds.
  RbfStructured(int dof, const RbfStructuredConfig& config, const ArmScales& arm = {});

  std::string_view type() const override { return "rbf_smc"; }
  void estimate(const FrameSignals& signals, Eigen::VectorXd& f_hat) override;
  void adapt(const FrameSignals& signals, double dt) override;
  void reset() override;
  ModelNorms model_norms() const override;
  void seed_gravity(const Eigen::VectorXd& gravity, const Eigen::MatrixXd& gravity_jacobian) override;

  const GaussianLayer& layer(Part part) const { return layers_[part]; }
  /// Writable: the layers may then differ from the ones they shared an evaluation with.
  GaussianLayer& layer(Part part) {
    layers_moved_ = true;
    return layers_[part];
  }
  /// The latest M̂ (after projection) and Ĉ (n × n), Ĝ and F̂ (n).
  const Eigen::MatrixXd& mass_estimate() const { return mass_hat_; }
  /// (Ĉ row-major: its elements in the order of the coriolis weight set's columns, k n + l.)
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>& coriolis_estimate() const { return coriolis_hat_; }
  const Eigen::VectorXd& gravity_estimate() const { return gravity_hat_; }
  const Eigen::VectorXd& friction_estimate() const { return friction_hat_; }

  void declare_parameters(common::ParameterRegistry& registry) override;

  /// Eigenvalue band [low, high] of D^{-1/2} M̂ D^{-1/2} the projection keeps (project_mass).
  double mass_band_low() const { return mass_low_; }
  double mass_band_high() const { return mass_high_; }
  /// D^{-1/2} (size n): the scaling of the band (1 on an unknown arm).
  const Eigen::VectorXd& mass_band_scale() const { return inverse_sqrt_inertia_; }

  /// How the M̂ projection settled each estimate() since construction or reset().
  struct ProjectionCounts {
    long inside = 0;       ///< already in the band (Gershgorin discs or two LDLᵀ tests)
    long uniform = 0;      ///< wholly below or above: αD or βD
    long single_edge = 0;  ///< one eigenvalue out, along the last clamped direction (Rayleigh quotient, half-space)
    long eigen_solve = 0;  ///< the full (warm-started Jacobi) eigen-decomposition
  };
  const ProjectionCounts& projection_counts() const { return projection_counts_; }

 private:
  void project_mass_estimate();
  void compute_elements();  // elements_[p] = Ŵ_pᵀ h_p, every part
  bool project_single_edge();
  void project_two_by_two();
  void correct_mass_weights();  // the weight change that makes Ŵ_Mᵀh_M the projected M̂; M̂ ← it
  bool positive_definite_shifted(const Eigen::MatrixXd& a, double sign, double shift);
  bool inside_band(const Eigen::MatrixXd& a);  // mass_low_ I ≺ a ≺ mass_high_ I (two LDLᵀ tests)

  RbfStructuredConfig config_;
  Eigen::VectorXd position_centre_, position_scale_, velocity_scale_;  // input normalisation
  bool project_mass_ = false;
  double mass_low_ = 0, mass_high_ = 0;
  Eigen::VectorXd inverse_sqrt_inertia_, sqrt_inertia_;
  Eigen::MatrixXd mass_work_, mass_work_high_, mass_scaled_, mass_projected_;
  Eigen::MatrixXd eigenvectors_;  // of the last eigen-solve: the next one's warm start
  Eigen::VectorXd eigenvalues_;
  // The eigenvector of the one eigenvalue the last projection clamped (edge_known_): the start
  // of the next projection's Rayleigh quotient iteration.
  Eigen::VectorXd edge_vector_, edge_work_;
  bool edge_known_ = false;
  bool single_edge_last_ = false;  // the last projection was project_single_edge()'s: try it first
  ProjectionCounts projection_counts_;
  Eigen::VectorXd correction_step_;  // n²: the projection's weight change per M̂ column, Δ_c/‖h_M‖²
  bool mass_correction_pending_ = false;  // correction_step_ is this step's, for adapt() to apply
  GaussianLayer layers_[4];
  GaussianLayer initial_layers_[4];
  Eigen::VectorXd box_low_[4], box_high_[4];
  // Workspaces (sized at construction).
  Eigen::VectorXd input_[4], basis_[4], output_grad_[4], node_gain_[4], d_widths_[4];
  Eigen::VectorXd product_work_;  // estimate(): M̂ q̈_r
  Eigen::VectorXd exponentials_;  // estimate(): the layers' run exponents, then their exponentials (≤ Σ nodes)
  double basis_norm2_[4] = {};  // ‖basis_[p]‖², with the basis
  Eigen::MatrixXd d_centres_[4];
  Eigen::MatrixXd mass_hat_;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> coriolis_hat_;
  Eigen::VectorXd gravity_hat_, friction_hat_;
  Eigen::VectorXd elements_[4];  // Ŵ_pᵀ h_p of the raw weights (M̂'s before the projection)
  Eigen::VectorXi mass_row_, mass_col_;  // (k, l) of each M̂ column (k ≤ l when symmetric)
  bool coulomb_ = false;                 // the Coulomb feature is on (weight set kCoulomb)
  Eigen::VectorXd coulomb_inverse_width_;  // 1/ε_k
  Eigen::MatrixXd coulomb_basis_;          // 1 × n: tanh(q̇_k/ε_k) of the last estimate()
  bool elements_fresh_ = false;  // elements_ are of the current weights and basis
  // Part p's basis is basis_[source].segment(node_offset, m_p) while no layer has moved.
  struct SharedBasis { int source = -1, node_offset = 0; };
  SharedBasis shared_basis_[4];
  bool layers_moved_ = false;  // centre/width adaptation ran since the last reset
};

/// Option: f̂_i = Ŵ[:, i]ᵀ h(z_i), z_i = [e_i, ė_i, q_d,i, q̇_d,i, q̈_d,i]; one layer layout
/// shared by the joints. Weight set 0 "global" (m × n); Ŵ̇[:, i] = Φ (h(z_i) s_i − k ‖s‖ Ŵ[:, i]).
class RbfGlobal final : public Estimator {
 public:
  static constexpr int kInputs = 5;
  RbfGlobal(int dof, const RbfGlobalConfig& config, const ArmScales& arm = {});

  std::string_view type() const override { return "rbf_global"; }
  void estimate(const FrameSignals& signals, Eigen::VectorXd& f_hat) override;
  void seed_gravity(const Eigen::VectorXd& gravity, const Eigen::MatrixXd&) override { seed_columns(0, basis_, gravity); }
  void adapt(const FrameSignals& signals, double dt) override;
  const GaussianLayer& layer() const { return layer_; }

  void declare_parameters(common::ParameterRegistry& registry) override;

 private:
  RbfGlobalConfig config_;  // the live leakage
  GaussianLayer layer_;
  Eigen::VectorXd input_, node_basis_;
  Eigen::MatrixXd basis_;  // m × n, column i = h(z_i)
};

/// AF-A: f̂_i = θ[:, i]ᵀ ξ(x_i), x_i = [q_i, q̇_i], ξ the normalised product of Gaussian
/// memberships (centre-average defuzzification) on the full levels × levels grid.
/// Weight set 0 "fuzzy" (rules × n); θ̇[:, i] = Γ_f (ξ(x_i) s_i − σ θ[:, i]).
class AdaptiveFuzzy final : public Estimator {
 public:
  AdaptiveFuzzy(int dof, const FuzzyConfig& config, const ArmScales& arm = {});

  std::string_view type() const override { return "adaptive_fuzzy"; }
  void estimate(const FrameSignals& signals, Eigen::VectorXd& f_hat) override;
  void seed_gravity(const Eigen::VectorXd& gravity, const Eigen::MatrixXd&) override { seed_columns(0, basis_, gravity); }
  void adapt(const FrameSignals& signals, double dt) override;
  /// ξ of the last estimate(), rules × n (each column sums to 1).
  const Eigen::MatrixXd& basis() const { return basis_; }
  int rules() const { return rule_layer_.nodes(); }

  void declare_parameters(common::ParameterRegistry& registry) override;

 private:
  FuzzyConfig config_;  // the live leakage
  GaussianLayer rule_layer_;  // product of 1-D Gaussians = one 2-D Gaussian per rule
  Eigen::VectorXd input_, rule_strength_;
  Eigen::MatrixXd basis_;
};

/// WN: f̂_i = Ŵ[:, i]ᵀ ψ(x_i; t_i, d_i), x_i = [q_i, q̇_i], product Mexican hats; each joint has
/// its own translations and dilations, adapted by the gradient laws with d ≥ d_min.
/// Weight set 0 "wavelet" (m × n); Ŵ̇[:, i] = Γ_w (ψ s_i − k ‖s‖ Ŵ[:, i]).
class WaveletNetwork final : public Estimator {
 public:
  WaveletNetwork(int dof, const WaveletConfig& config, const ArmScales& arm = {});

  std::string_view type() const override { return "wavelet"; }
  void estimate(const FrameSignals& signals, Eigen::VectorXd& f_hat) override;
  void seed_gravity(const Eigen::VectorXd& gravity, const Eigen::MatrixXd&) override { seed_columns(0, basis_, gravity); }
  void adapt(const FrameSignals& signals, double dt) override;
  void reset() override;
  const WaveletLayer& layer(int joint) const { return layers_[joint]; }
  WaveletLayer& layer(int joint) { return layers_[joint]; }

  void declare_parameters(common::ParameterRegistry& registry) override;

 private:
  WaveletConfig config_;
  std::vector<WaveletLayer> layers_, initial_layers_;
  Eigen::VectorXd box_low_, box_high_;
  Eigen::VectorXd input_, node_basis_, node_gain_;
  Eigen::MatrixXd basis_;  // m × n
  Eigen::MatrixXd inputs_; // 2 × n, x_i of the last estimate
  Eigen::MatrixXd d_translations_, d_dilations_;
};

/// PD + robust: f̂ = 0 (the floor of the comparison).
class NoEstimate final : public Estimator {
 public:
  explicit NoEstimate(int dof) : Estimator(dof) {}
  std::string_view type() const override { return "pd_robust"; }
  void estimate(const FrameSignals& signals, Eigen::VectorXd& f_hat) override;
  void adapt(const FrameSignals&, double) override {}
};

/// Computed torque: f̂ = M q̈_r + C q̇_r + G + F from the true model (the ideal).
/// Shares the (immutable) `model` with its own ArmData, without payload; copies `friction`.
/// Throws std::invalid_argument if `model` is null.
class ExactModel final : public Estimator {
 public:
  ExactModel(std::shared_ptr<const plant::ArmModel> model, const plant::FrictionModel& friction);
  std::string_view type() const override { return "computed_torque"; }
  void estimate(const FrameSignals& signals, Eigen::VectorXd& f_hat) override;
  void adapt(const FrameSignals&, double) override {}
  ModelNorms model_norms() const override;
  bool estimate_holds_model_gravity() const override { return true; }
  const plant::ArmModel& model() const { return *model_; }

 private:
  std::shared_ptr<const plant::ArmModel> model_;
  plant::ArmData data_;
  plant::FrictionModel friction_;
  Eigen::MatrixXd mass_, coriolis_;
  Eigen::VectorXd gravity_, friction_torque_;
};

}  // namespace adaptarm::controller
