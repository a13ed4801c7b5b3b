// The one live-parameter registry (controller, arm node, supervisor): typed declarations, the
// wire form (lists of doubles), refusals that name the parameter and the value and change nothing.
#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

#include "adaptarm/common/parameters.hpp"
#include "adaptarm/controller/controller.hpp"

using namespace adaptarm::controller;
using namespace adaptarm::common;

namespace {

// A 2-joint owner with one parameter of each type; `applied` counts the setter calls.
struct Owner {
  double damping = 2.0;
  Eigen::VectorXd limit = Eigen::Vector2d(10, 20);
  bool hold = false;
  int resets = 0;
  int applied = 0;
  ParameterRegistry registry{"owner", 2};

  Owner() {
    registry
        .add_number("damping", Constraint::Positive, "N·m·s/rad", [this] { return damping; },
                    [this](double v) { damping = v, ++applied; })
        .add_per_joint("limit", Constraint::NonNegative, "N·m", [this] { return limit; },
                       [this](const Eigen::VectorXd& v) { limit = v, ++applied; })
        .add_flag("hold", [this] { return hold; }, [this](bool v) { hold = v, ++applied; })
        .add_trigger("reset", [this] { ++resets, ++applied; });
  }
};

}  // namespace

TEST(ParameterRegistry, TypedSetThenGetRoundTrips) {
  Owner o;
  EXPECT_TRUE(o.registry.set_as("damping", 3.5));
  EXPECT_EQ(o.registry.get<double>("damping"), 3.5);
  EXPECT_EQ(o.damping, 3.5);

  EXPECT_TRUE(o.registry.set_as("limit", Eigen::Vector2d(1.5, 0)));
  EXPECT_EQ(o.registry.get<Eigen::VectorXd>("limit"), Eigen::Vector2d(1.5, 0));

  EXPECT_TRUE(o.registry.set_as("hold", true));
  EXPECT_TRUE(o.registry.get<bool>("hold"));
  EXPECT_TRUE(o.registry.set_as("hold", false));
  EXPECT_FALSE(o.registry.get<bool>("hold"));

  EXPECT_TRUE(o.registry.set_as("reset", 1.0));
  EXPECT_EQ(o.resets, 1);
}

TEST(ParameterRegistry, WireFormBroadcastsOneValueAndListsEveryParameterInOrder) {
  Owner o;
  EXPECT_TRUE(o.registry.set("limit", {7}));
  EXPECT_EQ(o.limit, Eigen::Vector2d(7, 7));
  EXPECT_TRUE(o.registry.set("hold", {1}));
  EXPECT_TRUE(o.hold);
  const auto values = o.registry.values();
  ASSERT_EQ(values.size(), 4u);
  EXPECT_EQ(values[0].name, "damping");
  EXPECT_EQ(values[0].values, std::vector<double>{2.0});
  EXPECT_EQ(values[1].values, (std::vector<double>{7, 7}));
  EXPECT_EQ(values[2].values, std::vector<double>{1});
  EXPECT_EQ(values[3].values, std::vector<double>{0}) << "a trigger reads as 0";
  EXPECT_EQ(values[0].units, "N·m·s/rad") << "each value carries its declared units";
  EXPECT_EQ(values[1].units, "N·m");
  EXPECT_EQ(values[2].units, "") << "a flag has none";
  ASSERT_NE(o.registry.spec("limit"), nullptr);
  EXPECT_EQ(o.registry.spec("limit")->units, "N·m");
  EXPECT_EQ(type_of(*o.registry.spec("limit")), ParameterType::PerJoint);
  EXPECT_EQ(o.registry.spec("nothing"), nullptr);
}

