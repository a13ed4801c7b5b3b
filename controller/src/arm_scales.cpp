#include "adaptarm/controller/arm_scales.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <sstream>

#include "adaptarm/detail/validation.hpp"

namespace adaptarm::controller {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Radical inverse of `index` in base `base`: the Halton coordinate, in [0, 1).
double halton(int index, int base) {
  double result = 0, fraction = 1.0 / base;
  for (int i = index; i > 0; i /= base, fraction /= base) result += fraction * (i % base);
  return result;
}

int prime(int k) {  // the k-th prime (0-based), enough for any arm up to 2·16 coordinates
  static const int kPrimes[] = {2,  3,  5,  7,  11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53,
                                59, 61, 67, 71, 73, 79, 83, 89, 97, 101, 103, 107, 109, 113, 127, 131};
  return kPrimes[k % 32];
}

}  // namespace

ArmScales sample_arm(const plant::ArmModel& model, const plant::FrictionModel* friction, int samples) {
  const int n = model.dof();
  if (samples < 1) detail::fail("samples", samples, "must be >= 1");
  const plant::JointLimits& limits = model.limits();
  ArmScales a;
  a.position_centre = Eigen::VectorXd::Zero(n);
  a.position_range = Eigen::VectorXd::Ones(n);
  a.velocity_range = Eigen::VectorXd::Ones(n);
  Eigen::VectorXd low(n), high(n);
  for (int i = 0; i < n; ++i) {
    const bool bounded = std::isfinite(limits.position_min[i]) && std::isfinite(limits.position_max[i]) &&
                         limits.position_max[i] > limits.position_min[i];
    low[i] = bounded ? limits.position_min[i] : -kPi;
    high[i] = bounded ? limits.position_max[i] : kPi;
    if (bounded) {
      a.position_centre[i] = 0.5 * (low[i] + high[i]);
      a.position_range[i] = 0.5 * (high[i] - low[i]);
    }
    if (std::isfinite(limits.velocity[i]) && limits.velocity[i] > 0) a.velocity_range[i] = limits.velocity[i];
  }

  a.lightest_inertia = Eigen::VectorXd::Constant(n, INFINITY);
  a.effective_inertia = Eigen::VectorXd::Constant(n, INFINITY);
  a.mass_element_max = Eigen::MatrixXd::Zero(n, n);
  a.coriolis_element_max = Eigen::MatrixXd::Zero(n, n);
  a.gravity_max = Eigen::VectorXd::Zero(n);
  a.friction_max = Eigen::VectorXd::Zero(n);
  a.coulomb = Eigen::VectorXd::Zero(n);
  std::vector<Eigen::MatrixXd> masses;
  Eigen::VectorXd q(n), qd(n), g(n);
  Eigen::MatrixXd M(n, n), C(n, n);
  plant::ArmData data = model.make_data();  // nominal: no payload
  for (int k = 0; k < samples; ++k) {
    for (int i = 0; i < n; ++i) {
      q[i] = low[i] + (high[i] - low[i]) * halton(k + 1, prime(i));
      qd[i] = a.velocity_range[i] * (2 * halton(k + 1, prime(n + i)) - 1);
    }
    model.mass_matrix(data, q, M);
    model.coriolis_matrix(data, q, qd, C);
    model.gravity(data, q, g);
    const Eigen::MatrixXd inverse = M.ldlt().solve(Eigen::MatrixXd::Identity(n, n));
    for (int i = 0; i < n; ++i) {
      a.lightest_inertia[i] = std::min(a.lightest_inertia[i], M(i, i));
      a.effective_inertia[i] = std::min(a.effective_inertia[i], 1.0 / inverse(i, i));
      a.gravity_max[i] = std::max(a.gravity_max[i], std::abs(g[i]));
    }
    a.mass_element_max = a.mass_element_max.cwiseMax(M.cwiseAbs());
    a.coriolis_element_max = a.coriolis_element_max.cwiseMax(C.cwiseAbs());
    masses.push_back(M);
  }
  for (int i = 0; i < n; ++i)
    if (!(a.effective_inertia[i] > 0 && std::isfinite(a.lightest_inertia[i])))
      detail::fail("arm.inertia[" + std::to_string(i) + "]", a.effective_inertia[i], "must be finite and > 0 (is M(q) SPD?)");

  const Eigen::VectorXd scale = a.lightest_inertia.cwiseSqrt().cwiseInverse();
  a.normalised_mass_min = INFINITY;
  a.normalised_mass_max = 0;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(n);
  for (const auto& m : masses) {
    eigen.compute(scale.asDiagonal() * m * scale.asDiagonal(), Eigen::EigenvaluesOnly);
    a.normalised_mass_min = std::min(a.normalised_mass_min, eigen.eigenvalues().minCoeff());
    a.normalised_mass_max = std::max(a.normalised_mass_max, eigen.eigenvalues().maxCoeff());
  }
  if (friction && !friction->joints().empty()) {
    Eigen::VectorXd f(n);
    for (double sign : {-1.0, 1.0}) {
      friction->evaluate(sign * a.velocity_range, f);
      a.friction_max = a.friction_max.cwiseMax(f.cwiseAbs());
    }
    for (int k = 0; k < n; ++k) a.coulomb[k] = friction->joints()[static_cast<std::size_t>(k)].coulomb;
  }
  return a;
}

