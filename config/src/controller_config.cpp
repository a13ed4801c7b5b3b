#include "adaptarm/config/controller_config.hpp"

#include "adaptarm/config/config_error.hpp"
#include "yaml_reader.hpp"

namespace adaptarm::config {
namespace {

using detail::Bound;
using detail::MapReader;

const std::vector<std::string> kTypes = {"rbf_smc",  "rbf_global", "adaptive_fuzzy",
                                         "wavelet",  "pd_robust",  "computed_torque"};

control::CentreLayout read_layout(MapReader r, control::CentreLayout layout) {
  const std::string kind = r.choice_or("layout", "", {"diagonal", "grid", "list"});
  if (kind == "diagonal") layout.kind = control::CentreLayout::Kind::Diagonal;
  if (kind == "grid") layout.kind = control::CentreLayout::Kind::Grid;
  if (kind == "list") layout.kind = control::CentreLayout::Kind::List;
  if (layout.kind == control::CentreLayout::Kind::List) {
    layout.centres = r.matrix("centres");
  } else {
    layout.levels = r.numbers_or("levels", layout.levels);
  }
  layout.widths = r.numbers_or("widths", layout.widths, Bound::Positive);
  r.finish();
  return layout;
}

control::CentreLayout layout_or(MapReader& r, const std::string& key, const control::CentreLayout& fallback) {
  auto m = r.optional_map(key);
  return m ? read_layout(std::move(*m), fallback) : fallback;
}

void read_frame(MapReader r, control::FrameConfig& f, size_t n) {
  f.lambda = r.numbers_or("lambda", f.lambda, Bound::Positive, {1, n});
  f.K = r.numbers_or("K", f.K, Bound::Positive, {1, n});
  f.Ks = r.numbers_or("Ks", f.Ks, Bound::NonNegative, {1, n});
  const std::string bl = r.choice_or("boundary_layer", "", {"sign", "saturation", "tanh"});
  if (bl == "sign") f.boundary_layer = control::BoundaryLayer::Sign;
  if (bl == "saturation") f.boundary_layer = control::BoundaryLayer::Saturation;
  if (bl == "tanh") f.boundary_layer = control::BoundaryLayer::Tanh;
  f.phi = r.number_or("phi", f.phi, Bound::Positive);
  f.effort_limit = r.numbers_or("effort_limit", f.effort_limit, Bound::Positive, {1, n});
  r.finish();
}

void read_rbf_structured(MapReader r, control::RbfStructuredConfig& c) {
  c.mass = layout_or(r, "mass", c.mass);
  c.coriolis = layout_or(r, "coriolis", c.coriolis);
  c.gravity = layout_or(r, "gravity", c.gravity);
  c.friction = layout_or(r, "friction", c.friction);
  c.gain_mass = r.number_or("gain_mass", c.gain_mass, Bound::NonNegative);
  c.gain_coriolis = r.number_or("gain_coriolis", c.gain_coriolis, Bound::NonNegative);
  c.gain_gravity = r.number_or("gain_gravity", c.gain_gravity, Bound::NonNegative);
  c.gain_friction = r.number_or("gain_friction", c.gain_friction, Bound::NonNegative);
  c.leakage = r.number_or("leakage", c.leakage, Bound::NonNegative);
  c.initial_weight = r.number_or("initial_weight", c.initial_weight);
  c.adapt_centres = r.boolean_or("adapt_centres", c.adapt_centres);
  c.centre_rate = r.number_or("centre_rate", c.centre_rate, Bound::NonNegative);
  c.width_rate = r.number_or("width_rate", c.width_rate, Bound::NonNegative);
  c.width_min = r.number_or("width_min", c.width_min, Bound::Positive);
  c.centre_margin = r.number_or("centre_margin", c.centre_margin, Bound::NonNegative);
  r.finish();
}

void read_rbf_global(MapReader r, control::RbfGlobalConfig& c) {
  c.layout = layout_or(r, "layout", c.layout);
  c.gain = r.number_or("gain", c.gain, Bound::NonNegative);
  c.leakage = r.number_or("leakage", c.leakage, Bound::NonNegative);
  c.initial_weight = r.number_or("initial_weight", c.initial_weight);
  r.finish();
}

void read_fuzzy(MapReader r, control::FuzzyConfig& c) {
  c.levels = r.numbers_or("levels", c.levels);
  c.width = r.number_or("width", c.width, Bound::Positive);
  c.gain = r.number_or("gain", c.gain, Bound::NonNegative);
  c.leakage = r.number_or("leakage", c.leakage, Bound::NonNegative);
  r.finish();
}

void read_wavelet(MapReader r, control::WaveletConfig& c) {
  c.levels = r.numbers_or("levels", c.levels);
  c.dilation = r.number_or("dilation", c.dilation, Bound::Positive);
  c.dilation_min = r.number_or("dilation_min", c.dilation_min, Bound::Positive);
  c.translation_margin = r.number_or("translation_margin", c.translation_margin, Bound::NonNegative);
  c.gain = r.number_or("gain", c.gain, Bound::NonNegative);
  c.translation_rate = r.number_or("translation_rate", c.translation_rate, Bound::NonNegative);
  c.dilation_rate = r.number_or("dilation_rate", c.dilation_rate, Bound::NonNegative);
  c.leakage = r.number_or("leakage", c.leakage, Bound::NonNegative);
  r.finish();
}

}  // namespace

control::ControllerConfig load_controller_config(const std::string& path, int dof) {
  MapReader r(detail::load_yaml_file(path), path, "");
  control::ControllerConfig c;
  const auto n = static_cast<size_t>(dof);
  c.type = r.choice("type", kTypes);
  if (auto f = r.optional_map("frame")) read_frame(std::move(*f), c.frame, n);
  // Only the section of the chosen type may appear: a section for another type is a mistake.
  if (auto s = r.optional_map("rbf_smc")) {
    if (c.type != "rbf_smc") s->fail("", "section for type rbf_smc, but type is " + c.type);
    read_rbf_structured(std::move(*s), c.rbf_structured);
  }
  if (auto s = r.optional_map("rbf_global")) {
    if (c.type != "rbf_global") s->fail("", "section for type rbf_global, but type is " + c.type);
    read_rbf_global(std::move(*s), c.rbf_global);
  }
  if (auto s = r.optional_map("adaptive_fuzzy")) {
    if (c.type != "adaptive_fuzzy") s->fail("", "section for type adaptive_fuzzy, but type is " + c.type);
    read_fuzzy(std::move(*s), c.fuzzy);
  }
  if (auto s = r.optional_map("wavelet")) {
    if (c.type != "wavelet") s->fail("", "section for type wavelet, but type is " + c.type);
    read_wavelet(std::move(*s), c.wavelet);
  }
  r.allow("name");
  r.allow("description");
  r.finish();
  return c;
}

}  // namespace adaptarm::config
