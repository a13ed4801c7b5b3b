#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>

#include "adaptarm/controller/estimators.hpp"
#include "adaptarm/detail/validation.hpp"
#include "small_dense.hpp"
#include "weight_kernels.hpp"

namespace adaptarm::controller {

namespace {
constexpr const char* kPartNames[4] = {"mass", "coriolis", "gravity", "friction"};

// η/‖Â‖_F, how far inside the band the single-edge projection puts the clamped eigenvalue: the
// margin its band test needs, above that test's rounding (≈ nε‖Â‖) and the Rayleigh quotient's
// error ‖r‖²/gap (≤ ε‖Â‖²/gap at the accepted residual: below η for every gap over 2.2e-4‖Â‖;
// one solve typically leaves 1e-10‖Â‖, enough for any gap over 1e-8‖Â‖). A clamped eigenvalue
// closer than that to the next fails the test and is solved exactly.
constexpr double kEdgeMargin = 1e-12;

// tan of the Jacobi rotation that zeroes a_pq of the symmetric [[a_pp, a_pq], [a_pq, a_qq]]
// (the smaller of the two angles; a_pq ≠ 0).
double rotation_tangent(double app, double aqq, double apq) {
  const double theta = (aqq - app) / (2 * apq);
  return (theta >= 0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1));
}

// Cyclic Jacobi eigen-decomposition of the symmetric `a`, accumulating the rotations into `v`
// (identity for a cold start): on return a is diagonal (the eigenvalues) and
// v_in a_in v_inᵀ = v diag(a) vᵀ. Allocation-free (Eigen's solver allocates inside compute());
// n ≤ 16 and it only runs when M̂ straddles an edge of the band.
void jacobi_eigen(Eigen::MatrixXd& a, Eigen::MatrixXd& v) {
  const Eigen::Index n = a.rows();
  for (int sweep = 0; sweep < 64; ++sweep) {
    double off = 0;
    for (Eigen::Index p = 0; p < n; ++p)
      for (Eigen::Index q = p + 1; q < n; ++q) off += a(p, q) * a(p, q);
    if (off <= 1e-30 * (1 + a.diagonal().squaredNorm())) return;
    for (Eigen::Index p = 0; p < n; ++p)
      for (Eigen::Index q = p + 1; q < n; ++q) {
        // An element below the rounding of both diagonal entries cannot change them: drop it
        // (Numerical Recipes' test) instead of spending a rotation on it.
        const double small = 100 * std::abs(a(p, q));
        if (std::abs(a(p, p)) + small == std::abs(a(p, p)) && std::abs(a(q, q)) + small == std::abs(a(q, q))) {
          a(p, q) = a(q, p) = 0;
          continue;
        }
        const double t = rotation_tangent(a(p, p), a(q, q), a(p, q));
        const double c = 1 / std::sqrt(t * t + 1), s = t * c;
        for (Eigen::Index k = 0; k < n; ++k) {  // a ← a J
          const double akp = a(k, p), akq = a(k, q);
          a(k, p) = c * akp - s * akq;
          a(k, q) = s * akp + c * akq;
        }
        for (Eigen::Index k = 0; k < n; ++k) {  // a ← Jᵀ a
          const double apk = a(p, k), aqk = a(q, k);
          a(p, k) = c * apk - s * aqk;
          a(q, k) = s * apk + c * aqk;
        }
        for (Eigen::Index k = 0; k < n; ++k) {  // v ← v J
          const double vkp = v(k, p), vkq = v(k, q);
          v(k, p) = c * vkp - s * vkq;
          v(k, q) = s * vkp + c * vkq;
        }
      }
  }
}

// Modified Gram-Schmidt on the columns of v: the accumulated rotations of many warm-started
// solves drift from orthogonality by ~ε per solve; this keeps v orthonormal to rounding.
void orthonormalise(Eigen::MatrixXd& v) {
  for (Eigen::Index j = 0; j < v.cols(); ++j) {
    for (Eigen::Index i = 0; i < j; ++i) v.col(j) -= v.col(i).dot(v.col(j)) * v.col(i);
    v.col(j).normalize();
  }
}
}  // namespace

