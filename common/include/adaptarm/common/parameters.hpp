#pragma once
/// @file
/// Parameters declared once (SPEC §5 `adaptarm param`, §11).
///
/// A target's tunable values are one *table*: a visitor function `visit_<x>_parameters(object,
/// visit)` calling `visit(spec, object.member)` once per parameter, in declaration order, with
/// its ParameterSpec {name, constraint, per joint, units}; the default is the member's initial
/// value in the struct. The YAML loader, the construction-time validation and the live registry
/// all walk that one table, so they cannot disagree on a name, a constraint or a unit.
///
/// The live registry: named, typed parameters of the controller (frame and estimator gains), the
/// arm node and the supervisor. An update either applies completely or is refused with a reason
/// naming the parameter and the value, leaving everything as it was; the owner applies updates
/// between steps. Pure: no I/O, no transport. A node adapts a registry to the wire
/// (nodes::ParameterChannel carries values() in every answer); values travel as lists of
/// doubles, the typed get/set convert at the edge.

#include <Eigen/Core>
#include <functional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace adaptarm::common {

/// What values a parameter accepts (finite ones, but for PositiveOrInfinite's +inf). Boolean and
/// Trigger also fix the type.
enum class Constraint {
  Positive,            ///< every value > 0
  PositiveOrInfinite,  ///< every value > 0, +inf = no limit (effort and safety limits)
  NonNegative,         ///< every value ≥ 0
  Finite,              ///< any finite value (an initial weight)
  Boolean,             ///< exactly 0 or 1 (a flag)
  Trigger,             ///< any finite value; setting it performs an action (e.g. reset_weights)
};

/// Declares one parameter. `per_joint`: size 1 (broadcast) or n accepted; otherwise size 1.
struct ParameterSpec {
  std::string name;
  Constraint constraint;
  bool per_joint;
  std::string units = "";  ///< of the value ("N·m", "s"); empty for flags, triggers, pure numbers
  /// A table entry the registry exposes; false: set by the YAML and validated at construction
  /// only (a structural choice, a bound of the basis, an initial value).
  bool live = true;
  /// What it does, one sentence for help texts (the `adaptarm plant` flags); may be empty.
  std::string description = "";
};

/// The C++ type a parameter is read and set as: number (double), per_joint (Eigen::VectorXd of
/// size n), flag (bool), trigger (no value: setting it acts).
enum class ParameterType { Number, PerJoint, Flag, Trigger };
ParameterType type_of(const ParameterSpec& spec);
std::string_view to_string(ParameterType type);

/// Current value of one parameter (per-joint ones listed with n values), with its spec's units.
struct ParameterValue {
  std::string name;
  std::vector<double> values;
  std::string units = "";
};

/// Outcome of a set: ok, or refused with a human-readable reason naming name and value.
struct ParameterResult {
  bool ok = true;
  std::string reason;
  static ParameterResult accepted() { return {}; }
  static ParameterResult refused(std::string why) { return {false, std::move(why)}; }
  explicit operator bool() const { return ok; }
};

/// "[1, 2.5]" for messages.
std::string format_values(const std::vector<double>& values);

/// Whether one value meets `constraint`: the one test every surface (YAML, validation, live set)
/// applies. NaN never does; +inf only under PositiveOrInfinite.
bool satisfies(Constraint constraint, double value);
/// Why `value` does not satisfy `constraint` ("values must be finite", "must be > 0",
/// "must be >= 0", "must be 0 or 1"); empty when it does.
std::string violation(Constraint constraint, double value);

/// Throws std::invalid_argument "<field> = <size>: must equal dof <dof>".
[[noreturn]] void fail_size(const std::string& field, long size, int dof);
/// The validation half of a table walk: throws std::invalid_argument "<prefix><name> = <value>:
/// <violation>" when `value` does not satisfy spec.constraint.
void require_valid(const ParameterSpec& spec, const std::string& prefix, double value);
/// A per-joint value (size() and operator[]: Eigen or std vector) of size `dof`, element by
/// element: "<prefix><name>[i] = <value>: <violation>", "<prefix><name>.size = <n>: ...".
template <class Vector>
void require_valid(const ParameterSpec& spec, const std::string& prefix, const Vector& values, int dof) {
  const std::string field = prefix + spec.name;
  if (static_cast<int>(values.size()) != dof) fail_size(field + ".size", static_cast<long>(values.size()), dof);
  for (int i = 0; i < dof; ++i)
    require_valid(ParameterSpec{field + "[" + std::to_string(i) + "]", spec.constraint, false}, "", values[i]);
}
/// So that one call validates any member a table visits: a number (dof unused), a flag (any
/// bool is valid), a per-joint vector.
inline void require_valid(const ParameterSpec& spec, const std::string& prefix, double value, int /*dof*/) {
  require_valid(spec, prefix, value);
}
inline void require_valid(const ParameterSpec& /*spec*/, const std::string& /*prefix*/, bool /*value*/, int /*dof*/) {}

