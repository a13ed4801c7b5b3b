#pragma once
/// @file
/// The arm stepped by MuJoCo (target adaptarm_plant_mujoco, Debian libmujoco-dev 2.2): a second
/// plant, so a controller meets dynamics that are not its own nominal model's. MuJoCo loads the
/// URDF chain (UrdfArm::chain_urdf, through its own URDF importer) or an MJCF file; contacts,
/// joint limits and actuators are off (τ enters as qfrc_applied), gravity is the model's, the
/// timestep is the sub-step. Friction is MuJoCo's own: joint damping (viscous), frictionloss (a
/// constraint the solver sizes each step, MuJoCo's Coulomb model) and armature (rotor inertia
/// added to M's diagonal). docs/plant.md says what differs from ArmSimulator.

#include "adaptarm/plant/plant_simulator.hpp"

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

struct mjModel_;
struct mjData_;

namespace adaptarm::plant {

enum class MujocoIntegrator { Euler, RK4, Implicit };  ///< MuJoCo's mjINT_EULER, mjINT_RK4, mjINT_IMPLICIT

struct MujocoPlantOptions {
  /// An MJCF file to load; empty: `urdf_text`. Its joints must be the nominal model's, by name.
  std::string mjcf_file;
  /// The URDF chain to load when there is no MJCF file (UrdfArm::chain_urdf).
  std::string urdf_text;
  /// URDF: where each link's payload sits, in its link's frame (UrdfArm::payload_sites).
  /// MJCF: empty; link i's site is joint i+1's anchor, the last link's the origin of `tip`.
  std::vector<Eigen::Vector3d> payload_sites;
  /// MJCF: the site or body whose origin carries the last link's payload.
  std::string tip;
  /// URDF: MuJoCo's gravity [m/s²] (MuJoCo's URDF importer has none of its own); an MJCF keeps its own.
  Eigen::Vector3d gravity{0, 0, -9.81};
  /// Per-joint MuJoCo dof_damping [N·m·s/rad], dof_frictionloss [N·m], dof_armature [kg·m²]:
  /// empty keeps the model's (a URDF's: 0), one entry for all joints, or one per joint.
  std::vector<double> damping, frictionloss, armature;
  MujocoIntegrator integrator = MujocoIntegrator::Euler;
  double substep = 1e-4;  ///< MuJoCo timestep [s], > 0
};

/// Not thread-safe (one simulator per thread); each owns its mjModel (a payload edits it) and
/// mjData. Allocation-free per step: mj_step works on the mjData's preallocated stack.
class MujocoSimulator final : public PlantSimulator {
 public:
  /// `nominal`: the arm's description (dof, joint names, limits): the MuJoCo model's hinge/slide
  /// joints must be exactly its joints. Throws std::runtime_error with MuJoCo's message when the
  /// model does not load, std::invalid_argument naming the option on a bad value.
  MujocoSimulator(std::shared_ptr<const ArmModel> nominal, const MujocoPlantOptions& options);
  ~MujocoSimulator() override;
  MujocoSimulator(const MujocoSimulator&) = delete;
  MujocoSimulator& operator=(const MujocoSimulator&) = delete;

  void reset(const Eigen::VectorXd& q0, const Eigen::VectorXd& qd0, double t0 = 0) override;
  /// Sub-steps as ArmSimulator splits a period; each sub-step is one mj_step with
  /// qfrc_applied = τ − T_d(t) at its start time t.
  void step(const Eigen::VectorXd& tau, double period) override;
  const Eigen::VectorXd& q() const override { return q_; }
  const Eigen::VectorXd& qd() const override { return qd_; }
  double time() const override { return t_; }
  DisturbanceSet& disturbances() override { return disturbances_; }
  /// The point mass joins the link's body (mass, centre of mass and inertia recomputed about the
  /// new centre), then mj_setConst.
  void set_payload(int link, double mass_kg) override;
  double payload(int link) const override;
  const ArmModel& model() const override { return *nominal_; }
  double energy() const override;
  /// M, C, G and energy are MuJoCo's (C: Christoffel form from central differences of its M);
  /// friction is what MuJoCo applies: −(qfrc_passive + qfrc_constraint).
  void read_truth(PlantTruth& truth) const override;

  /// MuJoCo's M(q) (mj_fullM, armature included) and C(q, q̇) q̇ + G(q) (qfrc_bias) at a state,
  /// in the nominal model's joint order (what the agreement tests compare with the KDL model).
  void dynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, Eigen::MatrixXd& M,
                Eigen::VectorXd& bias) const;
  /// MuJoCo's current per-joint damping, frictionloss, armature.
  Eigen::VectorXd damping() const;
  Eigen::VectorXd frictionloss() const;
  Eigen::VectorXd armature() const;
  const MujocoPlantOptions& options() const { return options_; }

 private:
  struct Inertial {
    double mass;
    Eigen::Vector3d com;      // in the body frame
    Eigen::Matrix3d inertia;  // about the centre of mass, in the body frame
  };
  void set_state(mjData_* data, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) const;
  void read_state();
  void substep(const Eigen::VectorXd& tau, double t);
  void mass_matrix(mjData_* data, Eigen::MatrixXd& M) const;
  int diverged_count() const;

  std::shared_ptr<const ArmModel> nominal_;
  MujocoPlantOptions options_;
  mjModel_* model_ = nullptr;
  mjData_* data_ = nullptr;
  mjData_* scratch_ = nullptr;  // truth(), dynamics(), mj_setConst: never the stepped data
  int n_;
  std::vector<int> qpos_index_, dof_index_, body_of_link_;  // per nominal joint
  std::vector<Eigen::Vector3d> sites_;                      // per link, in its body's frame
  std::vector<Inertial> nominal_bodies_;                    // per link: the body without payload
  Eigen::VectorXd payload_;
  DisturbanceSet disturbances_;
  double t_ = 0;
  int diverged_ = 0;  // MuJoCo's bad qpos/qvel/qacc warnings seen so far
  Eigen::VectorXd q_, qd_, tau_held_, disturbance_;
  mutable Eigen::MatrixXd scratch_matrix_;
};

}  // namespace adaptarm::plant
