#pragma once
/// @file
/// Desired joint trajectories q_d(t) with analytic first and second derivatives (SPEC §2.4).
/// Units: q [rad], q̇ [rad/s], q̈ [rad/s²], t [s].

#include <Eigen/Core>
#include <vector>

namespace adaptarm::controller {

/// Desired position, velocity and acceleration at one instant, each of size n.
struct Reference {
  Eigen::VectorXd q;    ///< q_d [rad]
  Eigen::VectorXd qd;   ///< q̇_d [rad/s]
  Eigen::VectorXd qdd;  ///< q̈_d [rad/s²]

  Reference() = default;
  /// All three zero vectors of size `dof`.
  explicit Reference(int dof);
};

/// A joint-space reference. evaluate() resizes `out` to dof() (a no-op, hence allocation-free,
/// when it already has that size).
class Trajectory {
 public:
  virtual ~Trajectory() = default;
  virtual int dof() const = 0;
  virtual void evaluate(double t, Reference& out) const = 0;
};

/// q_d,i(t) = offset_i + amplitude_i sin(omega_i t + phase_i). The paper: amplitude 0.5, omega 1,
/// phase 0, offset 0 on both joints.
class SineTrajectory final : public Trajectory {
 public:
  /// All four vectors of the same size n ≥ 1, finite; omega [rad/s], phase [rad].
  /// Throws std::invalid_argument naming the field otherwise.
  SineTrajectory(Eigen::VectorXd amplitude, Eigen::VectorXd omega, Eigen::VectorXd phase,
                 Eigen::VectorXd offset);
  /// The paper's reference 0.5 sin t on each of `dof` joints.
  static SineTrajectory paper(int dof);

  int dof() const override { return static_cast<int>(amplitude_.size()); }
  void evaluate(double t, Reference& out) const override;

 private:
  Eigen::VectorXd amplitude_, omega_, phase_, offset_;
};

/// Rest-to-rest minimum-jerk segments through waypoints: on segment k of duration T,
/// q = w_k + (w_{k+1} − w_k)(10τ³ − 15τ⁴ + 6τ⁵), τ = (t − t_k)/T. Holds the first waypoint for
/// t < 0 and the last one after the end (zero velocity and acceleration there).
class MinimumJerkTrajectory final : public Trajectory {
 public:
  /// `waypoints`: at least 2, all of the same size n ≥ 1, finite; `durations` [s]: one per
  /// segment (waypoints.size() − 1), each finite and > 0. Throws std::invalid_argument.
  MinimumJerkTrajectory(std::vector<Eigen::VectorXd> waypoints, std::vector<double> durations);

  int dof() const override { return static_cast<int>(waypoints_.front().size()); }
  void evaluate(double t, Reference& out) const override;
  /// Sum of the segment durations [s].
  double total_duration() const { return segment_start_.back(); }

 private:
  std::vector<Eigen::VectorXd> waypoints_;
  std::vector<double> durations_;
  std::vector<double> segment_start_;  // size segments + 1; last entry = total duration
};

}  // namespace adaptarm::controller