RbfStructured::RbfStructured(int dof, const RbfStructuredConfig& config, const ArmScales& arm)
    : Estimator(dof), config_(config) {
  const int n = dof;
  const CentreLayout* layouts[4] = {&config.mass, &config.coriolis, &config.gravity, &config.friction};
  const int inputs[4] = {n, 2 * n, n, n};
  const int mass_outputs = config.symmetric_mass ? mass_columns(n) : n * n;
  const int outputs[4] = {mass_outputs, n * n, n, n};
  const double gains[4] = {config.gain_mass, config.gain_coriolis, config.gain_gravity, config.gain_friction};
  visit_rbf_structured_parameters(valid_parameters(config, "rbf_structured"));
  if (!(config.mass_bound_margin >= 1 && std::isfinite(config.mass_bound_margin)))
    detail::fail("rbf_structured.mass_bound_margin", config.mass_bound_margin, "must be finite and >= 1");
  if (arm.known() && arm.dof() != n) detail::fail("arm.dof", arm.dof(), "must equal dof " + std::to_string(n));
  for (int p = 0; p < 4; ++p) {
    const std::string field = std::string("rbf_structured.") + kPartNames[p];
    Eigen::MatrixXd centres = build_centres(*layouts[p], inputs[p], field);
    const int m = static_cast<int>(centres.cols());
    Eigen::VectorXd widths = build_widths(*layouts[p], m, field);
    Eigen::VectorXi axes = build_axes(*layouts[p], inputs[p], m);
    box_low_[p] = centres.rowwise().minCoeff().array() - config.centre_margin;
    box_high_[p] = centres.rowwise().maxCoeff().array() + config.centre_margin;
    layers_[p] = GaussianLayer(std::move(centres), std::move(widths), std::move(axes));
    initial_layers_[p] = layers_[p];
    add_weight_set(kPartNames[p], m, outputs[p], config.initial_weight, gains[p]);
    input_[p] = Eigen::VectorXd::Zero(inputs[p]);
    basis_[p] = Eigen::VectorXd::Zero(m);
    output_grad_[p] = Eigen::VectorXd::Zero(outputs[p]);
    elements_[p] = Eigen::VectorXd::Zero(outputs[p]);
    node_gain_[p] = Eigen::VectorXd::Zero(m);
    d_widths_[p] = Eigen::VectorXd::Zero(m);
    d_centres_[p] = Eigen::MatrixXd::Zero(inputs[p], m);
  }

  mass_row_.resize(mass_outputs);
  mass_col_.resize(mass_outputs);
  for (int k = 0; k < n; ++k)
    for (int l = config.symmetric_mass ? k : 0; l < n; ++l) {
      const int c = config.symmetric_mass ? mass_column(n, k, l) : k * n + l;
      mass_row_[c] = k;
      mass_col_[c] = l;
    }
  // The Coulomb feature: one weight per joint on tanh(q̇_k/ε_k), the joint's own velocity.
  const bool known = arm.known();
  coulomb_ = config.coulomb_width > 0;
  if (coulomb_) {
    add_weight_set("coulomb", 1, n, config.initial_weight, config.gain_coulomb);
    const Eigen::VectorXd range = known ? arm.velocity_range : Eigen::VectorXd::Ones(n);
    coulomb_inverse_width_ = (config.coulomb_width * range).cwiseInverse();
    coulomb_basis_ = Eigen::MatrixXd::Zero(1, n);
    if (known && arm.coulomb.size() == n && config.coulomb_seed > 0) {
      WeightSet& coulomb = weight_sets_[kCoulomb];
      coulomb.initial.row(0) += config.coulomb_seed * arm.coulomb.transpose();
      coulomb.weights = coulomb.initial;
      refresh_norms(coulomb);
    }
  }

  // What the arm tells: input ranges, per-row adaptation gains, weight balls, the M̂ band.
  const bool normalise = known && config.normalise_inputs;
  position_centre_ = normalise ? arm.position_centre : Eigen::VectorXd::Zero(n);
  position_scale_ = normalise ? Eigen::VectorXd(arm.position_range.cwiseInverse()) : Eigen::VectorXd::Ones(n);
  velocity_scale_ = normalise ? Eigen::VectorXd(arm.velocity_range.cwiseInverse()) : Eigen::VectorXd::Ones(n);
  if (known && config.scale_by_inertia) {
    // M̂_kl = M̂_lk drives rows k and l: the lighter joint's μ, so neither row adapts faster
    // than its own inertia carries (the paper's layout: row k's).
    WeightSet& mass = weight_sets_[kMass];
    for (int c = 0; c < mass_outputs; ++c) {
      const double mu = config.symmetric_mass
                            ? std::min(arm.effective_inertia[mass_row_[c]], arm.effective_inertia[mass_col_[c]])
                            : arm.effective_inertia[mass_row_[c]];
      detail::require_positive("mass.column_gain[" + std::to_string(c) + "]", mu);
      mass.column_gain[c] = mu;
      mass.column_gain_inverse[c] = 1 / mu;
    }
    set_row_gains(kCoriolis, arm.effective_inertia, n);
    set_row_gains(kGravity, arm.effective_inertia, 1);
    set_row_gains(kFriction, arm.effective_inertia, 1);
    if (coulomb_) {  // coulomb_reference_acceleration: a light joint's Coulomb weight learns faster
      Eigen::VectorXd mu = arm.effective_inertia;
      const double a_c = config.coulomb_reference_acceleration;
      if (a_c > 0 && arm.coulomb.size() == mu.size()) {
        constexpr double kMaxCoulombRateFactor = 4;  // ζ of the learning loop ≥ 1.1 at gain 500
        for (Eigen::Index k = 0; k < mu.size(); ++k)
          mu[k] = std::min(kMaxCoulombRateFactor * mu[k], std::max(mu[k], arm.coulomb[k] / a_c));
      }
      set_row_gains(kCoulomb, mu, 1);
    }
  }
  if (known && config.weight_bound_margin > 0) {
    const double margin = config.weight_bound_margin;
    // Column ball radius: margin × (the element's bound + a tenth of its row's largest), so an
    // element that is zero on the nominal arm can still take what a payload adds.
    for (int k = 0; k < n; ++k) {
      const double mass_row = arm.mass_element_max.row(k).maxCoeff();
      const double coriolis_row = arm.coriolis_element_max.row(k).maxCoeff();
      const double vector_row = std::max(arm.gravity_max[k], arm.friction_max[k]) + arm.effective_inertia[k];
      for (int l = 0; l < n; ++l) {
        // M̂_kl = M̂_lk (symmetric): the larger of the two rows' radii.
        const int c = config.symmetric_mass ? mass_column(n, k, l) : k * n + l;
        double& mass_bound = weight_sets_[kMass].column_bound[c];
        const double radius = margin * (arm.mass_element_max(k, l) + 0.1 * mass_row);
        mass_bound = std::isfinite(mass_bound) ? std::max(mass_bound, radius) : radius;
        weight_sets_[kCoriolis].column_bound[k * n + l] =
            margin * (arm.coriolis_element_max(k, l) + 0.1 * coriolis_row + 0.1 * mass_row);
      }
      weight_sets_[kGravity].column_bound[k] = margin * (arm.gravity_max[k] + 0.1 * vector_row);
      weight_sets_[kFriction].column_bound[k] = margin * (arm.friction_max[k] + 0.1 * vector_row);
      if (coulomb_) weight_sets_[kCoulomb].column_bound[k] = margin * (arm.friction_max[k] + 0.1 * vector_row);
    }
  }
  project_mass_ = known && config.project_mass;
  inverse_sqrt_inertia_ = known ? Eigen::VectorXd(arm.lightest_inertia.cwiseSqrt().cwiseInverse()) : Eigen::VectorXd::Ones(n);
  sqrt_inertia_ = inverse_sqrt_inertia_.cwiseInverse();
  if (project_mass_) {
    mass_low_ = arm.normalised_mass_min / config.mass_bound_margin;
    mass_high_ = arm.normalised_mass_max * config.mass_bound_margin;
  }
  mass_work_ = Eigen::MatrixXd::Zero(n, n);
  exponentials_ = Eigen::VectorXd::Zero(layers_[0].nodes() + layers_[1].nodes() + layers_[2].nodes() + layers_[3].nodes());
  mass_work_high_ = Eigen::MatrixXd::Zero(n, n);
  mass_scaled_ = Eigen::MatrixXd::Zero(n, n);
  mass_projected_ = Eigen::MatrixXd::Zero(n, n);
  eigenvalues_ = Eigen::VectorXd::Zero(n);
  eigenvectors_ = Eigen::MatrixXd::Identity(n, n);
  edge_vector_ = Eigen::VectorXd::Zero(n);
  edge_work_ = Eigen::VectorXd::Zero(n);
  correction_step_ = Eigen::VectorXd::Zero(mass_outputs);
  mass_hat_ = Eigen::MatrixXd::Zero(n, n);
  coriolis_hat_.setZero(n, n);
  gravity_hat_ = Eigen::VectorXd::Zero(n);
  friction_hat_ = Eigen::VectorXd::Zero(n);
  product_work_ = Eigen::VectorXd::Zero(n);

  // Layers with the same nodes on the same inputs (by default Ĝ's and M̂'s, both on q̄; F̂'s
  // and the q̄̇ half of Ĉ's) share one evaluation: half the exponentials, bit-identical.
  struct Candidate { int part, source, input_offset; };
  for (const Candidate c : {Candidate{kGravity, kCoriolis, 0}, Candidate{kMass, kGravity, 0},
                            Candidate{kMass, kCoriolis, 0}, Candidate{kFriction, kCoriolis, n}}) {
    if (shared_basis_[c.part].source >= 0) continue;
    if (c.part == kFriction && config_.friction_at_reference) continue;  // F̂ on q̇_r, Ĉ on q̇: other inputs
    const int offset = layers_[c.part].slice_of(layers_[c.source], c.input_offset);
    if (offset >= 0) shared_basis_[c.part] = {c.source, offset};
  }
}

