#pragma once
// Construction-time validation shared by the plant sources (not installed).
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace adaptarm::plant::detail {

inline std::string format_value(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}

/// Throws std::invalid_argument "<field> = <value>: <requirement>" unless `ok`.
inline void require(bool ok, const std::string& field, double value, const char* requirement) {
  if (!ok) {
    throw std::invalid_argument(field + " = " + format_value(value) + ": " + requirement);
  }
}

inline void require_finite_nonnegative(const std::string& field, double value) {
  require(std::isfinite(value) && value >= 0, field, value, "must be finite and >= 0");
}

inline void require_finite_positive(const std::string& field, double value) {
  require(std::isfinite(value) && value > 0, field, value, "must be finite and > 0");
}

}  // namespace adaptarm::plant::detail
