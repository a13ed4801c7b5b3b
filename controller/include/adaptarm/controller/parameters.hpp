#pragma once
/// @file
/// Live retuning (SPEC §5 `adaptarm param`, §11): named parameters with sizes and constraints.
/// An update either applies completely or is refused with a reason, leaving everything as it was.
/// Updates are applied between steps (the node calls set_parameter at a step boundary).

#include <string>
#include <string_view>
#include <vector>

namespace adaptarm::control {

/// What values a parameter accepts (besides being finite).
enum class Constraint {
  Positive,     ///< every value > 0
  NonNegative,  ///< every value ≥ 0
  Boolean,      ///< exactly 0 or 1
  Trigger,      ///< any finite value; setting it performs an action (e.g. reset_weights)
};

/// Declares one parameter. `per_joint`: size 1 (broadcast) or n accepted; otherwise size 1.
struct ParameterSpec {
  std::string name;
  Constraint constraint;
  bool per_joint;
};

/// Current value of one parameter (per-joint ones listed with n values).
struct ParameterValue {
  std::string name;
  std::vector<double> values;
};

/// Outcome of set_parameter(): ok, or refused with a human-readable reason naming name and value.
struct ParameterResult {
  bool ok = true;
  std::string reason;
  static ParameterResult accepted() { return {}; }
  static ParameterResult refused(std::string why) { return {false, std::move(why)}; }
  explicit operator bool() const { return ok; }
};

/// Checks `values` against `spec` for an n-joint controller (size, finiteness, constraint).
ParameterResult check_parameter(const ParameterSpec& spec, const std::vector<double>& values,
                                int dof);

/// "[1, 2.5]" for messages.
std::string format_values(const std::vector<double>& values);

}  // namespace adaptarm::control
