#pragma once
// Shared construction-time checks: each throws std::invalid_argument "<field> = <value>: <why>".

#include <Eigen/Core>
#include <sstream>
#include <stdexcept>
#include <string>

namespace adaptarm::control::detail {

template <typename T>
[[noreturn]] void fail(const std::string& field, const T& value, const std::string& why) {
  std::ostringstream message;
  message << field << " = " << value << ": " << why;
  throw std::invalid_argument(message.str());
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
inline void require_finite(const std::string& field, const Eigen::MatrixXd& values) {
  for (Eigen::Index i = 0; i < values.size(); ++i)
    if (!std::isfinite(values.data()[i]))
      fail(field + "[" + std::to_string(i) + "]", values.data()[i], "must be finite");
}

}  // namespace adaptarm::control::detail