TEST(ParameterRegistry, RefusalNamesTheFieldAndTheValueAndChangesNothing) {
  Owner o;
  const auto before = o.registry.values();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    std::string name;
    std::vector<double> values;
    std::string reason;  // the whole message: field, value, why (a bound with its units)
  };
  const Case cases[] = {
      {"damping", {-1}, "damping = [-1]: must be > 0 (N·m·s/rad)"},
      {"damping", {0}, "damping = [0]: must be > 0 (N·m·s/rad)"},
      {"damping", {1, 2}, "damping = [1, 2]: expected 1 value"},
      {"damping", {nan}, "damping = [nan]: must be finite"},
      {"limit", {1, -0.5}, "limit = [1, -0.5]: must be >= 0 (N·m)"},
      {"limit", {1, 2, 3}, "limit = [1, 2, 3]: expected 1 or 2 values"},
      {"limit", {}, "limit = []: expected 1 or 2 values"},
      {"hold", {0.5}, "hold = [0.5]: must be 0 or 1"},
      {"reset", {std::numeric_limits<double>::infinity()}, "reset = [inf]: must be finite"},
      {"grip", {1}, "grip = [1]: unknown parameter for owner (it has damping, limit, hold, reset)"},
  };
  for (const auto& c : cases) {
    const ParameterResult checked = o.registry.check(c.name, c.values);
    const ParameterResult result = o.registry.set(c.name, c.values);
    EXPECT_FALSE(result) << c.name;
    EXPECT_EQ(result.reason, c.reason);
    EXPECT_EQ(checked.reason, result.reason) << "check() refuses as set() does";
  }
  EXPECT_EQ(o.applied, 0) << "no setter ran";
  const auto after = o.registry.values();
  ASSERT_EQ(after.size(), before.size());
  for (std::size_t i = 0; i < after.size(); ++i) EXPECT_EQ(after[i].values, before[i].values) << after[i].name;
}

TEST(ParameterRegistry, TypedSetOfTheWrongTypeIsRefusedAndTypedGetThrows) {
  Owner o;
  const ParameterResult as_flag = o.registry.set_as("damping", true);
  EXPECT_FALSE(as_flag);
  EXPECT_EQ(as_flag.reason, "damping = [1]: a number parameter, not a flag");
  const ParameterResult as_number = o.registry.set_as("limit", 4.0);
  EXPECT_FALSE(as_number);
  EXPECT_EQ(as_number.reason, "limit = [4]: a per-joint parameter, not a number");
  EXPECT_FALSE(o.registry.set_as("damping", -2.0)) << "the typed set validates as the wire form";
  EXPECT_EQ(o.applied, 0);
  EXPECT_EQ(o.damping, 2.0);

  EXPECT_THROW((void)o.registry.get<bool>("damping"), std::invalid_argument);
  EXPECT_THROW((void)o.registry.get<double>("limit"), std::invalid_argument);
  try {
    (void)o.registry.get<double>("grip");
    FAIL() << "an unknown name is not read";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "parameter name = grip: unknown parameter for owner");
  }
}

TEST(ParameterRegistry, ADeclarationIsMadeOnce) {
  Owner o;
  double other = 1;
  try {
    o.registry.add_number("damping", Constraint::Positive, "", other);
    FAIL() << "a second damping was declared";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "parameter name = damping: declared twice for owner");
  }
  EXPECT_THROW(o.registry.add_number("flaggy", Constraint::Boolean, "", other), std::invalid_argument)
      << "a number is bounded, a flag is declared with add_flag";
  EXPECT_EQ(o.registry.values().size(), 4u);
}

// The controller's gains are typed entries of the same registry: read back as what the frame uses.
TEST(ParameterRegistry, ControllerGainsAreTypedEntries) {
  ControllerConfig config;
  config.type = "pd_robust";
  config.frame.lambda = {5.0};
  config.frame.K = {20.0};
  config.frame.Ks = {1.0};
  auto controller = make_controller(config, 2);
  ParameterRegistry& parameters = controller->parameters();
  EXPECT_EQ(parameters.owner(), "controller pd_robust");
  EXPECT_TRUE(parameters.set_as("K", Eigen::Vector2d(30, 40)));
  EXPECT_EQ(controller->frame().gains().K, Eigen::Vector2d(30, 40));
  EXPECT_EQ(parameters.get<Eigen::VectorXd>("K"), Eigen::Vector2d(30, 40));
  EXPECT_TRUE(parameters.set_as("phi", 0.02));
  EXPECT_EQ(controller->frame().gains().phi, 0.02);
  EXPECT_TRUE(parameters.set_as("freeze_adaptation", true));
  EXPECT_TRUE(controller->adaptation_frozen());
  const ParameterResult refused = parameters.set("lambda", {-3});
  EXPECT_EQ(refused.reason, "lambda = [-3]: must be > 0 (1/s)");
  const std::vector<std::string> expected = {"lambda", "K", "Ks", "phi", "effort_limit", "freeze_adaptation",
                                             "reset_weights"};
  std::vector<std::string> names;
  for (const auto& spec : parameters.specs()) names.push_back(spec.name);
  EXPECT_EQ(names, expected) << "pd_robust has the frame's parameters only";
  EXPECT_EQ(parameters.spec("K")->units, "N·m·s/rad");
}
