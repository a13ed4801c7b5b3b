#pragma once
/// @file
/// Rigid-body dynamics interface of an n-joint serial arm (paper eq 3 without friction and
/// disturbance):
/// @f[ M(q)\,\ddot q + C(q,\dot q)\,\dot q + G(q) = \tau_{joint} @f]
/// Units: q [rad or m], q̇ [rad/s or m/s], torques [N·m or N], masses [kg].

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

namespace adaptarm::plant {

/// Per-joint limits, each a vector of size dof(). A limit that is not given is ±infinity.
struct JointLimits {
  Eigen::VectorXd effort;        ///< |τ_i| ≤ effort_i [N·m or N]
  Eigen::VectorXd position_min;  ///< q_i ≥ position_min_i [rad or m]
  Eigen::VectorXd position_max;  ///< q_i ≤ position_max_i [rad or m]
  Eigen::VectorXd velocity;      ///< |q̇_i| ≤ velocity_i [rad/s or m/s]

  /// All limits infinite for an arm of `dof` joints.
  static JointLimits unbounded(int dof);
};

/// Dynamics of an n-joint serial arm. Every output argument is resized to its documented
/// dimension (a no-op, hence allocation-free, when it already has it).
/// Implementations may keep mutable workspaces: one instance is not safe to use from two
/// threads at once; clone() one per thread.
class ArmModel {
 public:
  virtual ~ArmModel() = default;

  /// Number of actuated joints n.
  virtual int dof() const = 0;

  /// Joint-space inertia matrix M(q), n×n symmetric positive definite [kg·m²].
  virtual void mass_matrix(const Eigen::VectorXd& q, Eigen::MatrixXd& M) const = 0;

  /// Coriolis/centrifugal matrix C(q, q̇), n×n, in Christoffel form
  /// C_ij = Σ_k ½(∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i) q̇_k, so Ṁ − 2C is skew-symmetric.
  virtual void coriolis_matrix(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                               Eigen::MatrixXd& C) const = 0;

  /// Coriolis/centrifugal torque C(q, q̇) q̇, size n [N·m]. The default multiplies the
  /// matrix and allocates a temporary; the models of this library override it allocation-free.
  virtual void coriolis_vector(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                               Eigen::VectorXd& cqd) const;

  /// Gravity torque G(q), size n [N·m].
  virtual void gravity(const Eigen::VectorXd& q, Eigen::VectorXd& G) const = 0;

  /// M(q), C(q, q̇) q̇ and G(q) in one call: what forward dynamics needs at every integration
  /// stage. The default calls the three functions above; a model that shares work between them
  /// (the two-link arm's sines and cosines) overrides it. Same results as the three calls.
  virtual void dynamics_terms(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, Eigen::MatrixXd& M,
                              Eigen::VectorXd& cqd, Eigen::VectorXd& G) const;

  /// Potential energy of the arm (and payloads) in the gravity field [J], up to a constant.
  virtual double potential_energy(const Eigen::VectorXd& q) const = 0;

  /// Sets (does not add) an extra point mass `mass_kg` ≥ 0 at the distal end of link `link`
  /// (0-based, link i is moved by joint i). Throws std::invalid_argument on a bad link or mass.
  virtual void set_payload(int link, double mass_kg) = 0;

  /// The payload mass currently set on `link` [kg]. Throws std::invalid_argument on a bad link.
  virtual double payload(int link) const = 0;

  /// Deep copy, including payloads.
  virtual std::unique_ptr<ArmModel> clone() const = 0;

  /// Joint limits (from the URDF, or infinite); used by the safety monitor and the torque clamp.
  virtual const JointLimits& limits() const = 0;
  /// One name per joint, base to tip: the URDF's joint names, else "joint_1" … "joint_n".
  virtual std::vector<std::string> joint_names() const;

  /// Kinetic energy ½ q̇ᵀ M(q) q̇ [J], using the caller's n×n workspace `M`.
  double kinetic_energy(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                        Eigen::MatrixXd& M) const;
};

}  // namespace adaptarm::plant
