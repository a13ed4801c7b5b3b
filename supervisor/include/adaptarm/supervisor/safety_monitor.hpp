#pragma once
// The supervisor's safety monitor (SPEC §8, §11): checks every joint state and tracking error
// against limits and says which limit, which joint and which value broke it. Pure; no I/O.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "adaptarm/common/parameters.hpp"

namespace adaptarm::supervisor {

/// Per-joint limits, each of size n; +inf (or −inf for position_min) disables one.
struct SafetyLimits {
  Eigen::VectorXd torque;          ///< |τ_i| ≤ torque_i [N·m] (applied torque, as measured)
  Eigen::VectorXd position_min;    ///< q_i ≥ position_min_i [rad]
  Eigen::VectorXd position_max;    ///< q_i ≤ position_max_i [rad]
  Eigen::VectorXd velocity;        ///< |q̇_i| ≤ velocity_i [rad/s]
  Eigen::VectorXd tracking_error;  ///< |e_i| ≤ tracking_error_i [rad]

  static SafetyLimits unbounded(int dof);
};

/// The limits' parameter table (adaptarm/common/parameters.hpp): `visit(spec, &SafetyLimits::m)`
/// per live limit, in the order `adaptarm param` lists them. +inf disables a limit, so each is
/// PositiveOrInfinite. The validation (SafetyMonitor) and the live registry walk it.
template <class Visit>
void visit_limit_parameters(Visit&& visit) {
  using common::Constraint;
  using common::per_joint;
  visit(per_joint("torque_limit", Constraint::PositiveOrInfinite, "N·m"), &SafetyLimits::torque);
  visit(per_joint("velocity_limit", Constraint::PositiveOrInfinite, "rad/s"), &SafetyLimits::velocity);
  visit(per_joint("tracking_error_limit", Constraint::PositiveOrInfinite, "rad"), &SafetyLimits::tracking_error);
}

struct SafetyBreach {
  /// Operator: a manual e-stop (`adaptarm param set supervisor estop 1`), no measurement broke a limit.
  /// UncheckedStates / UncheckedTracking: the monitor itself failed — that many joint states
  /// (controller statuses) arrived while its queue was full and were never checked.
  enum class Limit { Torque, PositionMin, PositionMax, Velocity, TrackingError, NonFinite, Operator, UncheckedStates,
                     UncheckedTracking };
  Limit limit;
  int joint;     ///< 0-based; -1: not about one joint (wrong-size state, operator, unchecked)
  double value;  ///< the offending measurement (unchecked: how many samples)
  double bound;  ///< the limit it crossed (unchecked: the queue's capacity)
  /// e.g. "velocity limit on joint 2: |q̇| = 3.2 rad/s > 3 rad/s"
  std::string describe() const;
  /// A manual e-stop (the supervisor's `estop` parameter set to 1).
  static SafetyBreach operator_request();
  /// `count` samples of `limit`'s topic (UncheckedStates: joint_state, UncheckedTracking:
  /// controller_status) refused by the monitor's full queue of `capacity`.
  static SafetyBreach unchecked(Limit limit, std::uint64_t count, std::size_t capacity);
};

std::string to_string(SafetyBreach::Limit limit);

class SafetyMonitor {
 public:
  /// Throws std::invalid_argument naming the limit, the joint and the value if sizes differ, a
  /// limit of visit_limit_parameters breaks its constraint, or position_min ≥ position_max.
  explicit SafetyMonitor(SafetyLimits limits);

  int dof() const { return static_cast<int>(limits_.torque.size()); }
  const SafetyLimits& limits() const { return limits_; }

  /// Views of a joint vector: an Eigen vector, or a Map over a received sample's buffer (no copy).
  using Joints = Eigen::Ref<const Eigen::VectorXd>;
  /// First breach of the state (position, velocity, applied torque, NaN), if any.
  std::optional<SafetyBreach> check_state(const Joints& q, const Joints& qd, const Joints& tau) const;
  /// First breach of the tracking error, if any.
  std::optional<SafetyBreach> check_tracking(const Joints& error) const;

 private:
  SafetyLimits limits_;
};

}  // namespace adaptarm::supervisor
