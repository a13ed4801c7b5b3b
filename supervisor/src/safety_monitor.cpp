#include "adaptarm/supervisor/safety_monitor.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace adaptarm::supervisor {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// position_min/max: any number but NaN (−inf/+inf: no limit that way).
void check_position_limits(const Eigen::VectorXd& v, int n, const char* name) {
  const std::string field = std::string("SafetyLimits.") + name;
  if (v.size() != n) common::fail_size(field + ".size", static_cast<long>(v.size()), n);
  for (int i = 0; i < n; ++i) {
    if (std::isnan(v[i])) throw std::invalid_argument(field + "[" + std::to_string(i) + "] = nan: must be a number or ±inf");
  }
}

const char* unit(SafetyBreach::Limit l) {
  switch (l) {
    case SafetyBreach::Limit::Torque: return "N·m";
    case SafetyBreach::Limit::Velocity: return "rad/s";
    default: return "rad";
  }
}

}  // namespace

SafetyLimits SafetyLimits::unbounded(int dof) {
  SafetyLimits l;
  l.torque = l.position_max = l.velocity = l.tracking_error = Eigen::VectorXd::Constant(dof, kInf);
  l.position_min = Eigen::VectorXd::Constant(dof, -kInf);
  return l;
}

std::string to_string(SafetyBreach::Limit limit) {
  switch (limit) {
    case SafetyBreach::Limit::Torque: return "torque";
    case SafetyBreach::Limit::PositionMin: return "position_min";
    case SafetyBreach::Limit::PositionMax: return "position_max";
    case SafetyBreach::Limit::Velocity: return "velocity";
    case SafetyBreach::Limit::TrackingError: return "tracking_error";
    case SafetyBreach::Limit::NonFinite: return "non_finite";
    case SafetyBreach::Limit::Operator: return "operator";
    case SafetyBreach::Limit::UncheckedStates: return "unchecked_states";
    case SafetyBreach::Limit::UncheckedTracking: return "unchecked_tracking";
  }
  return "?";
}

std::string SafetyBreach::describe() const {
  char buf[200];
  const char* what = limit == Limit::Torque ? "|τ|" : limit == Limit::Velocity ? "|q̇|"
                     : limit == Limit::TrackingError ? "|e|" : "q";
  const char* cmp = limit == Limit::PositionMin ? "<" : ">";
  if (limit == Limit::Operator) return "operator e-stop (estop parameter set to 1)";
  if (limit == Limit::UncheckedStates || limit == Limit::UncheckedTracking) {
    std::snprintf(buf, sizeof buf, "safety monitor overflow: %.0f %s never checked (its queue of %.0f was full)", value,
                  limit == Limit::UncheckedStates ? "joint_state samples" : "controller_status samples (tracking error)",
                  bound);
    return buf;
  }
  if (limit == Limit::NonFinite && joint < 0) {
    std::snprintf(buf, sizeof buf, "wrong-size state: %g values for %g joints", value, bound);
  } else if (limit == Limit::NonFinite) {
    std::snprintf(buf, sizeof buf, "non-finite state on joint %d: %g", joint + 1, value);
  } else {
    std::snprintf(buf, sizeof buf, "%s limit on joint %d: %s = %.6g %s %s %.6g %s", to_string(limit).c_str(),
                  joint + 1, what, value, unit(limit), cmp, bound, unit(limit));
  }
  return buf;
}

SafetyBreach SafetyBreach::operator_request() { return SafetyBreach{Limit::Operator, -1, 0, 0}; }

SafetyBreach SafetyBreach::unchecked(Limit limit, std::uint64_t count, std::size_t capacity) {
  return SafetyBreach{limit, -1, static_cast<double>(count), static_cast<double>(capacity)};
}

SafetyMonitor::SafetyMonitor(SafetyLimits limits) : limits_(std::move(limits)) {
  const int n = static_cast<int>(limits_.torque.size());
  if (n < 1) throw std::invalid_argument("SafetyLimits.torque: expected at least one joint");
  visit_limit_parameters([&](const common::ParameterSpec& spec, Eigen::VectorXd SafetyLimits::*which) {
    common::require_valid(spec, "", limits_.*which, n);
  });
  check_position_limits(limits_.position_min, n, "position_min");
  check_position_limits(limits_.position_max, n, "position_max");
  for (int i = 0; i < n; ++i) {
    if (!(limits_.position_min[i] < limits_.position_max[i])) {
      throw std::invalid_argument("SafetyLimits.position_min[" + std::to_string(i) + "]: expected < position_max, got " +
                                  std::to_string(limits_.position_min[i]));
    }
  }
}

std::optional<SafetyBreach> SafetyMonitor::check_state(const Joints& q, const Joints& qd, const Joints& tau) const {
  const int n = dof();
  if (q.size() != n || qd.size() != n || tau.size() != n) {
    return SafetyBreach{SafetyBreach::Limit::NonFinite, -1, static_cast<double>(q.size()), static_cast<double>(n)};
  }
  using L = SafetyBreach::Limit;
  for (int i = 0; i < n; ++i) {
    for (double v : {q[i], qd[i], tau[i]}) {
      if (!std::isfinite(v)) return SafetyBreach{L::NonFinite, i, v, 0};
    }
    if (q[i] < limits_.position_min[i]) return SafetyBreach{L::PositionMin, i, q[i], limits_.position_min[i]};
    if (q[i] > limits_.position_max[i]) return SafetyBreach{L::PositionMax, i, q[i], limits_.position_max[i]};
    if (std::abs(qd[i]) > limits_.velocity[i]) return SafetyBreach{L::Velocity, i, std::abs(qd[i]), limits_.velocity[i]};
    if (std::abs(tau[i]) > limits_.torque[i]) return SafetyBreach{L::Torque, i, std::abs(tau[i]), limits_.torque[i]};
  }
  return std::nullopt;
}

std::optional<SafetyBreach> SafetyMonitor::check_tracking(const Joints& error) const {
  for (int i = 0; i < std::min<int>(dof(), static_cast<int>(error.size())); ++i) {
    if (!std::isfinite(error[i])) return SafetyBreach{SafetyBreach::Limit::NonFinite, i, error[i], 0};
    if (std::abs(error[i]) > limits_.tracking_error[i]) {
      return SafetyBreach{SafetyBreach::Limit::TrackingError, i, std::abs(error[i]), limits_.tracking_error[i]};
    }
  }
  return std::nullopt;
}

}  // namespace adaptarm::supervisor