bool RbfStructured::positive_definite_shifted(const Eigen::MatrixXd& a, double sign, double shift) {
  return small_dense::positive_definite_shifted(a, sign, shift, mass_work_);
}

bool RbfStructured::inside_band(const Eigen::MatrixXd& a) {
  return small_dense::inside_band(a, mass_low_, mass_high_, mass_work_, mass_work_high_);
}

// M̂ that sits on the band's edge (the adaptation pushes one direction out, the projection puts
// it back, step after step: 70 % of the 7-DOF run's steps) has one eigenvalue out of the band,
// along nearly the direction clamped at the last step. Rayleigh quotient iteration from that
// vector converges cubically: one n³/6 LDLᵀ solve from the last step's vector brings the residual
// r = Âv − ρv under √ε‖Â‖, where ρ is λ to ‖r‖²/gap (Kato–Temple), i.e. to rounding. Then
// Â + (t − ρ) v vᵀ, t = α + η below the band (β − η above), is the projection onto the
// half-space vᵀXv ≥ t, which holds the true M (docs/control-law.md, 3.); it is kept when two
// LDLᵀ tests show it inside the band, its clamped eigenvalue included (η: the margin that
// test needs). Returns false (nothing changed but edge_vector_) when any of that fails: the
// caller solves. Not at n ≤ 2, where the exact solve is a single rotation.
bool RbfStructured::project_single_edge() {
  if (!edge_known_ || dof() < 3) return false;
  const int n = dof();
  Eigen::VectorXd& v = edge_vector_;
  Eigen::VectorXd& w = edge_work_;
  const double norm = mass_scaled_.norm();
  const double tolerance = std::sqrt(std::numeric_limits<double>::epsilon()) * norm;
  double rho = 0;
  for (int iteration = 0;; ++iteration) {
    // w = Âv column by column (contiguous; Eigen's coefficient-based product reads rows). The
    // loops here read and write through __restrict pointers: distinct arrays, so the compiler
    // keeps them in registers instead of storing and reloading after every write.
    {
      double* __restrict product = w.data();
      const double* __restrict vector = v.data();
      for (int r = 0; r < n; ++r) product[r] = 0;
      for (int c = 0; c < n; ++c) {
        const double* __restrict column = &mass_scaled_(0, c);
        for (int r = 0; r < n; ++r) product[r] += column[r] * vector[c];
      }
    }
    rho = v.dot(w);
    w -= rho * v;
    if (w.norm() <= tolerance) break;
    if (iteration == 3) return false;
    // Â − ρI may be exactly singular in floating point (a zero pivot, an infinite solution):
    // then the shift moves by the tolerance, still far closer to λ than to any other eigenvalue.
    double solution_norm = 0;
    for (const double shift : {rho, rho + 32 * std::numeric_limits<double>::epsilon() * norm}) {
      small_dense::solve_symmetric_shifted(mass_scaled_, shift, v, mass_work_, w);
      solution_norm = w.norm();
      if (solution_norm > 0 && std::isfinite(solution_norm)) break;
    }
    if (!(solution_norm > 0 && std::isfinite(solution_norm))) return false;
    v = w / solution_norm;
  }
  if (rho >= mass_low_ && rho <= mass_high_) return false;  // v's eigenvalue is inside: another one is out
  const double target = rho < mass_low_ ? mass_low_ + kEdgeMargin * norm : mass_high_ - kEdgeMargin * norm;
  const double delta = target - rho;
  const double* __restrict vector = v.data();
  for (int c = 0; c < n; ++c) {
    double* __restrict projected = &mass_projected_(0, c);
    const double* __restrict scaled = &mass_scaled_(0, c);
    for (int r = 0; r < n; ++r) projected[r] = scaled[r] + delta * (vector[r] * vector[c]);
  }
  if (!inside_band(mass_projected_)) return false;
  const double* __restrict root = sqrt_inertia_.data();
  for (int c = 0; c < n; ++c) {
    double* __restrict projected = &mass_projected_(0, c);
    for (int r = 0; r < n; ++r) projected[r] *= root[r] * root[c];  // D^{1/2} · D^{1/2}
  }
  return true;
}