FrameGains derive_frame_gains(const ArmScales& scales, double period, const FrameGains& base) {
  detail::require_positive("period", period);
  if (!scales.known()) detail::fail("arm.dof", 0, "frame gains can only be derived from a known arm");
  const double bandwidth = kDerivedDiscreteGain / period;  // ω_s [1/s]
  FrameGains gains = base;
  gains.K = bandwidth * scales.effective_inertia;
  gains.lambda = Eigen::VectorXd::Constant(scales.dof(), bandwidth / 4);
  gains.Ks = gains.K * base.phi;
  return gains;
}

void check_discrete_gains(const FrameGains& gains, const ArmScales& scales, double period) {
  if (!scales.known()) return;
  const FrameGains derived = derive_frame_gains(scales, period, gains);
  // One message per gain naming every joint over the limit, its figure and inertia, and the
  // derived vector as the suggestion.
  auto check = [&](const std::string& field, const std::string& figure_name, const Eigen::VectorXd& values,
                   const Eigen::VectorXd& figures, const Eigen::VectorXd& suggested) {
    std::ostringstream joints;
    int bad = 0;
    for (int i = 0; i < scales.dof(); ++i) {
      if (!(figures[i] > kMaxDiscreteGain)) continue;
      joints << (bad++ ? "; " : "") << "joint " << i + 1 << ": " << figure_name << "·T/m_" << i + 1 << i + 1
             << " = " << figures[i] << " (m_" << i + 1 << i + 1 << " = " << scales.lightest_inertia[i] << " kg·m²)";
    }
    if (bad == 0) return;
    std::ostringstream why, shown, hint;
    shown << '[' << values.transpose() << ']';
    hint << '[' << suggested.transpose() << ']';
    why << joints.str() << " at the lightest configuration, T = " << period
        << " s; a discrete loop needs it well below 1 (limit " << kMaxDiscreteGain << "); suggested: "
        << field << " = " << hint.str() << " (or omit it to derive it from the arm)";
    detail::fail(field, shown.str(), why.str());
  };
  const Eigen::VectorXd k_figures = gains.K * period;
  check("frame.K", "K", gains.K, k_figures.cwiseQuotient(scales.lightest_inertia), derived.K);
  if (gains.boundary_layer == BoundaryLayer::Sign) return;  // sgn has no linear part
  const Eigen::VectorXd ks_figures = gains.Ks * (period / gains.phi);
  check("frame.Ks", "(Ks/phi)", gains.Ks, ks_figures.cwiseQuotient(scales.lightest_inertia), gains.K.cwiseMin(derived.K) * gains.phi);
}

}  // namespace adaptarm::controller