/// Table shorthands: `per_joint("K", Constraint::Positive, "N·m·s/rad")`.
inline ParameterSpec number(std::string name, Constraint constraint, std::string units = "",
                            std::string description = "") {
  return {std::move(name), constraint, false, std::move(units), true, std::move(description)};
}
inline ParameterSpec per_joint(std::string name, Constraint constraint, std::string units = "",
                               std::string description = "") {
  return {std::move(name), constraint, true, std::move(units), true, std::move(description)};
}
inline ParameterSpec flag(std::string name, std::string description = "") {
  return {std::move(name), Constraint::Boolean, false, "", true, std::move(description)};
}
/// `spec` as a table entry that is not tuned live.
inline ParameterSpec at_construction(ParameterSpec spec) {
  spec.live = false;
  return spec;
}

/// One table of live parameters: each declared once with its spec, how to read it and how to
/// apply it. set() finds, validates and applies — all or nothing. Entries are bound to their
/// owner (they capture it): an owner holding a registry is neither copied nor moved.
class ParameterRegistry {
 public:
  using Read = std::function<std::vector<double>()>;
  /// Called with values that passed the spec (per-joint ones with 1 or dof values).
  using Apply = std::function<void(const std::vector<double>&)>;

  /// `owner` names the registry in refusals ("plant"); `dof` sizes per-joint parameters.
  ParameterRegistry(std::string owner, int dof) : owner_(std::move(owner)), dof_(dof) {}

  // Declarations, one per type. Throws std::invalid_argument on a name declared twice or empty.
  /// A number (size 1), constraint Positive or NonNegative.
  ParameterRegistry& add_number(std::string name, Constraint constraint, std::string units,
                                std::function<double()> get, std::function<void(double)> set);
  /// A number that is the variable `value` (which must outlive the registry).
  ParameterRegistry& add_number(std::string name, Constraint constraint, std::string units, double& value);
  /// n values, or 1 broadcast to all joints: `set` always receives size n.
  ParameterRegistry& add_per_joint(std::string name, Constraint constraint, std::string units,
                                   std::function<Eigen::VectorXd()> get,
                                   std::function<void(const Eigen::VectorXd&)> set);
  /// 0 or 1 on the wire.
  ParameterRegistry& add_flag(std::string name, std::function<bool()> get, std::function<void(bool)> set);
  /// A flag that is the variable `value` (which must outlive the registry).
  ParameterRegistry& add_flag(std::string name, bool& value);
  /// Reads as 0; any finite value performs `action`.
  ParameterRegistry& add_trigger(std::string name, std::function<void()> action);

  int dof() const { return dof_; }
  const std::string& owner() const { return owner_; }
  /// nullptr for an unknown name.
  const ParameterSpec* spec(std::string_view name) const;
  /// Every spec, in declaration order.
  std::vector<ParameterSpec> specs() const;

  /// Refusal naming the parameter and value: unknown name, wrong size, non-finite, constraint.
  ParameterResult check(std::string_view name, const std::vector<double>& values) const;
  /// check(), then apply.
  ParameterResult set(std::string_view name, const std::vector<double>& values);
  /// Every parameter's current value, in declaration order.
  std::vector<ParameterValue> values() const;

  /// Typed set: T is double (a number or a trigger), bool (a flag) or an Eigen vector (per joint,
  /// size n). A T that is not the parameter's type is refused like a bad value.
  template <typename T>
  ParameterResult set_as(std::string_view name, const T& value) {
    if constexpr (std::is_same_v<T, bool>) {
      return set_typed(name, {value ? 1.0 : 0.0}, {ParameterType::Flag});
    } else if constexpr (std::is_arithmetic_v<T>) {
      return set_typed(name, {static_cast<double>(value)}, {ParameterType::Number, ParameterType::Trigger});
    } else {
      const Eigen::VectorXd v = value;
      return set_typed(name, {v.data(), v.data() + v.size()}, {ParameterType::PerJoint});
    }
  }
  /// Typed get: T as for set_as (a per-joint one as Eigen::VectorXd of size n). Throws
  /// std::invalid_argument for an unknown name or a T that is not the parameter's type.
  template <typename T>
  T get(std::string_view name) const {
    if constexpr (std::is_same_v<T, bool>) {
      return read_typed(name, ParameterType::Flag).front() != 0;
    } else if constexpr (std::is_same_v<T, double>) {
      return read_typed(name, ParameterType::Number).front();
    } else {
      static_assert(std::is_same_v<T, Eigen::VectorXd>, "get<T>: T is double, bool or Eigen::VectorXd");
      const std::vector<double> v = read_typed(name, ParameterType::PerJoint);
      return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
    }
  }

 private:
  struct Entry {
    ParameterSpec spec;
    Read read;
    Apply apply;
  };
  /// Every typed declaration ends here, in the wire form (values as a list of doubles).
  ParameterRegistry& add(ParameterSpec spec, Read read, Apply apply);
  const Entry* find(std::string_view name) const;
  ParameterResult set_typed(std::string_view name, const std::vector<double>& values,
                            std::initializer_list<ParameterType> accepted);
  std::vector<double> read_typed(std::string_view name, ParameterType type) const;

  std::string owner_;
  int dof_;
  std::vector<Entry> entries_;
};

}  // namespace adaptarm::common