void RbfStructured::project_mass_estimate() {
  const int n = dof();
  // Â = D^{-1/2} sym(M̂) D^{-1/2}. Four LDLᵀ tests (each ≈ n³/6 multiply-adds) settle the common
  // cases without an eigen-solve: inside the band when Â − αI and βI − Â are positive definite;
  // wholly below (αI − Â ≻ 0: every eigenvalue < α) or wholly above (Â − βI ≻ 0) the projection
  // is exactly αI or βI. One eigenvalue out along the last clamped direction: project_single_edge().
  // Only the rest needs all the eigenvectors.
  {
    const double* __restrict mass = mass_hat_.data();
    const double* __restrict inverse_root = inverse_sqrt_inertia_.data();
    for (int c = 0; c < n; ++c) {
      double* __restrict scaled = &mass_scaled_(0, c);
      for (int r = 0; r < n; ++r)
        scaled[r] = 0.5 * (mass[r + c * n] + mass[c + r * n]) * inverse_root[r] * inverse_root[c];
    }
  }
  if (n == 2) {
    project_two_by_two();
    correct_mass_weights();
    return;
  }
  // M̂ on the band's edge stays there for many steps: then the last step's case comes first.
  const bool edge_tried = single_edge_last_;
  single_edge_last_ = edge_tried && project_single_edge();
  if (single_edge_last_) {
    ++projection_counts_.single_edge;
    correct_mass_weights();
    return;
  }
  // Gershgorin discs first (O(n²)): every eigenvalue lies in [a_ii − r_i, a_ii + r_i].
  double disc_low = INFINITY, disc_high = -INFINITY;
  for (int i = 0; i < n; ++i) {
    const double radius = mass_scaled_.col(i).cwiseAbs().sum() - std::abs(mass_scaled_(i, i));
    disc_low = std::min(disc_low, mass_scaled_(i, i) - radius);
    disc_high = std::max(disc_high, mass_scaled_(i, i) + radius);
  }
  const bool inside = (disc_low > mass_low_ && disc_high < mass_high_) ||
                      (disc_high > mass_low_ && disc_low < mass_high_ && inside_band(mass_scaled_));
  if (inside) {
    mass_projected_ = 0.5 * (mass_hat_ + mass_hat_.transpose());  // P(M̂) = sym(M̂)
    ++projection_counts_.inside;
  } else if (disc_high < mass_low_ || positive_definite_shifted(mass_scaled_, -1, -mass_low_)) {
    mass_projected_ = (mass_low_ * sqrt_inertia_.array().square()).matrix().asDiagonal();
    ++projection_counts_.uniform;
  } else if (disc_low > mass_high_ || positive_definite_shifted(mass_scaled_, 1, mass_high_)) {
    mass_projected_ = (mass_high_ * sqrt_inertia_.array().square()).matrix().asDiagonal();
    ++projection_counts_.uniform;
  } else if (!edge_tried && project_single_edge()) {
    ++projection_counts_.single_edge;
    single_edge_last_ = true;
  } else {  // nearest matrix of the band (Frobenius, in the scaled coordinates)
    ++projection_counts_.eigen_solve;
    // Warm start from the last eigenvectors: M̂ moves little per step, so Vᵀ Â V is nearly
    // diagonal and the sweeps converge in one or two instead of a cold start's six to eight.
    orthonormalise(eigenvectors_);
    mass_work_.noalias() = mass_scaled_ * eigenvectors_;
    mass_scaled_.noalias() = eigenvectors_.transpose() * mass_work_;
    jacobi_eigen(mass_scaled_, eigenvectors_);
    eigenvalues_ = mass_scaled_.diagonal().cwiseMax(mass_low_).cwiseMin(mass_high_);
    int clamped = 0;
    for (int i = 0; i < n; ++i)
      if (eigenvalues_[i] != mass_scaled_(i, i)) {
        ++clamped;
        edge_vector_ = eigenvectors_.col(i);
      }
    edge_known_ = clamped == 1;
    // V Λ Vᵀ in two plain products (a nested product expression would allocate a temporary).
    mass_projected_.noalias() = eigenvectors_ * eigenvalues_.asDiagonal();
    mass_work_.noalias() = mass_projected_ * eigenvectors_.transpose();
    mass_projected_.noalias() = sqrt_inertia_.asDiagonal() * mass_work_ * sqrt_inertia_.asDiagonal();
  }
  correct_mass_weights();
}

