#pragma once
/// @file
/// Rigid-body dynamics interface of an n-joint serial arm (paper eq 3 without friction and
/// disturbance):
/// @f[ M(q)\,\ddot q + C(q,\dot q)\,\dot q + G(q) = \tau_{joint} @f]
/// Units: q [rad or m], q̇ [rad/s or m/s], torques [N·m or N], masses [kg].

#include <Eigen/Core>
#include <cassert>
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

class ArmModel;

/// What evaluating an ArmModel needs besides the model itself (Pinocchio's Data, Drake's
/// Context): the payload masses, a parameter of the simulated world that a scenario changes
/// during a run, and the model's scratch space. Made by ArmModel::make_data() and valid only
/// with that model; the caller owns it, one per thread. Move-only.
class ArmData {
 public:
  /// Base of a model's scratch space (the URDF arm's KDL solver and arrays; the two-link arm
  /// has none).
  class Workspace {
   public:
    virtual ~Workspace() = default;
  };

  /// The extra point mass on `link` [kg]: 0 until ArmModel::set_payload(). Throws
  /// std::invalid_argument on a bad link.
  double payload(int link) const;

 private:
  friend class ArmModel;
  ArmData(const ArmModel& model, std::unique_ptr<Workspace> workspace);

  [[maybe_unused]] const ArmModel* model_;  // the model that made it: queries assert they get their own data
  Eigen::VectorXd payload_;
  std::unique_ptr<Workspace> workspace_;
};

/// Dynamics of an n-joint serial arm. A model is immutable: every method is const and keeps no
/// hidden state, so one model can be shared (std::shared_ptr<const ArmModel>) by any number of
/// threads. What a query needs besides q and q̇ (payloads, scratch space) is the caller's
/// ArmData. Every output argument is resized to its documented dimension (a no-op, hence
/// allocation-free, when it already has it).
class ArmModel {
 public:
  virtual ~ArmModel() = default;

  /// Number of actuated joints n.
  virtual int dof() const = 0;

  /// Data for this model: no payload, workspaces sized.
  ArmData make_data() const;

  /// Sets (does not add) an extra point mass `mass_kg` ≥ 0 at the distal end of link `link`
  /// (0-based, link i is moved by joint i) in `data`. Throws std::invalid_argument on a bad link
  /// or mass, leaving `data` unchanged. An event, not a per-step call (it may allocate).
  void set_payload(ArmData& data, int link, double mass_kg) const;

  /// Joint-space inertia matrix M(q), n×n symmetric positive definite [kg·m²].
  virtual void mass_matrix(ArmData& data, const Eigen::VectorXd& q, Eigen::MatrixXd& M) const = 0;

  /// Coriolis/centrifugal matrix C(q, q̇), n×n, in Christoffel form
  /// C_ij = Σ_k ½(∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i) q̇_k, so Ṁ − 2C is skew-symmetric.
  virtual void coriolis_matrix(ArmData& data, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                               Eigen::MatrixXd& C) const = 0;

  /// Coriolis/centrifugal torque C(q, q̇) q̇, size n [N·m]. The default multiplies the
  /// matrix and allocates a temporary; the models of this library override it allocation-free.
  virtual void coriolis_vector(ArmData& data, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                               Eigen::VectorXd& cqd) const;

  /// Gravity torque G(q), size n [N·m].
  virtual void gravity(ArmData& data, const Eigen::VectorXd& q, Eigen::VectorXd& G) const = 0;

  /// M(q), C(q, q̇) q̇ and G(q) in one call: what forward dynamics needs at every integration
  /// stage. The default calls the three functions above; a model that shares work between them
  /// (the two-link arm's sines and cosines) overrides it. Same results as the three calls.
  virtual void dynamics_terms(ArmData& data, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                              Eigen::MatrixXd& M, Eigen::VectorXd& cqd, Eigen::VectorXd& G) const;

  /// Potential energy of the arm (and payloads) in the gravity field [J], up to a constant.
  virtual double potential_energy(ArmData& data, const Eigen::VectorXd& q) const = 0;

  /// Joint limits (from the URDF, or infinite); used by the safety monitor and the torque clamp.
  virtual const JointLimits& limits() const = 0;
  /// One name per joint, base to tip: the URDF's joint names, else "joint_1" … "joint_n".
  virtual std::vector<std::string> joint_names() const;

  /// Kinetic energy ½ q̇ᵀ M(q) q̇ [J], using the caller's n×n workspace `M`.
  double kinetic_energy(ArmData& data, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                        Eigen::MatrixXd& M) const;

 protected:
  /// This model's scratch space for make_data(); none by default.
  virtual std::unique_ptr<ArmData::Workspace> make_workspace() const { return nullptr; }
  /// Called by set_payload() once `data` holds the new payload of `link` (a model that caches
  /// inertias in its workspace updates them here).
  virtual void payload_changed(ArmData& data, int link) const;

  /// The payload masses of `data`, one per link [kg].
  const Eigen::VectorXd& payloads(const ArmData& data) const {
    assert(data.model_ == this && "ArmData of another model");
    return data.payload_;
  }
  /// The workspace this model's make_workspace() put into `data`.
  template <typename W>
  W& workspace(ArmData& data) const {
    assert(data.model_ == this && "ArmData of another model");
    return static_cast<W&>(*data.workspace_);
  }
};

}  // namespace adaptarm::plant
