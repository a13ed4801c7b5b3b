#pragma once
/// @file
/// Joint-space dynamics of a serial chain of rigid bodies, each moved by one revolute or prismatic
/// joint about / along its frame's z axis (private to the plant libraries; docs/plant.md).
///
/// One evaluation is one forward sweep (joint transforms, body velocities, velocity-product
/// accelerations, gravity in body coordinates) and one backward sweep: the recursive
/// Newton–Euler forces give C(q, q̇) q̇, the composite rigid bodies give M(q) (CRBA) and, as the
/// subtree's mass and first moment in a uniform field, G(q). Spatial quantities are kept as pairs
/// of 3-vectors in body coordinates (Featherstone's algorithms with the z-axis joint of
/// Pinocchio/RBDL: the motion subspace is a unit vector, so S^T x picks one component).

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products
#include <vector>

namespace adaptarm::plant {

/// One moving joint and the rigid body it moves (its link plus every fixed child merged in).
/// The body frame is the joint frame after the motion: body_i = body_{i-1} · (rotation,
/// translation) · Rz(q_i) for a revolute joint, · Tz(q_i) for a prismatic one; body_{-1} is the
/// chain's base.
struct ChainBody {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< joint frame in body_{i-1}, at q_i = 0
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();   ///< joint frame origin in body_{i-1} [m]
  bool prismatic = false;
  double mass = 0;                                          ///< [kg]
  Eigen::Vector3d first_moment = Eigen::Vector3d::Zero();  ///< mass · centre of mass, body frame [kg·m]
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();       ///< about the body frame origin [kg·m²]
};

/// The sweeps' per-body arrays, sized once (evaluate() never allocates).
class ChainDynamics {
 public:
  explicit ChainDynamics(std::size_t bodies);

  /// M(q), C(q, q̇) q̇ and G(q) of `bodies` (size n, base to tip) under `gravity` (base frame,
  /// m/s²). The outputs are resized to n×n, n, n (no-ops when they have the size).
  void evaluate(const std::vector<ChainBody>& bodies, const Eigen::Vector3d& gravity,
                const Eigen::VectorXd& q, const Eigen::VectorXd& qd, Eigen::MatrixXd& M,
                Eigen::VectorXd& cqd, Eigen::VectorXd& G);
  /// M(q) alone: the forward transforms and the composite bodies, no velocity terms.
  void mass_matrix(const std::vector<ChainBody>& bodies, const Eigen::VectorXd& q, Eigen::MatrixXd& M);
  /// G(q) alone: the forward transforms and gravity, then the composite bodies' mass and first
  /// moment (no inertias, no M, no velocity terms); the same arithmetic as evaluate()'s G, bit for
  /// bit. The controller's gravity feed-forward calls it every step.
  void gravity(const std::vector<ChainBody>& bodies, const Eigen::Vector3d& gravity, const Eigen::VectorXd& q,
               Eigen::VectorXd& G);

 private:
  // body_i's orientation and origin in body_{i-1} (i = 0: in the base).
  void transforms(const std::vector<ChainBody>& bodies, const Eigen::VectorXd& q);
  // Composite inertias tip to base, and M from them; G too when `gravity_out` is given.
  void composite(const std::vector<ChainBody>& bodies, Eigen::MatrixXd& M, Eigen::VectorXd* gravity_out);

  std::vector<Eigen::Matrix3d> orientation_;             // E_i: body_i axes in body_{i-1}
  std::vector<Eigen::Vector3d> origin_;                  // r_i: body_i origin in body_{i-1}
  std::vector<Eigen::Vector3d> angular_, linear_;        // body velocity (ω, v of the origin)
  std::vector<Eigen::Vector3d> force_moment_, force_;    // Newton–Euler force on the body (n, f)
  std::vector<Eigen::Vector3d> gravity_;                 // gravity in body coordinates
  std::vector<double> composite_mass_;                   // composite body i..n-1
  std::vector<Eigen::Vector3d> composite_moment_;        // its first moment, body_i frame
  std::vector<Eigen::Matrix3d> composite_inertia_;       // its inertia about body_i's origin
};

}  // namespace adaptarm::plant
