#pragma once
/// @file
/// Construction-time checks of the pure libraries (plant, controller): each throws
/// std::invalid_argument "<field> = <value>: <why>", the one format of a bad-input error.
/// Doubles are printed in their shortest exact form (0.1, 1e-07, nan). Not installed.

#include <Eigen/Core>
#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace adaptarm::detail {

inline std::string format_value(double value) {
  char text[32];  // the shortest round-trip form is at most 24 characters
  const std::to_chars_result end = std::to_chars(text, text + sizeof text, value);
  return std::string(text, end.ptr);
}

/// Integers, strings and anything else with an operator<<.
template <typename T>
std::string format_value(const T& value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

template <typename T>
[[noreturn]] void fail(const std::string& field, const T& value, const std::string& why) {
  throw std::invalid_argument(field + " = " + format_value(value) + ": " + why);
}

template <typename T>
void require(bool ok, const std::string& field, const T& value, const std::string& why) {
  if (!ok) fail(field, value, why);
}

inline void require_finite(const std::string& field, double value) {
  if (!std::isfinite(value)) fail(field, value, "must be finite");
}
inline void require_positive(const std::string& field, double value) {
  if (!(std::isfinite(value) && value > 0)) fail(field, value, "must be finite and > 0");
}
inline void require_non_negative(const std::string& field, double value) {
  if (!(std::isfinite(value) && value >= 0)) fail(field, value, "must be finite and >= 0");
}
/// Names the first non-finite coefficient: "<field>[i] = <value>: must be finite".
inline void require_finite(const std::string& field, const Eigen::MatrixXd& values) {
  for (Eigen::Index i = 0; i < values.size(); ++i)
    if (!std::isfinite(values.data()[i]))
      fail(field + "[" + std::to_string(i) + "]", values.data()[i], "must be finite");
}

}  // namespace adaptarm::detail