// Two joints: the eigen-decomposition of Â = [[a, b], [b, c]] in closed form (one Jacobi
// rotation, the solve's own formulas), cheaper than the LDLᵀ tests that would avoid it.
void RbfStructured::project_two_by_two() {
  const double a = mass_scaled_(0, 0), b = mass_scaled_(1, 0), c = mass_scaled_(1, 1);
  const double t = b != 0 ? rotation_tangent(a, c, b) : 0;  // 0: already diagonal
  const double cs = 1 / std::sqrt(t * t + 1), sn = t * cs;
  const double first = a - t * b, second = c + t * b;  // eigenvalues along (cs, −sn) and (sn, cs)
  const double first_clamped = std::clamp(first, mass_low_, mass_high_);
  const double second_clamped = std::clamp(second, mass_low_, mass_high_);
  if (first_clamped == first && second_clamped == second) {
    mass_projected_ = 0.5 * (mass_hat_ + mass_hat_.transpose());  // P(M̂) = sym(M̂)
    ++projection_counts_.inside;
    return;
  }
  if (first_clamped == second_clamped) ++projection_counts_.uniform;
  else ++projection_counts_.eigen_solve;
  const double p00 = first_clamped * cs * cs + second_clamped * sn * sn;
  const double p11 = first_clamped * sn * sn + second_clamped * cs * cs;
  const double p10 = (second_clamped - first_clamped) * cs * sn;
  mass_projected_(0, 0) = p00 * sqrt_inertia_[0] * sqrt_inertia_[0];
  mass_projected_(1, 1) = p11 * sqrt_inertia_[1] * sqrt_inertia_[1];
  mass_projected_(1, 0) = mass_projected_(0, 1) = p10 * sqrt_inertia_[0] * sqrt_inertia_[1];
}

