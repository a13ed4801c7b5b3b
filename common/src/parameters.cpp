#include "adaptarm/common/parameters.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "adaptarm/detail/validation.hpp"

namespace adaptarm::common {

ParameterType type_of(const ParameterSpec& spec) {
  if (spec.constraint == Constraint::Boolean) return ParameterType::Flag;
  if (spec.constraint == Constraint::Trigger) return ParameterType::Trigger;
  return spec.per_joint ? ParameterType::PerJoint : ParameterType::Number;
}

std::string_view to_string(ParameterType type) {
  switch (type) {
    case ParameterType::Number: return "number";
    case ParameterType::PerJoint: return "per-joint";
    case ParameterType::Flag: return "flag";
    case ParameterType::Trigger: return "trigger";
  }
  return "unknown";
}

std::string format_values(const std::vector<double>& values) {
  std::ostringstream out;
  out << '[';
  for (std::size_t i = 0; i < values.size(); ++i) out << (i ? ", " : "") << values[i];
  out << ']';
  return out.str();
}

bool satisfies(Constraint constraint, double value) {
  if (constraint == Constraint::PositiveOrInfinite && value == std::numeric_limits<double>::infinity()) return true;
  if (!std::isfinite(value)) return false;
  switch (constraint) {
    case Constraint::Positive:
    case Constraint::PositiveOrInfinite: return value > 0;
    case Constraint::NonNegative: return value >= 0;
    case Constraint::Finite: return true;
    case Constraint::Boolean: return value == 0 || value == 1;
    case Constraint::Trigger: return true;
  }
  return false;
}

std::string violation(Constraint constraint, double value) {
  if (satisfies(constraint, value)) return "";
  // -inf under PositiveOrInfinite breaks the sign, not finiteness (+inf is allowed there).
  if (std::isnan(value) || (!std::isfinite(value) && constraint != Constraint::PositiveOrInfinite)) return "must be finite";
  switch (constraint) {
    case Constraint::Positive: return "must be > 0";
    case Constraint::PositiveOrInfinite: return "must be > 0";
    case Constraint::NonNegative: return "must be >= 0";
    case Constraint::Boolean: return "must be 0 or 1";
    case Constraint::Finite:
    case Constraint::Trigger: break;
  }
  return "must be finite";
}

void fail_size(const std::string& field, long size, int dof) {
  detail::fail(field, size, "must equal dof " + std::to_string(dof));
}

void require_valid(const ParameterSpec& spec, const std::string& prefix, double value) {
  const std::string why = violation(spec.constraint, value);
  if (!why.empty()) detail::fail(prefix + spec.name, value, why);
}

namespace {
ParameterResult check_values(const ParameterSpec& spec, const std::vector<double>& values, int dof) {
  const std::string subject = spec.name + " = " + format_values(values);
  const std::string in_units = spec.units.empty() ? "" : " (" + spec.units + ")";  // "must be > 0 (N·m)"
  const bool size_ok = values.size() == 1 || (spec.per_joint && values.size() == static_cast<std::size_t>(dof));
  if (!size_ok)
    return ParameterResult::refused(subject + ": expected " +
                                    (spec.per_joint ? "1 or " + std::to_string(dof) + " values" : std::string("1 value")));
  for (double value : values) {
    const std::string why = violation(spec.constraint, value);
    const bool bound = spec.constraint != Constraint::Boolean && why != "must be finite";  // a sign, in units
    if (!why.empty()) return ParameterResult::refused(subject + ": " + why + (bound ? in_units : ""));
  }
  return ParameterResult::accepted();
}

void require_bound(const std::string& name, Constraint constraint) {
  detail::require(constraint != Constraint::Boolean && constraint != Constraint::Trigger, name + ".constraint",
                  static_cast<int>(constraint), "a number's constraint is Positive, PositiveOrInfinite, NonNegative or Finite");
}
}  // namespace

ParameterRegistry& ParameterRegistry::add(ParameterSpec spec, Read read, Apply apply) {
  detail::require(!spec.name.empty(), "parameter name", "\"\"", "must not be empty");
  detail::require(find(spec.name) == nullptr, "parameter name", spec.name, "declared twice for " + owner_);
  entries_.push_back({std::move(spec), std::move(read), std::move(apply)});
  return *this;
}

ParameterRegistry& ParameterRegistry::add_number(std::string name, Constraint constraint, std::string units,
                                                 std::function<double()> get, std::function<void(double)> set) {
  require_bound(name, constraint);
  return add({std::move(name), constraint, false, std::move(units)}, [get = std::move(get)] { return std::vector<double>{get()}; },
             [set = std::move(set)](const std::vector<double>& v) { set(v.front()); });
}

ParameterRegistry& ParameterRegistry::add_number(std::string name, Constraint constraint, std::string units,
                                                 double& value) {
  return add_number(std::move(name), constraint, std::move(units), [&value] { return value; },
                    [&value](double v) { value = v; });
}

ParameterRegistry& ParameterRegistry::add_per_joint(std::string name, Constraint constraint, std::string units,
                                                    std::function<Eigen::VectorXd()> get,
                                                    std::function<void(const Eigen::VectorXd&)> set) {
  require_bound(name, constraint);
  const int n = dof_;
  return add({std::move(name), constraint, true, std::move(units)},
             [get = std::move(get)] {
               const Eigen::VectorXd v = get();
               return std::vector<double>(v.data(), v.data() + v.size());
             },
             [set = std::move(set), n](const std::vector<double>& v) {
               set(v.size() == 1 ? Eigen::VectorXd::Constant(n, v.front())
                                 : Eigen::Map<const Eigen::VectorXd>(v.data(), n).eval());
             });
}

ParameterRegistry& ParameterRegistry::add_flag(std::string name, std::function<bool()> get,
                                               std::function<void(bool)> set) {
  return add({std::move(name), Constraint::Boolean, false}, [get = std::move(get)] { return std::vector<double>{get() ? 1.0 : 0.0}; },
             [set = std::move(set)](const std::vector<double>& v) { set(v.front() != 0); });
}

ParameterRegistry& ParameterRegistry::add_flag(std::string name, bool& value) {
  return add_flag(std::move(name), [&value] { return value; }, [&value](bool v) { value = v; });
}

ParameterRegistry& ParameterRegistry::add_trigger(std::string name, std::function<void()> action) {
  return add({std::move(name), Constraint::Trigger, false}, [] { return std::vector<double>{0.0}; },
             [action = std::move(action)](const std::vector<double>&) { action(); });
}

const ParameterRegistry::Entry* ParameterRegistry::find(std::string_view name) const {
  for (const Entry& e : entries_) {
    if (e.spec.name == name) return &e;
  }
  return nullptr;
}

const ParameterSpec* ParameterRegistry::spec(std::string_view name) const {
  const Entry* e = find(name);
  return e ? &e->spec : nullptr;
}

std::vector<ParameterSpec> ParameterRegistry::specs() const {
  std::vector<ParameterSpec> out;
  out.reserve(entries_.size());
  for (const Entry& e : entries_) out.push_back(e.spec);
  return out;
}

ParameterResult ParameterRegistry::check(std::string_view name, const std::vector<double>& values) const {
  if (const Entry* e = find(name)) return check_values(e->spec, values, dof_);
  std::string known;
  for (const Entry& e : entries_) known += (known.empty() ? "" : ", ") + e.spec.name;
  return ParameterResult::refused(std::string(name) + " = " + format_values(values) + ": unknown parameter for " +
                                  owner_ + " (it has " + known + ")");
}

ParameterResult ParameterRegistry::set(std::string_view name, const std::vector<double>& values) {
  ParameterResult result = check(name, values);
  if (result) find(name)->apply(values);
  return result;
}

std::vector<ParameterValue> ParameterRegistry::values() const {
  std::vector<ParameterValue> out;
  out.reserve(entries_.size());
  for (const Entry& e : entries_) out.push_back({e.spec.name, e.read(), e.spec.units});
  return out;
}

ParameterResult ParameterRegistry::set_typed(std::string_view name, const std::vector<double>& values,
                                             std::initializer_list<ParameterType> accepted) {
  if (const Entry* e = find(name)) {
    const ParameterType type = type_of(e->spec);
    if (std::find(accepted.begin(), accepted.end(), type) == accepted.end())
      return ParameterResult::refused(std::string(name) + " = " + format_values(values) + ": a " +
                                      std::string(to_string(type)) + " parameter, not a " +
                                      std::string(to_string(*accepted.begin())));
  }
  return set(name, values);
}

std::vector<double> ParameterRegistry::read_typed(std::string_view name, ParameterType type) const {
  const Entry* e = find(name);
  if (!e) detail::fail("parameter name", std::string(name), "unknown parameter for " + owner_);
  if (type_of(e->spec) != type)
    detail::fail(std::string(name), std::string(to_string(type_of(e->spec))),
                 "is read as its own type, not as " + std::string(to_string(type)));
  return e->read();
}

}  // namespace adaptarm::common
