#include "adaptarm/config/controller_config.hpp"

#include "adaptarm/config/config_error.hpp"
#include "controller_reader.hpp"

namespace adaptarm::config {
namespace {

using detail::Bound;
using detail::MapReader;

const std::vector<std::string> kTypes = {"rbf_smc",  "rbf_global", "adaptive_fuzzy",
                                         "wavelet",  "pd_robust",  "computed_torque"};

controller::CentreLayout read_layout(MapReader r, controller::CentreLayout layout) {
  const std::string kind = r.choice_or("layout", "", {"diagonal", "grid", "list", "per_input"});
  if (kind == "diagonal") layout.kind = controller::CentreLayout::Kind::Diagonal;
  if (kind == "grid") layout.kind = controller::CentreLayout::Kind::Grid;
  if (kind == "list") layout.kind = controller::CentreLayout::Kind::List;
  if (kind == "per_input") layout.kind = controller::CentreLayout::Kind::PerInput;
  if (layout.kind == controller::CentreLayout::Kind::List) {
    layout.centres = r.matrix("centres");
  } else {
    layout.levels = r.numbers_or("levels", layout.levels);
  }
  layout.widths = r.numbers_or("widths", layout.widths, Bound::Positive);
  r.finish();
  return layout;
}

controller::CentreLayout layout_or(MapReader& r, const std::string& key, const controller::CentreLayout& fallback) {
  auto m = r.optional_map(key);
  return m ? read_layout(std::move(*m), fallback) : fallback;
}

void read_frame(MapReader r, controller::FrameConfig& f, size_t n) {
  controller::visit_frame_parameters<controller::FrameConfig>(
      [&](const common::ParameterSpec& spec, auto member) { detail::read_parameter(r, spec, f.*member, n); });
  const std::string bl = r.choice_or("boundary_layer", "", {"sign", "saturation", "tanh"});
  if (bl == "sign") f.boundary_layer = controller::BoundaryLayer::Sign;
  if (bl == "saturation") f.boundary_layer = controller::BoundaryLayer::Saturation;
  if (bl == "tanh") f.boundary_layer = controller::BoundaryLayer::Tanh;
  f.dead_zone = r.boolean_or("dead_zone", f.dead_zone);
  r.finish();
}

void read_rbf_structured(MapReader r, controller::RbfStructuredConfig& c) {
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
  c.scale_by_inertia = r.boolean_or("scale_by_inertia", c.scale_by_inertia);
  c.normalisation = r.number_or("normalisation", c.normalisation, Bound::NonNegative);
  c.normalise_inputs = r.boolean_or("normalise_inputs", c.normalise_inputs);
  c.project_mass = r.boolean_or("project_mass", c.project_mass);
  c.mass_bound_margin = r.number_or("mass_bound_margin", c.mass_bound_margin, Bound::Positive);
  if (c.mass_bound_margin < 1) r.fail_value("mass_bound_margin", "expected >= 1", std::to_string(c.mass_bound_margin));
  c.weight_bound_margin = r.number_or("weight_bound_margin", c.weight_bound_margin, Bound::NonNegative);
  c.coulomb_width = r.number_or("coulomb_width", c.coulomb_width, Bound::NonNegative);
  c.symmetric_mass = r.boolean_or("symmetric_mass", c.symmetric_mass);
  c.friction_at_reference = r.boolean_or("friction_at_reference", c.friction_at_reference);
  r.finish();
}

// The weight update terms the global-basis estimators (RBF, fuzzy, wavelet) share: adaptation
// gain, leakage, and whether the update is scaled by the inertia estimate.
template <class Config>
void read_weight_update(MapReader& r, Config& c) {
  c.gain = r.number_or("gain", c.gain, Bound::NonNegative);
  c.leakage = r.number_or("leakage", c.leakage, Bound::NonNegative);
  c.scale_by_inertia = r.boolean_or("scale_by_inertia", c.scale_by_inertia);
}

void read_rbf_global(MapReader r, controller::RbfGlobalConfig& c) {
  c.layout = layout_or(r, "layout", c.layout);
  c.initial_weight = r.number_or("initial_weight", c.initial_weight);
  read_weight_update(r, c);
  r.finish();
}

void read_fuzzy(MapReader r, controller::FuzzyConfig& c) {
  c.levels = r.numbers_or("levels", c.levels);
  c.width = r.number_or("width", c.width, Bound::Positive);
  read_weight_update(r, c);
  r.finish();
}

void read_wavelet(MapReader r, controller::WaveletConfig& c) {
  c.levels = r.numbers_or("levels", c.levels);
  c.dilation = r.number_or("dilation", c.dilation, Bound::Positive);
  c.dilation_min = r.number_or("dilation_min", c.dilation_min, Bound::Positive);
  c.translation_margin = r.number_or("translation_margin", c.translation_margin, Bound::NonNegative);
  c.translation_rate = r.number_or("translation_rate", c.translation_rate, Bound::NonNegative);
  c.dilation_rate = r.number_or("dilation_rate", c.dilation_rate, Bound::NonNegative);
  read_weight_update(r, c);
  r.finish();
}

// One section reader per type: what `type: X` may configure under the key X.
template <class Section>
void read_section(detail::MapReader& r, const std::string& key, controller::ControllerConfig& c,
                  Section controller::ControllerConfig::*member,
                  void (*reader)(MapReader, Section&), bool any_type) {
  auto s = r.optional_map(key);
  if (!s) return;
  if (c.type == key) {
    reader(std::move(*s), c.*member);
  } else if (any_type) {
    Section unused;  // a run's overrides for another controller type: checked, not applied
    reader(std::move(*s), unused);
  } else {
    s->fail("", "section for type " + key + ", but type is " + c.type);
  }
}

}  // namespace

namespace detail {
void read_controller_sections(MapReader& r, controller::ControllerConfig& c, int dof, bool any_type) {
  if (auto f = r.optional_map("frame")) read_frame(std::move(*f), c.frame, static_cast<size_t>(dof));
  read_section(r, "rbf_smc", c, &controller::ControllerConfig::rbf_structured, &read_rbf_structured, any_type);
  read_section(r, "rbf_global", c, &controller::ControllerConfig::rbf_global, &read_rbf_global, any_type);
  read_section(r, "adaptive_fuzzy", c, &controller::ControllerConfig::fuzzy, &read_fuzzy, any_type);
  read_section(r, "wavelet", c, &controller::ControllerConfig::wavelet, &read_wavelet, any_type);
}
}  // namespace detail

controller::ControllerConfig load_controller_config(const std::string& path, int dof) {
  MapReader r(detail::load_yaml_file(path), path, "");
  controller::ControllerConfig c;
  c.type = r.choice("type", kTypes);
  // Only the section of the chosen type may appear: a section for another type is a mistake.
  detail::read_controller_sections(r, c, dof, false);
  r.allow("name");
  r.allow("description");
  r.finish();
  return c;
}

}  // namespace adaptarm::config
