#pragma once
/// @file
/// Basis layers of the approximators: Gaussian RBF units (paper eq 1) and product Mexican-hat
/// wavelets, with the output gradients used by the centre/width adaptation laws.
///
/// Width convention (paper eq 1): h_j(x) = exp(−‖x − c_j‖² / (2 d_j²)), d_j the standard
/// deviation. Liu's code uses exp(−‖x − c‖²/b²): b = √2·d, so Liu's b = 10 is d ≈ 7.07.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace adaptarm::controller {

/// Where the nodes of a layer sit, as configured (plain aggregate, mapped from YAML).
struct CentreLayout {
  enum class Kind {
    Diagonal,  ///< node j at (levels_j, …, levels_j): the same row of levels for every input
    Grid,      ///< full tensor grid of `levels` over all inputs: levels.size()^inputs nodes
    List,      ///< explicit `centres`, one vector of size `inputs` per node
    /// `levels` on each input axis separately: inputs × levels nodes, node (a, l) responds to
    /// input a alone, h = exp(−(x_a − levels_l)²/(2d²)). Covers the whole box at a cost linear
    /// in the inputs; a diagonal layout covers only the line x_1 = … = x_D, where in 14-D its
    /// units underflow as soon as the joints move apart.
    PerInput,
  };
  Kind kind = Kind::Diagonal;
  std::vector<double> levels = {-1.0, -0.5, 0.0, 0.5, 1.0};
  std::vector<std::vector<double>> centres;  ///< only for Kind::List
  /// d_j > 0: one value (all nodes) or one per node.
  std::vector<double> widths = {1.0};
};

/// Largest layer a layout may build (a grid over many inputs explodes); a bigger one is refused.
inline constexpr int kMaxNodes = 4096;

/// Centres (inputs × nodes) from a layout. Throws std::invalid_argument naming `field`
/// (e.g. "rbf_structured.mass") and the bad value when the layout is empty, non-finite, has
/// rows of the wrong size, or more than kMaxNodes nodes.
Eigen::MatrixXd build_centres(const CentreLayout& layout, int inputs, const std::string& field);
/// Widths (nodes) from a layout: broadcast of one value or one per node, each finite and > 0.
Eigen::VectorXd build_widths(const CentreLayout& layout, int nodes, const std::string& field);
/// The input axis each node responds to (PerInput), −1 for the full distance (every other kind).
Eigen::VectorXi build_axes(const CentreLayout& layout, int inputs, int nodes);

/// m Gaussian units over an input of dimension D.
class GaussianLayer {
 public:
  GaussianLayer() = default;
  /// centres: D × m, widths: m, all finite, widths > 0; axes: m entries in [−1, D), node j
  /// measures its distance on input axes_j alone (−1 or empty: on all inputs).
  /// Throws std::invalid_argument.
  GaussianLayer(Eigen::MatrixXd centres, Eigen::VectorXd widths, Eigen::VectorXi axes = {});

  int inputs() const { return static_cast<int>(centres_.rows()); }
  int nodes() const { return static_cast<int>(centres_.cols()); }
  const Eigen::MatrixXd& centres() const { return centres_; }
  const Eigen::VectorXd& widths() const { return widths_; }
  const Eigen::VectorXi& axes() const { return axes_; }
  /// Replace the state (same shapes, finite, widths > 0); throws std::invalid_argument otherwise.
  void set_centres(const Eigen::MatrixXd& centres);
  void set_widths(const Eigen::VectorXd& widths);

  /// Where this layer's nodes sit inside `other`'s, when `other`'s inputs from `input_offset`
  /// on are this layer's inputs: the node offset o such that h(x) = h_other(x_other).segment(o, m)
  /// exactly (same centres, widths and distance), or −1.
  int slice_of(const GaussianLayer& other, int input_offset) const;

  /// h (size m) at x (size D). No allocation when h already has size m.
  void evaluate(const Eigen::VectorXd& x, Eigen::VectorXd& h) const;
  /// Whether evaluate() uses the per-input recurrence (every node in a run of ≥ 3 equally
  /// spaced levels on one axis with one width: the per-input layouts).
  bool evaluates_by_runs() const { return !runs_.empty(); }
  /// evaluate() by runs in two halves, so that several layers' exponentials go through one pass:
  /// the exponent_count() exponents at x (two per run; 0 unless evaluates_by_runs()), then h
  /// from their exponentials (`exponentials` may alias h's storage, as evaluate() uses it).
  int exponent_count() const { return 2 * static_cast<int>(runs_.size()); }
  void run_exponents(const Eigen::VectorXd& x, double* exponents) const;
  void evaluate_runs(const Eigen::VectorXd& x, const double* exponentials, Eigen::VectorXd& h) const;