void RbfStructured::correct_mass_weights() {
  // Minimum-norm weight change that makes the network output the projected M̂ at this q:
  // Ŵ_M[:, c] += h_M Δ_c/‖h_M‖², so the raw estimate cannot wind up outside the band where
  // the arm is. It is part of the adaptation step: adapt() applies it in the same pass as the
  // gradient step (integrate_weights' extra step; a frozen adaptation leaves the weights alone).
  const double h2 = basis_norm2_[kMass];
  mass_correction_pending_ = h2 > 1e-12;
  if (mass_correction_pending_) {
    const int n = dof();
    const double* __restrict projected = mass_projected_.data();
    const double* __restrict mass = mass_hat_.data();
    const int* __restrict row = mass_row_.data();
    const int* __restrict col = mass_col_.data();
    double* __restrict step = correction_step_.data();
    for (int c = 0; c < static_cast<int>(mass_row_.size()); ++c) {
      const int at = row[c] + col[c] * n;
      step[c] = (projected[at] - mass[at]) / h2;
    }
  }
  mass_hat_ = mass_projected_;
}

void RbfStructured::estimate(const FrameSignals& signals, Eigen::VectorXd& f_hat) {
  const int n = dof();
  // Normalised inputs: (q − centre)/range, q̇/velocity range (identity on an unknown arm).
  input_[kGravity] = (signals.q - position_centre_).cwiseProduct(position_scale_);
  const Eigen::VectorXd& friction_velocity = config_.friction_at_reference ? signals.qd_r : signals.qd;
  input_[kFriction] = friction_velocity.cwiseProduct(velocity_scale_);
  input_[kMass] = input_[kGravity];
  input_[kCoriolis] << input_[kGravity], signals.qd.cwiseProduct(velocity_scale_);
  // The layers that evaluate by runs put their exponents side by side: one pass of exponentials
  // for all of them (the same values as one pass each).
  const auto copied = [&](int p) { return shared_basis_[p].source >= 0 && !layers_moved_; };
  int exponents = 0;
  int first_exponent[4] = {};
  for (int p = 0; p < 4; ++p) {
    if (copied(p) || !layers_[p].evaluates_by_runs()) continue;
    first_exponent[p] = exponents;
    layers_[p].run_exponents(input_[p], exponentials_.data() + exponents);
    exponents += layers_[p].exponent_count();
  }
  kernels::exp_in_place(exponentials_.data(), exponents);
  for (const int p : {kCoriolis, kGravity, kMass, kFriction}) {  // a shared basis after its source
    if (copied(p))
      basis_[p] = basis_[shared_basis_[p].source].segment(shared_basis_[p].node_offset, basis_[p].size());
    else if (layers_[p].evaluates_by_runs())
      layers_[p].evaluate_runs(input_[p], exponentials_.data() + first_exponent[p], basis_[p]);
    else
      layers_[p].evaluate(input_[p], basis_[p]);
  }
  for (int p = 0; p < 4; ++p) basis_norm2_[p] = basis_[p].squaredNorm();

  // Element (k, l) of Ĉ is column k n + l of its weight set, M̂_kl = M̂_lk column mass_column(k, l).
  compute_elements();
  if (config_.symmetric_mass)
    for (int c = 0; c < mass_columns(n); ++c)
      mass_hat_(mass_row_[c], mass_col_[c]) = mass_hat_(mass_col_[c], mass_row_[c]) = elements_[kMass][c];
  else
    for (int c = 0; c < n * n; ++c) mass_hat_(mass_row_[c], mass_col_[c]) = elements_[kMass][c];
  if (project_mass_) project_mass_estimate();
  std::copy_n(elements_[kCoriolis].data(), n * n, coriolis_hat_.data());  // (row-major: Ĉ_kl at k n + l)
  gravity_hat_ = elements_[kGravity];
  friction_hat_ = elements_[kFriction];
  if (coulomb_) {
    const Eigen::MatrixXd& w = weight_sets_[kCoulomb].weights;
    for (int k = 0; k < n; ++k) {
      coulomb_basis_(0, k) = std::tanh(friction_velocity[k] * coulomb_inverse_width_[k]);
      friction_hat_[k] += w(0, k) * coulomb_basis_(0, k);
    }
  }
  elements_fresh_ = true;

  // f̂ = ((Ĝ + F̂) + M̂ q̈_r) + Ĉ q̇_r, each product's row sum from column 0 up (the order of
  // Eigen's coefficient-based product, which this replaces: its dynamic-size set-up cost more
  // than the arithmetic), M̂ by its contiguous columns, Ĉ by its contiguous rows.
  f_hat.resize(n);
  double* __restrict mass_product = product_work_.data();
  const double* __restrict qdd_r = signals.qdd_r.data();
  for (int k = 0; k < n; ++k) mass_product[k] = 0;
  for (int l = 0; l < n; ++l) {
    const double* __restrict column = &mass_hat_(0, l);
    for (int k = 0; k < n; ++k) mass_product[k] += column[k] * qdd_r[l];
  }
  const double* __restrict coriolis = coriolis_hat_.data();
  const double* __restrict qd_r = signals.qd_r.data();
  for (int k = 0; k < n; ++k) {
    double sum = 0;
    for (int l = 0; l < n; ++l) sum += coriolis[k * n + l] * qd_r[l];
    f_hat[k] = ((gravity_hat_[k] + friction_hat_[k]) + mass_product[k]) + sum;
  }
}

