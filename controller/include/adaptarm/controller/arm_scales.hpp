#pragma once
/// @file
/// What the controller knows of the arm it drives, from its *nominal* model over a workspace
/// sample (SPEC §10.1): the inertia each joint sees, the ranges that normalise the network inputs,
/// the bounds the structured estimator projects onto. Frame gains derived from it, and the
/// discrete-time check of explicit gains (docs/control-law.md, "Gains that follow the arm").

#include <Eigen/Core>

#include "adaptarm/controller/sliding_frame.hpp"
#include "adaptarm/plant/arm_model.hpp"
#include "adaptarm/plant/friction.hpp"

namespace adaptarm::controller {

/// Per-joint figures of an arm; every vector of size n. Empty (n = 0) = unknown arm: estimators
/// then use unit scales and no model bounds.
struct ArmScales {
  Eigen::VectorXd lightest_inertia;   ///< min over the sample of M_ii(q) [kg·m²]
  Eigen::VectorXd effective_inertia;  ///< min over the sample of 1/(M⁻¹(q))_ii ≤ M_ii [kg·m²]
  Eigen::VectorXd position_centre;    ///< mid of the position limits (0 if unbounded) [rad]
  Eigen::VectorXd position_range;     ///< half the limit span (1 if unbounded) [rad]
  Eigen::VectorXd velocity_range;     ///< velocity limit (1 if unbounded) [rad/s]
  /// Eigenvalue range of D^{-1/2} M(q) D^{-1/2}, D = diag(lightest_inertia), over the sample.
  double normalised_mass_min = 1, normalised_mass_max = 1;
  Eigen::MatrixXd mass_element_max;      ///< max |M_kl| over the sample (n × n)
  Eigen::MatrixXd coriolis_element_max;  ///< max |C_kl| over the sample, q̇ within velocity_range
  Eigen::VectorXd gravity_max;           ///< max |G_k| over the sample [N·m]
  Eigen::VectorXd friction_max;          ///< max |F_k| at ±velocity_range [N·m]
  Eigen::VectorXd coulomb;               ///< the friction model's Coulomb torque F_c,k [N·m] (0: none)

  int dof() const { return static_cast<int>(lightest_inertia.size()); }
  bool known() const { return dof() > 0; }
};

/// Samples the nominal model at `samples` configurations (a Halton sequence over the position
/// limits, [−π, π] where unbounded; velocities over ±velocity limits, ±1 rad/s where unbounded).
/// Deterministic. `friction` may be null (friction_max = 0).
ArmScales sample_arm(const plant::ArmModel& model, const plant::FrictionModel* friction,
                     int samples = 256);

/// The discrete-time figures of a gain: K_i·T/m_ii and (K_s,i/φ)·T/m_ii at the lightest
/// configuration. A figure ≥ 2 is an unstable Euler loop; kMaxDiscreteGain is the refusal limit
/// ("well below 1": the two add up inside the boundary layer, and the coupled M⁻¹ is stiffer
/// than 1/m_ii).
inline constexpr double kMaxDiscreteGain = 0.5;
/// The figure derived gains aim at: K_i·T/m_eff,i (and the same for K_s,i/φ).
inline constexpr double kDerivedDiscreteGain = 0.1;

/// Frame gains for `scales` at control period `period` [s], all per joint:
/// K_i = m_eff,i·ω_s with ω_s = kDerivedDiscreteGain/T (the s-loop bandwidth a discrete loop
/// carries), Λ_i = ω_s/4 (nominal PD loop m ë + K ė + KΛ e critically damped), K_s,i = K_i·φ
/// (slope K_s/φ inside the layer = K). `phi`, boundary layer and effort limits are kept from `base`.
FrameGains derive_frame_gains(const ArmScales& scales, double period, const FrameGains& base);

/// Throws std::invalid_argument naming the gain, its figure, the inertia and a suggested value
/// when K_i·T/m_ii or (K_s,i/φ)·T/m_ii exceeds kMaxDiscreteGain.
void check_discrete_gains(const FrameGains& gains, const ArmScales& scales, double period);

}  // namespace adaptarm::controller
