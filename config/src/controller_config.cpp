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

// The visitor that reads each entry of a parameter table (controller/config.hpp) from its key
// of this section into `c`.
template <class Config>
auto table_reader(MapReader& r, Config& c, size_t dof = 1) {
  return [&r, &c, dof](const common::ParameterSpec& spec, auto member) { detail::read_parameter(r, spec, c.*member, dof); };
}

void read_frame(MapReader r, controller::FrameConfig& f, size_t n) {
  controller::visit_frame_parameters<controller::FrameConfig>(table_reader(r, f, n));
  const std::string bl = r.choice_or("boundary_layer", "", {"sign", "saturation", "tanh"});
  if (bl == "sign") f.boundary_layer = controller::BoundaryLayer::Sign;
  if (bl == "saturation") f.boundary_layer = controller::BoundaryLayer::Saturation;
  if (bl == "tanh") f.boundary_layer = controller::BoundaryLayer::Tanh;
  f.dead_zone = r.boolean_or("dead_zone", f.dead_zone);
  f.start_blend = r.number_or("start_blend", f.start_blend, detail::Bound::NonNegative);
  r.finish();
}

void read_rbf_structured(MapReader r, controller::RbfStructuredConfig& c) {
  c.mass = layout_or(r, "mass", c.mass);
  c.coriolis = layout_or(r, "coriolis", c.coriolis);
  c.gravity = layout_or(r, "gravity", c.gravity);
  c.friction = layout_or(r, "friction", c.friction);
  controller::visit_rbf_structured_parameters(table_reader(r, c));
  if (c.mass_bound_margin < 1) r.fail_value("mass_bound_margin", "expected >= 1", std::to_string(c.mass_bound_margin));
  r.finish();
}

void read_rbf_global(MapReader r, controller::RbfGlobalConfig& c) {
  c.layout = layout_or(r, "layout", c.layout);
  controller::visit_rbf_global_parameters(table_reader(r, c));
  r.finish();
}

void read_fuzzy(MapReader r, controller::FuzzyConfig& c) {
  c.levels = r.numbers_or("levels", c.levels);
  controller::visit_fuzzy_parameters(table_reader(r, c));
  r.finish();
}

void read_wavelet(MapReader r, controller::WaveletConfig& c) {
  c.levels = r.numbers_or("levels", c.levels);
  controller::visit_wavelet_parameters(table_reader(r, c));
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