void RbfStructured::adapt(const FrameSignals& signals, double dt) {
  const int n = dof();
  const Eigen::VectorXd& s = signals.s_adapt;
  // ∂(sᵀ f̂)/∂(column): s_k q̈_r,l + s_l q̈_r,k for M̂_kl = M̂_lk (s_k q̈_r,k on the diagonal),
  // s_k q̇_r,l for Ĉ_kl, s_k for Ĝ_k and F̂_k.
  {
    const double* __restrict s_k = s.data();
    const double* __restrict qdd_r = signals.qdd_r.data();
    const double* __restrict qd_r = signals.qd_r.data();
    double* __restrict mass_grad = output_grad_[kMass].data();
    double* __restrict coriolis_grad = output_grad_[kCoriolis].data();
    const bool symmetric = config_.symmetric_mass;
    for (int c = 0; c < static_cast<int>(mass_row_.size()); ++c) {
      const int k = mass_row_[c], l = mass_col_[c];
      mass_grad[c] = k == l || !symmetric ? s_k[k] * qdd_r[l] : s_k[k] * qdd_r[l] + s_k[l] * qdd_r[k];
    }
    for (int k = 0; k < n; ++k)
      for (int l = 0; l < n; ++l) coriolis_grad[k * n + l] = s_k[k] * qd_r[l];
  }
  output_grad_[kGravity] = s;
  output_grad_[kFriction] = s;

  // Normalised gradient: N = ‖∂f̂_k/∂Ŵ‖² (the same for every row k), so the step on f̂_k is
  // Φ μ_k N/(1 + γN) s_k ≤ (Φ/γ) μ_k s_k however large q̈_r gets.
  double rate_scale = 1;
  if (config_.normalisation > 0) {
    const double regressor = basis_norm2_[kMass] * signals.qdd_r.squaredNorm() +
                             basis_norm2_[kCoriolis] * signals.qd_r.squaredNorm() + basis_norm2_[kGravity] +
                             basis_norm2_[kFriction];
    rate_scale = 1 / (1 + config_.normalisation * regressor);
  }
  const double s_norm = s.norm();
  // Ŵᵀh of the weights about to be stepped (the column-norm update needs it): estimate()'s,
  // unless the estimator is driven without one in between.
  if (!elements_fresh_) {
    compute_elements();
    mass_correction_pending_ = false;  // (no estimate(), no projection)
  }
  elements_fresh_ = false;
  if (config_.adapt_centres) layers_moved_ = true;
  for (int p = 0; p < 4; ++p) {
    if (config_.adapt_centres) {  // gradient of sᵀ f̂ w.r.t. centres/widths, with the old Ŵ
      node_gain_[p].noalias() = weight_sets_[p].weights * output_grad_[p];
      layers_[p].output_gradient(input_[p], basis_[p], node_gain_[p], d_centres_[p], d_widths_[p]);
    }
    const bool correct = p == kMass && mass_correction_pending_;
    integrate_weights(p, basis_[p], basis_norm2_[p], output_grad_[p], elements_[p], config_.leakage * s_norm, dt, rate_scale,
                      correct ? correction_step_.data() : nullptr);
    if (config_.adapt_centres)
      layers_[p].apply_gradient(d_centres_[p], d_widths_[p], config_.centre_rate,
                                config_.width_rate, dt, config_.width_min, box_low_[p],
                                box_high_[p]);
  }
  mass_correction_pending_ = false;
  if (coulomb_) {  // gain_coulomb (live), without the normalisation: |tanh| ≤ 1 bounds the rate
    integrate_joint_weights(kCoulomb, coulomb_basis_, s, config_.leakage * s_norm, dt);
    // Coulomb friction dissipates, F_c ≥ 0: the projection onto ŵ_c ≥ 0 (a convex set holding the
    // ideal weight, so ‖W̃‖ does not grow). A negative weight would make the feature a relay that
    // pushes along q̇_r = q̇_d + Λe, positive feedback on e ("Friction that learns").
    WeightSet& coulomb = weight_sets_[kCoulomb];
    for (int k = 0; k < n; ++k) {
      if (coulomb.weights(0, k) < 0) {
        coulomb.weights(0, k) = 0;
        coulomb.column_norm2[k] = 0;
      }
    }
  }
}

