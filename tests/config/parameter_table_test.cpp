// Every parameter of a table is read the same way by the three surfaces that walk it: the YAML
// loader, the construction-time validation and the live registry (adaptarm/common/parameters.hpp).
// Each declared frame parameter is loaded from YAML, set live, refused by all three for the same
// bad value, and carries its units; +inf is accepted by all three or by none.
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

// Loads `type: pd_robust` with frame.<name>: <value>; the error message if it is refused.
std::variant<controller::ControllerConfig, std::string> load_frame_value(const std::string& name, double value) {
  static int counter = 0;
  const auto path = std::filesystem::temp_directory_path() /
                    ("adaptarm_param_table_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + ".yaml");
  std::ofstream(path) << "type: pd_robust\nframe:\n  " << name << ": " << yaml_number(value) << "\n";
  std::variant<controller::ControllerConfig, std::string> out;
  try {
    out = load_controller_config(path.string(), kDof);
  } catch (const ConfigError& e) {
    out = std::string(e.what());
  }
  std::filesystem::remove(path);
  return out;
}

// The member a table entry names, as the registry's list of values.
template <class Member>
std::vector<double> as_values(const Member& m) {
  if constexpr (std::is_same_v<Member, double>) {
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

TEST(ParameterTable, EveryFrameParameterLoadsSetsRefusesAndHasItsUnits) {
  std::vector<std::string> walked;
  controller::visit_frame_parameters<FrameGains>([&](const ParameterSpec& spec, auto member) {
    walked.push_back(spec.name);
    SCOPED_TRACE(spec.name);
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
  });
  EXPECT_EQ(walked, (std::vector<std::string>{"lambda", "K", "Ks", "phi", "effort_limit"}));
}

// The default of every entry is the struct's initial value, and it satisfies the entry's
// constraint (an empty per-joint default is derived from the arm: resolve_for_arm).
TEST(ParameterTable, FrameDefaultsSatisfyTheirConstraints) {
  const FrameConfig defaults;
  controller::visit_frame_parameters<FrameConfig>([&](const ParameterSpec& spec, auto member) {
    for (double v : as_values(defaults.*member)) EXPECT_TRUE(common::satisfies(spec.constraint, v)) << spec.name << " = " << v;
  });
}

}  // namespace
}  // namespace adaptarm::config