  /// Gradient of y = aᵀh(x) with respect to the centres and widths, given h = h(x):
  /// ∂y/∂c_j = a_j h_j (x − c_j)/d_j²  (D × m),   ∂y/∂d_j = a_j h_j ‖x − c_j‖²/d_j³  (m).
  void output_gradient(const Eigen::VectorXd& x, const Eigen::VectorXd& h,
                       const Eigen::VectorXd& a, Eigen::MatrixXd& d_centres,
                       Eigen::VectorXd& d_widths) const;

  /// One explicit-Euler step of the gradient laws ċ = Φ_c ∂y/∂c, ḋ = Φ_d ∂y/∂d, then projection:
  /// d_j ≥ width_min, centres clamped to [box_low, box_high] per input row.
  /// The gradients are the caller's workspaces from output_gradient().
  void apply_gradient(const Eigen::MatrixXd& d_centres, const Eigen::VectorXd& d_widths,
                      double centre_rate, double width_rate, double dt, double width_min,
                      const Eigen::VectorXd& box_low, const Eigen::VectorXd& box_high);

 private:
  double distance2(const Eigen::VectorXd& x, int j) const;

  Eigen::MatrixXd centres_;  // D × m
  Eigen::VectorXd widths_;   // m
  Eigen::VectorXd exponent_scale_;  // m, −1/(2 d_j²)
  Eigen::VectorXi axes_;     // m, −1 = full distance
  // Runs of per-input nodes on one axis, levels c_0 + lΔ, one width d: along a run
  // h_l = h_{l−1}·e^{uδ}·e^{−(2l−1)δ²/2} with u = (x_a − c_0)/d, δ = Δ/d — two exponentials per
  // run instead of one per node. Empty unless every node is in a run (then evaluate() uses them).
  struct Run {
    int first = 0, count = 0, axis = 0;
    double origin = 0, inverse_width = 0, spacing = 0;  // c_0, 1/d, δ
  };
  std::vector<Run> runs_;
  std::vector<double> run_factors_;  // per node: e^{−(2l−1)δ²/2} (l ≥ 1; 1 at l = 0)
  void find_runs();
};

/// Mexican hat φ(z) = (1 − z²) e^{−z²/2} and its derivative φ'(z) = (z³ − 3z) e^{−z²/2}.
double mexican_hat(double z);
double mexican_hat_derivative(double z);

/// m product wavelets ψ_j(x) = Π_k φ((x_k − t_jk)/d_jk) over an input of dimension D;
/// translations t and dilations d are D × m.
class WaveletLayer {
 public:
  WaveletLayer() = default;
  /// Same shapes, finite, dilations > 0. Throws std::invalid_argument.
  WaveletLayer(Eigen::MatrixXd translations, Eigen::MatrixXd dilations);

  int inputs() const { return static_cast<int>(translations_.rows()); }
  int nodes() const { return static_cast<int>(translations_.cols()); }
  const Eigen::MatrixXd& translations() const { return translations_; }
  const Eigen::MatrixXd& dilations() const { return dilations_; }
  void set_translations(const Eigen::MatrixXd& translations);
  void set_dilations(const Eigen::MatrixXd& dilations);

  /// ψ (size m) at x (size D).
  void evaluate(const Eigen::VectorXd& x, Eigen::VectorXd& psi) const;

  /// Gradient of y = aᵀψ(x): ∂y/∂t_jk = −a_j φ'(z_jk)/d_jk Π_{l≠k} φ(z_jl),
  /// ∂y/∂d_jk = −a_j φ'(z_jk) z_jk/d_jk Π_{l≠k} φ(z_jl), z_jk = (x_k − t_jk)/d_jk (both D × m).
  void output_gradient(const Eigen::VectorXd& x, const Eigen::VectorXd& a,
                       Eigen::MatrixXd& d_translations, Eigen::MatrixXd& d_dilations) const;

  /// Euler step t += dt Φ_t ∂y/∂t, d += dt Φ_d ∂y/∂d, then d ≥ dilation_min and translations
  /// clamped to [box_low, box_high] per input row.
  void apply_gradient(const Eigen::MatrixXd& d_translations, const Eigen::MatrixXd& d_dilations,
                      double translation_rate, double dilation_rate, double dt,
                      double dilation_min, const Eigen::VectorXd& box_low,
                      const Eigen::VectorXd& box_high);

 private:
  Eigen::MatrixXd translations_;  // D × m
  Eigen::MatrixXd dilations_;     // D × m
};

}  // namespace adaptarm::controller
