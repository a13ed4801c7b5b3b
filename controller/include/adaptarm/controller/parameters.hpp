#pragma once
/// @file
/// Live retuning (SPEC §5 `adaptarm param`, §11): named parameters with sizes and constraints.
/// An update either applies completely or is refused with a reason, leaving everything as it was.
/// Updates are applied between steps (the node calls set_parameter at a step boundary).

#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace adaptarm::controller {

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

/// One table of live parameters (controller, plant, supervisor): each declared once with its spec,
/// how to read it and how to apply it. set() finds, validates and applies — all or nothing.
class ParameterRegistry {
 public:
  using Read = std::function<std::vector<double>()>;
  /// Called with values that passed the spec (per-joint ones with 1 or dof values).
  using Apply = std::function<void(const std::vector<double>&)>;

  /// `owner` names the registry in refusals ("plant"); `dof` sizes per-joint parameters.
  ParameterRegistry(std::string owner, int dof) : owner_(std::move(owner)), dof_(dof) {}
  ParameterRegistry& add(ParameterSpec spec, Read read, Apply apply);

  /// Refusal naming the parameter and value: unknown name, wrong size, non-finite, constraint.
  ParameterResult check(std::string_view name, const std::vector<double>& values) const;
  /// check(), then apply.
  ParameterResult set(std::string_view name, const std::vector<double>& values);
  /// Every parameter's current value, in declaration order.
  std::vector<ParameterValue> values() const;

 private:
  struct Entry {
    ParameterSpec spec;
    Read read;
    Apply apply;
  };
  const Entry* find(std::string_view name) const;

  std::string owner_;
  int dof_;
  std::vector<Entry> entries_;
};

}  // namespace adaptarm::controller
