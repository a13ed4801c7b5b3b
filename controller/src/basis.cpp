#include "adaptarm/controller/basis.hpp"

#include <algorithm>
#include <cmath>

#include "adaptarm/detail/validation.hpp"
#include "weight_kernels.hpp"

namespace adaptarm::controller {
namespace {

// The gradient laws of the node positions (centres, translations) and sizes (widths,
// dilations), both layers': one Euler step, projected so that every size stays ≥ size_min and
// every position in the box around the initial grid.
template <class Sizes>
void projected_gradient_step(Eigen::MatrixXd& positions, Sizes& sizes, const Eigen::MatrixXd& d_positions,
                             const Sizes& d_sizes, double position_rate, double size_rate, double dt, double size_min,
                             const Eigen::VectorXd& box_low, const Eigen::VectorXd& box_high) {
  positions.noalias() += (dt * position_rate) * d_positions;
  sizes.noalias() += (dt * size_rate) * d_sizes;
  sizes = sizes.cwiseMax(size_min);
  for (Eigen::Index j = 0; j < positions.cols(); ++j) {
    positions.col(j) = positions.col(j).cwiseMax(box_low).cwiseMin(box_high);
  }
}

}  // namespace

Eigen::MatrixXd build_centres(const CentreLayout& layout, int inputs, const std::string& field) {
  if (inputs < 1) detail::fail(field + ".inputs", inputs, "must be >= 1");
  if (layout.kind == CentreLayout::Kind::List) {
    if (layout.centres.empty()) detail::fail(field + ".centres.size", 0, "must be >= 1");
    if (layout.centres.size() > static_cast<std::size_t>(kMaxNodes))
      detail::fail(field + ".centres.size", layout.centres.size(), "exceeds the node cap " + std::to_string(kMaxNodes));
    Eigen::MatrixXd centres(inputs, static_cast<Eigen::Index>(layout.centres.size()));
    for (std::size_t j = 0; j < layout.centres.size(); ++j) {
      const auto& row = layout.centres[j];
      const std::string node = field + ".centres[" + std::to_string(j) + "]";
      if (row.size() != static_cast<std::size_t>(inputs))
        detail::fail(node + ".size", row.size(), "must equal the input size " + std::to_string(inputs));
      for (int k = 0; k < inputs; ++k) {
        detail::require_finite(node, row[k]);
        centres(k, static_cast<Eigen::Index>(j)) = row[k];
      }
    }
    return centres;
  }
  const auto levels = static_cast<int>(layout.levels.size());
  if (levels < 1) detail::fail(field + ".levels.size", 0, "must be >= 1");
  for (int l = 0; l < levels; ++l)
    detail::require_finite(field + ".levels[" + std::to_string(l) + "]", layout.levels[l]);
  if (layout.kind == CentreLayout::Kind::Diagonal) {
    Eigen::MatrixXd centres(inputs, levels);
    for (int j = 0; j < levels; ++j) centres.col(j).setConstant(layout.levels[j]);
    return centres;
  }
  if (layout.kind == CentreLayout::Kind::PerInput) {
    if (inputs * levels > kMaxNodes)
      detail::fail(field + ".levels.size", levels, "per-input layout over " + std::to_string(inputs) +
                                                       " inputs exceeds the node cap " + std::to_string(kMaxNodes));
    Eigen::MatrixXd centres = Eigen::MatrixXd::Zero(inputs, inputs * levels);
    for (int a = 0; a < inputs; ++a)
      for (int l = 0; l < levels; ++l) centres(a, a * levels + l) = layout.levels[l];
    return centres;
  }
  double nodes = std::pow(static_cast<double>(levels), inputs);
  if (nodes > kMaxNodes)
    detail::fail(field + ".levels.size", levels,
                 "grid over " + std::to_string(inputs) + " inputs exceeds the node cap " + std::to_string(kMaxNodes));
  const int count = static_cast<int>(nodes);
  Eigen::MatrixXd centres(inputs, count);
  for (int j = 0; j < count; ++j) {
    int index = j;  // mixed-radix digits of j select the level of each input
    for (int k = 0; k < inputs; ++k) {
      centres(k, j) = layout.levels[index % levels];
      index /= levels;
    }
  }
  return centres;
}

Eigen::VectorXd build_widths(const CentreLayout& layout, int nodes, const std::string& field) {
  const auto count = layout.widths.size();
  if (count != 1 && count != static_cast<std::size_t>(nodes))
    detail::fail(field + ".widths.size", count, "must be 1 or the node count " + std::to_string(nodes));
  Eigen::VectorXd widths(nodes);
  for (int j = 0; j < nodes; ++j) {
    const double d = layout.widths[count == 1 ? 0 : j];
    detail::require_positive(field + ".widths[" + std::to_string(count == 1 ? 0 : j) + "]", d);
    widths[j] = d;
  }
  return widths;
}

Eigen::VectorXi build_axes(const CentreLayout& layout, int inputs, int nodes) {
  Eigen::VectorXi axes = Eigen::VectorXi::Constant(nodes, -1);
  if (layout.kind == CentreLayout::Kind::PerInput)
    for (int j = 0; j < nodes; ++j) axes[j] = j / (nodes / inputs);
  return axes;
}

// ---------------------------------------------------------------------------------------------
GaussianLayer::GaussianLayer(Eigen::MatrixXd centres, Eigen::VectorXd widths, Eigen::VectorXi axes) {
  if (centres.rows() < 1 || centres.cols() < 1)
    detail::fail("gaussian.centres.shape", std::to_string(centres.rows()) + "x" + std::to_string(centres.cols()), "must be non-empty");
  centres_ = Eigen::MatrixXd::Zero(centres.rows(), centres.cols());
  widths_ = Eigen::VectorXd::Ones(centres.cols());
  if (axes.size() == 0) axes = Eigen::VectorXi::Constant(centres.cols(), -1);
  if (axes.size() != centres.cols())
    detail::fail("gaussian.axes.size", axes.size(), "must equal the node count " + std::to_string(centres.cols()));
  for (Eigen::Index j = 0; j < axes.size(); ++j)
    if (axes[j] < -1 || axes[j] >= centres.rows())
      detail::fail("gaussian.axes[" + std::to_string(j) + "]", axes[j], "must be -1 or an input index");
  axes_ = std::move(axes);
  set_centres(centres);
  set_widths(widths);
}

double GaussianLayer::distance2(const Eigen::VectorXd& x, int j) const {
  const int a = axes_[j];
  if (a < 0) return (x - centres_.col(j)).squaredNorm();
  const double d = x[a] - centres_(a, j);
  return d * d;
}

void GaussianLayer::set_centres(const Eigen::MatrixXd& centres) {
  if (centres.rows() != centres_.rows() || centres.cols() != centres_.cols())
    detail::fail("gaussian.centres.shape", std::to_string(centres.rows()) + "x" + std::to_string(centres.cols()), "must keep the layer shape");
  detail::require_finite("gaussian.centres", centres);
  centres_ = centres;
  find_runs();
}

void GaussianLayer::set_widths(const Eigen::VectorXd& widths) {
  if (widths.size() != centres_.cols())
    detail::fail("gaussian.widths.size", widths.size(), "must equal the node count " + std::to_string(centres_.cols()));
  for (Eigen::Index j = 0; j < widths.size(); ++j)
    detail::require_positive("gaussian.widths[" + std::to_string(j) + "]", widths[j]);
  widths_ = widths;
  exponent_scale_ = (-0.5 * widths_.array().square().inverse()).matrix();
  find_runs();
}

void GaussianLayer::find_runs() {
  runs_.clear();
  run_factors_.assign(static_cast<std::size_t>(nodes()), 1.0);
  if (widths_.size() != nodes() || axes_.size() != nodes()) return;  // (construction in progress)
  constexpr int kMinRun = 3;  // shorter runs save no exponential
  for (int j = 0; j < nodes();) {
    const int a = axes_[j];
    if (a < 0) break;
    int end = j + 1;
    const double spacing = end < nodes() ? centres_(a, end) - centres_(a, j) : 0;
    while (end < nodes() && axes_[end] == a && widths_[end] == widths_[j] && spacing > 0 &&
           centres_(a, end) - centres_(a, end - 1) == spacing)
      ++end;
    if (end - j < kMinRun) break;
    Run run;
    run.first = j;
    run.count = end - j;
    run.axis = a;
    run.origin = centres_(a, j);
    run.inverse_width = 1 / widths_[j];
    run.spacing = spacing / widths_[j];
    for (int l = 1; l < run.count; ++l)
      run_factors_[static_cast<std::size_t>(j + l)] = std::exp(-0.5 * (2 * l - 1) * run.spacing * run.spacing);
    runs_.push_back(run);
    j = end;
  }
  int covered = 0;
  for (const Run& run : runs_) covered += run.count;
  if (covered != nodes()) runs_.clear();
}

int GaussianLayer::slice_of(const GaussianLayer& other, int input_offset) const {
  const auto same_node = [&](int j, int o) {
    if (widths_[j] != other.widths_[o]) return false;
    const int a = axes_[j];
    if (a >= 0)
      return other.axes_[o] == a + input_offset && centres_(a, j) == other.centres_(a + input_offset, o);
    return input_offset == 0 && inputs() == other.inputs() && other.axes_[o] == -1 &&
           centres_.col(j) == other.centres_.col(o);
  };
  for (int offset = 0; offset + nodes() <= other.nodes(); ++offset) {
    int j = 0;
    while (j < nodes() && same_node(j, offset + j)) ++j;
    if (j == nodes()) return offset;
  }
  return -1;
}

void GaussianLayer::run_exponents(const Eigen::VectorXd& x, double* exponents) const {
  for (std::size_t r = 0; r < runs_.size(); ++r) {  // run r's two: e^{−u²/2} and e^{uδ}
    const Run& run = runs_[r];
    const double u = (x[run.axis] - run.origin) * run.inverse_width;
    exponents[2 * r] = -0.5 * u * u;
    exponents[2 * r + 1] = u * run.spacing;
  }
}

void GaussianLayer::evaluate_runs(const Eigen::VectorXd& x, const double* exponentials, Eigen::VectorXd& h) const {
  h.resize(nodes());
  // From the last run back: exponentials may be h itself (run r's two in h[2r], h[2r + 1]; a run
  // has ≥ 3 nodes, so run r starts at node ≥ 3r and no unread exponential is overwritten).
  for (auto r = static_cast<std::ptrdiff_t>(runs_.size()) - 1; r >= 0; --r) {
    const Run& run = runs_[static_cast<std::size_t>(r)];
    double value = exponentials[2 * r];
    const double ratio = exponentials[2 * r + 1];
    if (!(value > 1e-300 && ratio < 1e300)) {  // far out on the axis: node by node, no 0·∞
      for (int l = 0; l < run.count; ++l) {
        const int j = run.first + l;
        const double d = x[run.axis] - centres_(run.axis, j);
        h[j] = std::exp(d * d * exponent_scale_[j]);
      }
      continue;
    }
    h[run.first] = value;
    for (int l = 1; l < run.count; ++l) {  // (ratio·factor off the chain: one multiply per node on it)
      value *= ratio * run_factors_[static_cast<std::size_t>(run.first + l)];
      h[run.first + l] = value;
    }
  }
}

void GaussianLayer::evaluate(const Eigen::VectorXd& x, Eigen::VectorXd& h) const {
  h.resize(nodes());
  if (!runs_.empty()) {
    run_exponents(x, h.data());
    kernels::exp_in_place(h.data(), exponent_count());  // Eigen's packet exp, four at a time
    evaluate_runs(x, h.data(), h);
    return;
  }
  for (int j = 0; j < nodes(); ++j) {
    const int a = axes_[j];
    const double d = a >= 0 ? x[a] - centres_(a, j) : 0;
    h[j] = (a >= 0 ? d * d : (x - centres_.col(j)).squaredNorm()) * exponent_scale_[j];
  }
  h = h.array().exp();  // Eigen's packet exp: two units per instruction, within 2 ulp of std::exp
}

void GaussianLayer::output_gradient(const Eigen::VectorXd& x, const Eigen::VectorXd& h,
                                    const Eigen::VectorXd& a, Eigen::MatrixXd& d_centres,
                                    Eigen::VectorXd& d_widths) const {
  d_centres.resize(inputs(), nodes());
  d_widths.resize(nodes());
  for (int j = 0; j < nodes(); ++j) {
    const double d2 = widths_[j] * widths_[j];
    const double weight = a[j] * h[j];
    if (axes_[j] < 0) {
      d_centres.col(j) = (weight / d2) * (x - centres_.col(j));
    } else {  // a per-input node moves along its own axis only
      d_centres.col(j).setZero();
      d_centres(axes_[j], j) = (weight / d2) * (x[axes_[j]] - centres_(axes_[j], j));
    }
    d_widths[j] = weight * distance2(x, j) / (d2 * widths_[j]);
  }
}

void GaussianLayer::apply_gradient(const Eigen::MatrixXd& d_centres,
                                   const Eigen::VectorXd& d_widths, double centre_rate,
                                   double width_rate, double dt, double width_min,
                                   const Eigen::VectorXd& box_low,
                                   const Eigen::VectorXd& box_high) {
  projected_gradient_step(centres_, widths_, d_centres, d_widths, centre_rate, width_rate, dt, width_min, box_low,
                          box_high);
  exponent_scale_ = (-0.5 * widths_.array().square().inverse()).matrix();
  find_runs();  // moved centres are (almost surely) no longer equally spaced
}

// ---------------------------------------------------------------------------------------------
double mexican_hat(double z) { return (1 - z * z) * std::exp(-0.5 * z * z); }
double mexican_hat_derivative(double z) { return (z * z * z - 3 * z) * std::exp(-0.5 * z * z); }

WaveletLayer::WaveletLayer(Eigen::MatrixXd translations, Eigen::MatrixXd dilations) {
  if (translations.rows() < 1 || translations.cols() < 1)
    detail::fail("wavelet.translations.shape", std::to_string(translations.rows()) + "x" + std::to_string(translations.cols()), "must be non-empty");
  translations_ = Eigen::MatrixXd::Zero(translations.rows(), translations.cols());
  dilations_ = Eigen::MatrixXd::Ones(translations.rows(), translations.cols());
  set_translations(translations);
  set_dilations(dilations);
}

void WaveletLayer::set_translations(const Eigen::MatrixXd& translations) {
  if (translations.rows() != translations_.rows() || translations.cols() != translations_.cols())
    detail::fail("wavelet.translations.shape", std::to_string(translations.rows()) + "x" + std::to_string(translations.cols()), "must keep the layer shape");
  detail::require_finite("wavelet.translations", translations);
  translations_ = translations;
}

void WaveletLayer::set_dilations(const Eigen::MatrixXd& dilations) {
  if (dilations.rows() != translations_.rows() || dilations.cols() != translations_.cols())
    detail::fail("wavelet.dilations.shape", std::to_string(dilations.rows()) + "x" + std::to_string(dilations.cols()), "must keep the layer shape");
  for (Eigen::Index i = 0; i < dilations.size(); ++i)
    detail::require_positive("wavelet.dilations[" + std::to_string(i) + "]", dilations.data()[i]);
  dilations_ = dilations;
}

void WaveletLayer::evaluate(const Eigen::VectorXd& x, Eigen::VectorXd& psi) const {
  psi.resize(nodes());
  for (int j = 0; j < nodes(); ++j) {
    double product = 1;
    for (int k = 0; k < inputs(); ++k)
      product *= mexican_hat((x[k] - translations_(k, j)) / dilations_(k, j));
    psi[j] = product;
  }
}

void WaveletLayer::output_gradient(const Eigen::VectorXd& x, const Eigen::VectorXd& a,
                                   Eigen::MatrixXd& d_translations,
                                   Eigen::MatrixXd& d_dilations) const {
  d_translations.resize(inputs(), nodes());
  d_dilations.resize(inputs(), nodes());
  for (int j = 0; j < nodes(); ++j) {
    for (int k = 0; k < inputs(); ++k) {
      double others = 1;  // Π_{l≠k} φ(z_jl), recomputed: D is small (2 by default)
      for (int l = 0; l < inputs(); ++l)
        if (l != k) others *= mexican_hat((x[l] - translations_(l, j)) / dilations_(l, j));
      const double z = (x[k] - translations_(k, j)) / dilations_(k, j);
      const double slope = a[j] * mexican_hat_derivative(z) * others;
      d_translations(k, j) = -slope / dilations_(k, j);
      d_dilations(k, j) = -slope * z / dilations_(k, j);
    }
  }
}

void WaveletLayer::apply_gradient(const Eigen::MatrixXd& d_translations,
                                  const Eigen::MatrixXd& d_dilations, double translation_rate,
                                  double dilation_rate, double dt, double dilation_min,
                                  const Eigen::VectorXd& box_low,
                                  const Eigen::VectorXd& box_high) {
  projected_gradient_step(translations_, dilations_, d_translations, d_dilations, translation_rate, dilation_rate, dt,
                          dilation_min, box_low, box_high);
}

}  // namespace adaptarm::controller