void RbfStructured::seed_gravity(const Eigen::VectorXd& gravity, const Eigen::MatrixXd& gravity_jacobian) {
  if (!config_.gravity_seed_slope) {
    seed_columns(kGravity, basis_[kGravity], gravity);  // Ĝ's columns share one basis h_G(q̄)
    elements_fresh_ = false;
    return;
  }
  // The minimum-norm change of every column Ŵ_G[:, k] with Ĝ_k(q) = G_k(q) and ∂Ĝ_k/∂q = ∂G_k/∂q
  // at q(0): A ΔW = B with A's rows hᵀ and (∂h/∂q_a)ᵀ (shared by the columns, one basis), solved
  // as ΔW = Aᵀ (A Aᵀ + δI)⁻¹ B (δ: rank-deficient rows, e.g. an axis far from every unit).
  const int n = dof();
  const GaussianLayer& layer = layers_[kGravity];
  const Eigen::VectorXd& x = input_[kGravity];
  const Eigen::VectorXd& h = basis_[kGravity];
  const int m = layer.nodes();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n + 1, m);
  A.row(0) = h.transpose();
  for (int j = 0; j < m; ++j) {
    const double inverse_width2 = 1 / (layer.widths()[j] * layer.widths()[j]);
    for (int a = 0; a < n; ++a)
      if (layer.axes().size() == 0 || layer.axes()[j] < 0 || layer.axes()[j] == a)
        A(1 + a, j) = -h[j] * (x[a] - layer.centres()(a, j)) * inverse_width2 * position_scale_[a];
  }
  const Eigen::MatrixXd& W = weight_sets_[kGravity].weights;
  Eigen::MatrixXd B(n + 1, n);
  B.row(0) = gravity.transpose() - h.transpose() * W;
  B.bottomRows(n) = gravity_jacobian.transpose() - A.bottomRows(n) * W;
  Eigen::MatrixXd normal = A * A.transpose();
  normal.diagonal().array() += 1e-9 * normal.trace() / (n + 1);
  weight_sets_[kGravity].weights += A.transpose() * normal.ldlt().solve(B);
  // δ leaves ≈ 1e-9 of G at q(0): the value-only step makes it exact, as without the slope.
  seed_columns(kGravity, basis_[kGravity], gravity);
  elements_fresh_ = false;
}

void RbfStructured::compute_elements() {
  for (int p = 0; p < 4; ++p) {
    const Eigen::MatrixXd& w = weight_sets_[p].weights;
    kernels::column_dots(w.data(), static_cast<int>(w.rows()), static_cast<int>(w.cols()), basis_[p].data(),
                         elements_[p].data());
  }
}

void RbfStructured::reset() {
  Estimator::reset();
  mass_correction_pending_ = false;
  for (int p = 0; p < 4; ++p) layers_[p] = initial_layers_[p];
  layers_moved_ = false;
  elements_fresh_ = false;
  eigenvectors_.setIdentity();  // a reset estimator repeats a fresh one's run
  edge_known_ = false;
  single_edge_last_ = false;
  projection_counts_ = {};
}

ModelNorms RbfStructured::model_norms() const {
  // Plain sums (read every step by the telemetry; Eigen's dynamic-size reductions cost more).
  const auto norm = [](const double* x, Eigen::Index size) {
    double s0 = 0, s1 = 0, s2 = 0, s3 = 0;  // four chains of adds, not one
    Eigen::Index i = 0;
    for (; i + 4 <= size; i += 4) s0 += x[i] * x[i], s1 += x[i + 1] * x[i + 1], s2 += x[i + 2] * x[i + 2], s3 += x[i + 3] * x[i + 3];
    for (; i < size; ++i) s0 += x[i] * x[i];
    return std::sqrt((s0 + s1) + (s2 + s3));
  };
  return {norm(mass_hat_.data(), mass_hat_.size()), norm(coriolis_hat_.data(), coriolis_hat_.size()),
          norm(gravity_hat_.data(), gravity_hat_.size()), norm(friction_hat_.data(), friction_hat_.size())};
}

void RbfStructured::declare_parameters(common::ParameterRegistry& registry) {
  using C = RbfStructuredConfig;  // sets 0-3 (kMass … kFriction) and 4 (kCoulomb) adapt with these gains
  std::vector<double C::*> set_gains = {&C::gain_mass, &C::gain_coriolis, &C::gain_gravity, &C::gain_friction};
  if (coulomb_) set_gains.push_back(&C::gain_coulomb);  // without the feature, a setting kept for when it is on
  visit_rbf_structured_parameters(live_parameters(registry, config_, set_gains));
}

}  // namespace adaptarm::controller
