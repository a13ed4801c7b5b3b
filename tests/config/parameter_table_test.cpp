// Every parameter of a table is read the same way by the three surfaces that walk it: the YAML
// loader, the construction-time validation and the live registry (adaptarm/common/parameters.hpp).
// Each declared frame and estimator parameter is loaded from YAML, set live (or absent from the
// registry when it is not live), refused by all three for the same bad value, and carries its
// units; +inf is accepted by all three or by none.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <type_traits>
#include <variant>

#include "adaptarm/config/config_error.hpp"
#include "adaptarm/config/controller_config.hpp"
#include "adaptarm/controller/controller.hpp"
#include "adaptarm/detail/validation.hpp"

namespace adaptarm::config {
namespace {

using common::Constraint;
using common::ParameterSpec;
using controller::FrameConfig;
using controller::FrameGains;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kDof = 2;

std::string yaml_number(double v) { return v == kInf ? ".inf" : adaptarm::detail::format_value(v); }

// Loads `type: <type>` with <section>.<name>: <text>; the error message if it is refused.
std::variant<controller::ControllerConfig, std::string> load_value(const std::string& type, const std::string& section,
                                                                   const std::string& name, const std::string& text) {
  static int counter = 0;
  const auto path = std::filesystem::temp_directory_path() /
                    ("adaptarm_param_table_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + ".yaml");
  std::ofstream(path) << "type: " << type << "\n" << section << ":\n  " << name << ": " << text << "\n";
  std::variant<controller::ControllerConfig, std::string> out;
  try {
    out = load_controller_config(path.string(), kDof);
  } catch (const ConfigError& e) {
    out = std::string(e.what());
  }
  std::filesystem::remove(path);
  return out;
}

std::variant<controller::ControllerConfig, std::string> load_frame_value(const std::string& name, double value) {
  return load_value("pd_robust", "frame", name, yaml_number(value));
}

// The member a table entry names, as the registry's list of values.
template <class Member>
std::vector<double> as_values(const Member& m) {
  if constexpr (std::is_same_v<Member, bool>) {
    return {m ? 1.0 : 0.0};
  } else if constexpr (std::is_same_v<Member, double>) {
    return {m};
  } else {
    return std::vector<double>(m.data(), m.data() + m.size());
  }
}

// The validation's refusal of `value` in the member, or "" if SlidingFrame accepts it.
template <class Member>
std::string validate_frame_value(Member FrameGains::*member, double value) {
  FrameConfig config;
  config.lambda = config.K = config.Ks = {1.0};
  FrameGains gains = controller::make_frame_gains(config, kDof);
  if constexpr (std::is_same_v<Member, double>) {
    gains.*member = value;
  } else {
    gains.*member = Eigen::VectorXd::Constant(kDof, value);
  }
  try {
    controller::SlidingFrame(kDof, gains);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

std::unique_ptr<controller::Controller> pd_robust() {
  controller::ControllerConfig config;
  config.type = "pd_robust";
  config.frame.lambda = config.frame.K = config.frame.Ks = {1.0};
  return controller::make_controller(config, kDof);
}

// A frame flag (gravity_feedforward): loaded from YAML into the member, refused there naming key
// and value when not a boolean, absent from the live registry (chosen at construction).
template <class Member>
void walk_frame_flag(const ParameterSpec& spec, Member FrameGains::*member) {
  ASSERT_FALSE(spec.live) << "the frame's flags are chosen at construction";
  const FrameGains defaults;
  const bool flipped = !(defaults.*member);
  const auto loaded = load_value("pd_robust", "frame", spec.name, flipped ? "true" : "false");
  ASSERT_TRUE(std::holds_alternative<controller::ControllerConfig>(loaded)) << std::get<std::string>(loaded);
  controller::ControllerConfig c = std::get<controller::ControllerConfig>(loaded);
  c.frame.lambda = c.frame.K = c.frame.Ks = {1.0};
  EXPECT_EQ(controller::make_frame_gains(c.frame, kDof).*member, flipped);
  const auto refused_yaml = load_value("pd_robust", "frame", spec.name, "0.5");
  ASSERT_TRUE(std::holds_alternative<std::string>(refused_yaml));
  EXPECT_NE(std::get<std::string>(refused_yaml).find("frame." + spec.name), std::string::npos) << std::get<std::string>(refused_yaml);
  EXPECT_NE(std::get<std::string>(refused_yaml).find("'0.5'"), std::string::npos) << std::get<std::string>(refused_yaml);
  EXPECT_EQ(pd_robust()->parameters().spec(spec.name), nullptr);
}

// A frame number or per-joint gain: YAML, validation and the live registry agree on it.
template <class Member>
void walk_frame_number(const ParameterSpec& spec, Member FrameGains::*member) {
  const double good = 0.25;
  const double bad = spec.constraint == Constraint::NonNegative ? -1.0 : 0.0;
  const std::vector<double> good_values = spec.per_joint ? std::vector<double>(kDof, good) : std::vector<double>{good};

  // YAML: the value lands in the member the table names; the bad one is refused naming key and value.
  const auto loaded = load_frame_value(spec.name, good);
  ASSERT_TRUE(std::holds_alternative<controller::ControllerConfig>(loaded)) << std::get<std::string>(loaded);
  const FrameGains loaded_gains = [&] {
    controller::ControllerConfig c = std::get<controller::ControllerConfig>(loaded);
    for (auto* v : {&c.frame.lambda, &c.frame.K, &c.frame.Ks})
      if (v->empty()) *v = {1.0};
    return controller::make_frame_gains(c.frame, kDof);
  }();
  EXPECT_EQ(as_values(loaded_gains.*member), good_values);
  const auto refused_yaml = load_frame_value(spec.name, bad);
  ASSERT_TRUE(std::holds_alternative<std::string>(refused_yaml));
  EXPECT_NE(std::get<std::string>(refused_yaml).find("frame." + spec.name), std::string::npos);
  EXPECT_NE(std::get<std::string>(refused_yaml).find("'" + yaml_number(bad) + "'"), std::string::npos);

  // Validation: the same bad value, named with its field and value.
  EXPECT_EQ(validate_frame_value(member, good), "");
  const std::string field = "frame." + spec.name + (spec.per_joint ? "[0]" : "");
  EXPECT_EQ(validate_frame_value(member, bad), field + " = " + adaptarm::detail::format_value(bad) + ": " + common::violation(spec.constraint, bad));

  // Live: set, read back as the frame uses it, refused with the units, nothing changed.
  auto controller = pd_robust();
  common::ParameterRegistry& live = controller->parameters();
  const ParameterSpec* declared = live.spec(spec.name);
  ASSERT_NE(declared, nullptr);
  EXPECT_EQ(declared->units, spec.units);
  EXPECT_FALSE(declared->units.empty()) << "every frame gain has a unit";
  EXPECT_EQ(declared->constraint, spec.constraint);
  EXPECT_EQ(declared->per_joint, spec.per_joint);
  ASSERT_TRUE(live.set(spec.name, {good}));
  EXPECT_EQ(as_values(controller->frame().gains().*member), good_values);
  const common::ParameterResult refused = live.set(spec.name, {bad});
  EXPECT_EQ(refused.reason, spec.name + " = [" + adaptarm::detail::format_value(bad) + "]: " +
                                common::violation(spec.constraint, bad) + " (" + spec.units + ")");
  EXPECT_EQ(as_values(controller->frame().gains().*member), good_values);

  // +inf: all three accept it (no limit) or all three refuse it.
  const bool inf_ok = common::satisfies(spec.constraint, kInf);
  EXPECT_EQ(std::holds_alternative<controller::ControllerConfig>(load_frame_value(spec.name, kInf)), inf_ok);
  EXPECT_EQ(validate_frame_value(member, kInf).empty(), inf_ok);
  EXPECT_EQ(static_cast<bool>(pd_robust()->parameters().set(spec.name, {kInf})), inf_ok);
}

TEST(ParameterTable, EveryFrameParameterLoadsSetsRefusesAndHasItsUnits) {
  std::vector<std::string> walked;
  controller::visit_frame_parameters<FrameGains>([&](const ParameterSpec& spec, auto member) {
    walked.push_back(spec.name);
    SCOPED_TRACE(spec.name);
    if constexpr (std::is_same_v<std::decay_t<decltype(FrameGains{}.*member)>, bool>) {
      walk_frame_flag(spec, member);
    } else {
      walk_frame_number(spec, member);
    }
  });
  EXPECT_EQ(walked, (std::vector<std::string>{"lambda", "K", "Ks", "phi", "effort_limit", "gravity_feedforward"}));
}

// The default of every entry is the struct's initial value, and it satisfies the entry's
// constraint (an empty per-joint default is derived from the arm: resolve_for_arm).
TEST(ParameterTable, FrameDefaultsSatisfyTheirConstraints) {
  const FrameConfig defaults;
  controller::visit_frame_parameters<FrameConfig>([&](const ParameterSpec& spec, auto member) {
    for (double v : as_values(defaults.*member)) EXPECT_TRUE(common::satisfies(spec.constraint, v)) << spec.name << " = " << v;
  });
}

// One estimator's table walked through YAML, validation and the live registry. `section`: the
// ControllerConfig member, `prefix`: the validation's field prefix.
template <class Config, class Table>
void walk_estimator_table(const std::string& type, Config controller::ControllerConfig::*section, const std::string& prefix,
                          Table&& table, std::vector<std::string>& walked) {
  table([&](const ParameterSpec& spec, auto member) {
    walked.push_back(type + "." + spec.name);
    SCOPED_TRACE(type + "." + spec.name);
    using Value = std::decay_t<decltype(Config{}.*member)>;
    controller::ControllerConfig base;
    base.type = type;
    base.frame.lambda = base.frame.K = base.frame.Ks = {1.0};
    if constexpr (std::is_same_v<Value, bool>) {
      const bool flipped = !(base.*section.*member);
      const auto loaded = load_value(type, type, spec.name, flipped ? "true" : "false");
      ASSERT_TRUE(std::holds_alternative<controller::ControllerConfig>(loaded)) << std::get<std::string>(loaded);
      EXPECT_EQ(std::get<controller::ControllerConfig>(loaded).*section.*member, flipped);
      auto live = controller::make_controller(base, kDof);
      ASSERT_EQ(live->parameters().spec(spec.name) != nullptr, spec.live);
      if (spec.live) {
        EXPECT_TRUE(live->parameters().set_as(spec.name, flipped));
        EXPECT_EQ(live->parameters().get<bool>(spec.name), flipped);
        EXPECT_FALSE(live->parameters().set(spec.name, {0.5}));
      }
    } else {
      const double good = spec.name == "mass_bound_margin" ? 2.0 : 0.25;
      const double bad = spec.constraint == Constraint::NonNegative ? -1.0
                         : spec.constraint == Constraint::Finite    ? std::nan("")
                                                                    : 0.0;
      const auto loaded = load_value(type, type, spec.name, yaml_number(good));
      ASSERT_TRUE(std::holds_alternative<controller::ControllerConfig>(loaded)) << std::get<std::string>(loaded);
      EXPECT_EQ(std::get<controller::ControllerConfig>(loaded).*section.*member, good);
      const std::string bad_text = std::isnan(bad) ? ".nan" : yaml_number(bad);
      const auto refused_yaml = load_value(type, type, spec.name, bad_text);
      ASSERT_TRUE(std::holds_alternative<std::string>(refused_yaml));
      EXPECT_NE(std::get<std::string>(refused_yaml).find(type + "." + spec.name), std::string::npos) << std::get<std::string>(refused_yaml);
      EXPECT_NE(std::get<std::string>(refused_yaml).find("'" + bad_text + "'"), std::string::npos) << std::get<std::string>(refused_yaml);

      controller::ControllerConfig invalid = base;
      invalid.*section.*member = bad;
      try {
        controller::make_estimator(invalid, kDof);
        ADD_FAILURE() << "the constructor must refuse " << bad;
      } catch (const std::invalid_argument& e) {
        EXPECT_EQ(std::string(e.what()), prefix + "." + spec.name + " = " + adaptarm::detail::format_value(bad) + ": " +
                                             common::violation(spec.constraint, bad));
      }

      auto live = controller::make_controller(base, kDof);
      common::ParameterRegistry& registry = live->parameters();
      const ParameterSpec* declared = registry.spec(spec.name);
      ASSERT_EQ(declared != nullptr, spec.live) << "live entries are in the registry, the others are not";
      if (!spec.live) return;
      EXPECT_EQ(declared->constraint, spec.constraint);
      EXPECT_EQ(declared->units, spec.units);
      ASSERT_TRUE(registry.set(spec.name, {good}));
      EXPECT_EQ(registry.get<double>(spec.name), good);
      EXPECT_EQ(registry.set(spec.name, {bad}).reason,
                spec.name + " = [" + adaptarm::detail::format_value(bad) + "]: " + common::violation(spec.constraint, bad));
      EXPECT_EQ(registry.get<double>(spec.name), good) << "a refusal changes nothing";
    }
  });
}

TEST(ParameterTable, EveryEstimatorParameterLoadsIsValidatedAndIsLiveOrNot) {
  std::vector<std::string> walked;
  walk_estimator_table("rbf_smc", &controller::ControllerConfig::rbf_structured, "rbf_structured",
                       [](auto&& visit) { controller::visit_rbf_structured_parameters(visit); }, walked);
  walk_estimator_table("rbf_global", &controller::ControllerConfig::rbf_global, "rbf_global",
                       [](auto&& visit) { controller::visit_rbf_global_parameters(visit); }, walked);
  walk_estimator_table("adaptive_fuzzy", &controller::ControllerConfig::fuzzy, "fuzzy",
                       [](auto&& visit) { controller::visit_fuzzy_parameters(visit); }, walked);
  walk_estimator_table("wavelet", &controller::ControllerConfig::wavelet, "wavelet",
                       [](auto&& visit) { controller::visit_wavelet_parameters(visit); }, walked);
  EXPECT_EQ(walked.size(), 24u + 4u + 4u + 8u);
}

// What the registry lists for each type is the frame's table, the controller's own two, then the
// live entries of the estimator's table, in table order.
TEST(ParameterTable, TheRegistryListsTheLiveEntriesInTableOrder) {
  const std::vector<std::string> frame = {"lambda", "K", "Ks", "phi", "effort_limit", "freeze_adaptation", "reset_weights"};
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
      {"rbf_smc", {"gain_mass", "gain_coriolis", "gain_gravity", "gain_friction", "gain_coulomb", "leakage", "normalisation",
                   "adapt_centres", "centre_rate", "width_rate", "width_min"}},
      {"rbf_global", {"gain", "leakage"}},
      {"adaptive_fuzzy", {"gain", "leakage"}},
      {"wavelet", {"gain", "leakage", "translation_rate", "dilation_rate", "dilation_min"}},
  };
  for (const auto& c : cases) {
    controller::ControllerConfig config;
    config.type = c.first;
    config.frame.lambda = config.frame.K = config.frame.Ks = {1.0};
    std::vector<std::string> names;
    for (const ParameterSpec& spec : controller::make_controller(config, kDof)->parameters().specs()) names.push_back(spec.name);
    std::vector<std::string> expected = frame;
    expected.insert(expected.end(), c.second.begin(), c.second.end());
    EXPECT_EQ(names, expected) << c.first;
  }
}

}  // namespace
}  // namespace adaptarm::config
