#pragma once
/// @file
/// The sliding-mode frame shared by every controller (SPEC §2.1, paper eqs 12–17):
///   e = q_d − q,  ė = q̇_d − q̇,  s = ė + Λe,  q̇_r = q̇_d + Λe,  q̈_r = q̈_d + Λė,
///   τ = clamp(f̂ + K s + K_s ⊙ sw(s), ±effort_limit).
/// Λ [1/s], K [N·m·s/rad], K_s [N·m] are diagonal gains stored as per-joint vectors.

#include <Eigen/Core>

#include "adaptarm/common/parameters.hpp"
#include "adaptarm/controller/trajectory.hpp"

namespace adaptarm::controller {

/// The switching function sw(s) of the robust term.
enum class BoundaryLayer {
  Sign,        ///< sgn(s) (the paper; sgn(0) = 0)
  Saturation,  ///< sat(s/φ) = clamp(s/φ, −1, 1)
  Tanh,        ///< tanh(s/φ)
};

/// Gains of the frame, all of size n.
struct FrameGains {
  Eigen::VectorXd lambda;        ///< Λ_i > 0 [1/s]
  Eigen::VectorXd K;             ///< K_i > 0 [N·m·s/rad]
  Eigen::VectorXd Ks;            ///< K_s,i ≥ 0 [N·m]
  BoundaryLayer boundary_layer = BoundaryLayer::Tanh;
  double phi = 0.05;             ///< boundary-layer width φ > 0 [rad/s]; unused with Sign
  bool dead_zone = false;        ///< adaptation on s_Δ = s − φ sat(s/φ) (adaptation_signal)
  Eigen::VectorXd effort_limit;  ///< |τ_i| ≤ effort_limit_i > 0 [N·m]; +inf = no clamp
  double start_blend = 0;        ///< T_b ≥ 0 [s] of StartBlend; 0 = off
  bool gravity_feedforward = false;  ///< f̂ += nominal G(q) every step (Controller; FrameConfig)
};

/// The frame's parameter table (adaptarm/common/parameters.hpp): `visit(spec, &Frame::member)`
/// for each tunable gain, in the order `adaptarm param` lists them. Frame is FrameGains (the
/// validation, the live registry) or FrameConfig (the YAML `frame:` section): one table, the
/// same names, constraints and units for all three. Defaults: the members' initial values.
/// boundary_layer, dead_zone and start_blend are chosen per run, not tuned live: not in the table.
template <class Frame, class Visit>
void visit_frame_parameters(Visit&& visit) {
  using common::at_construction;
  using common::Constraint;
  using common::flag;
  using common::number;
  using common::per_joint;
  visit(per_joint("lambda", Constraint::Positive, "1/s"), &Frame::lambda);  // Λ > 0: a stable sliding surface
  visit(per_joint("K", Constraint::Positive, "N·m·s/rad"), &Frame::K);      // V̇ ≤ −sᵀKs needs K > 0
  visit(per_joint("Ks", Constraint::NonNegative, "N·m"), &Frame::Ks);       // 0 = no robust term
  visit(number("phi", Constraint::Positive, "rad/s"), &Frame::phi);         // boundary-layer width
  // The torque clamp; +inf = none (the arm's own limit where it has one, resolve_for_arm).
  visit(per_joint("effort_limit", Constraint::PositiveOrInfinite, "N·m"), &Frame::effort_limit);
  // Not live: the networks hold either f or f − G_nom; a switch mid-run would step f̂ by G(q).
  visit(at_construction(flag("gravity_feedforward")), &Frame::gravity_feedforward);
}

/// The frame signals of one step, every vector of size n; sized once, reused every step.
struct FrameSignals {
  Eigen::VectorXd q, qd;              ///< measured state [rad], [rad/s]
  Eigen::VectorXd q_d, qd_d, qdd_d;   ///< reference [rad], [rad/s], [rad/s²]
  Eigen::VectorXd e, ed;              ///< e = q_d − q [rad], ė [rad/s]
  Eigen::VectorXd s;                  ///< s = ė + Λe [rad/s]
  Eigen::VectorXd qd_r, qdd_r;        ///< q̇_r [rad/s], q̈_r [rad/s²]
  /// The s the adaptation laws integrate (SlidingFrame::adaptation_signal): s, zeroed on a
  /// joint whose command is clamped while s pushes it further into the limit (anti-windup).
  Eigen::VectorXd s_adapt;

  explicit FrameSignals(int dof = 0);
};

/// The reference a run starts on (docs/control-law.md, "Start from the measured state"): at the
/// first step the offset Δq = q(0) − q_d(0), Δq̇ = q̇(0) − q̇_d(0) is captured, and for t₀ ≤ t < t₀ + T_b
///   q_d' = q_d + h₀(τ) Δq + T_b h₁(τ) Δq̇,  τ = (t − t₀)/T_b (and its two derivatives),
/// h₀ = 1 − 10τ³ + 15τ⁴ − 6τ⁵, h₁ = τ − 6τ³ + 8τ⁴ − 3τ⁵ (quintic Hermite: h₀(0) = 1, h₁'(0) = 1,
/// every other value and first and second derivative zero at τ = 0 and 1). So e(0) = ė(0) = 0,
/// q̈_r(0) = q̈_d(0), and q_d' = q_d, C², from t₀ + T_b on.
class StartBlend {
 public:
  explicit StartBlend(int dof = 0);
  /// Forget the captured offset: the next apply() captures it again.
  void reset() { captured_ = false; }
  /// Replaces signals.q_d, qd_d, qdd_d by the blended reference at time t (capturing the
  /// offset from signals.q, qd at the first call); a no-op for duration ≤ 0 or after the blend.
  void apply(double t, double duration, FrameSignals& signals);

 private:
  bool captured_ = false;
  double start_time_ = 0;
  Eigen::VectorXd dq_, dqd_;
};

class SlidingFrame {
 public:
  /// Throws std::invalid_argument naming the field and value ("frame.K[1] = -1: must be > 0")
  /// when a gain of visit_frame_parameters has the wrong size (n ≥ 1) or breaks its constraint.
  SlidingFrame(int dof, FrameGains gains);

  int dof() const { return dof_; }
  const FrameGains& gains() const { return gains_; }
  /// Validates like the constructor; on failure throws and keeps the current gains.
  void set_gains(FrameGains gains);

  /// Fills e, ė, s, q̇_r, q̈_r of `out` from out.q, out.qd, out.q_d, out.qd_d, out.qdd_d.
  void compute_errors(FrameSignals& out) const;

  /// robust = K_s ⊙ sw(s); tau = clamp(f_hat + K s + robust). All size n, no allocation.
  void compute_torque(const FrameSignals& signals, const Eigen::VectorXd& f_hat,
                      Eigen::VectorXd& robust, Eigen::VectorXd& tau) const;

  /// s_adapt of `signals` from its s and the clamped command `tau` of this step: s_i (s_Δ,i =
  /// s_i − φ sat(s_i/φ) with dead_zone), or 0 when |τ_i| is at its effort limit and s_i τ_i > 0. Every law here has ∂f̂_i/∂t ∝ +s_i, so
  /// integrating s_i then would only grow an estimate the actuator cannot deliver (windup).
  void adaptation_signal(FrameSignals& signals, const Eigen::VectorXd& tau) const;

  /// sw(s) for one joint.
  double switching(double s) const;

 private:
  static void validate(int dof, const FrameGains& gains);
  int dof_;
  FrameGains gains_;
};

}  // namespace adaptarm::controller
