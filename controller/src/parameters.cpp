#include "adaptarm/controller/parameters.hpp"

#include <cmath>
#include <sstream>

namespace adaptarm::controller {

std::string format_values(const std::vector<double>& values) {
  std::ostringstream out;
  out << '[';
  for (std::size_t i = 0; i < values.size(); ++i) out << (i ? ", " : "") << values[i];
  out << ']';
  return out.str();
}

ParameterResult check_parameter(const ParameterSpec& spec, const std::vector<double>& values,
                                int dof) {
  const std::string subject = spec.name + " = " + format_values(values);
  const bool size_ok = values.size() == 1 || (spec.per_joint && values.size() == static_cast<std::size_t>(dof));
  if (!size_ok)
    return ParameterResult::refused(subject + ": expected " +
                                    (spec.per_joint ? "1 or " + std::to_string(dof) + " values" : std::string("1 value")));
  for (double value : values) {
    if (!std::isfinite(value)) return ParameterResult::refused(subject + ": values must be finite");
    switch (spec.constraint) {
      case Constraint::Positive:
        if (!(value > 0)) return ParameterResult::refused(subject + ": must be > 0");
        break;
      case Constraint::NonNegative:
        if (!(value >= 0)) return ParameterResult::refused(subject + ": must be >= 0");
        break;
      case Constraint::Boolean:
        if (value != 0 && value != 1) return ParameterResult::refused(subject + ": must be 0 or 1");
        break;
      case Constraint::Trigger: break;
    }
  }
  return ParameterResult::accepted();
}

ParameterRegistry& ParameterRegistry::add(ParameterSpec spec, Read read, Apply apply) {
  entries_.push_back({std::move(spec), std::move(read), std::move(apply)});
  return *this;
}

const ParameterRegistry::Entry* ParameterRegistry::find(std::string_view name) const {
  for (const Entry& e : entries_) {
    if (e.spec.name == name) return &e;
  }
  return nullptr;
}

ParameterResult ParameterRegistry::check(std::string_view name, const std::vector<double>& values) const {
  if (const Entry* e = find(name)) return check_parameter(e->spec, values, dof_);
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
  for (const Entry& e : entries_) out.push_back({e.spec.name, e.read()});
  return out;
}

}  // namespace adaptarm::controller
