#pragma once
/// @file
/// What steps an arm through time: the contract sim::PlantRunner (and so `adaptarm sim` and the
/// plant process alike) relies on. ArmSimulator (RK4 on an ArmModel, this library) and
/// MujocoSimulator (MuJoCo, adaptarm_plant_mujoco) implement it.

#include "adaptarm/plant/arm_model.hpp"
#include "adaptarm/plant/disturbance.hpp"

#include <Eigen/Core>

namespace adaptarm::plant {

/// What the plant knows and a controller does not: published for comparison plots.
struct PlantTruth {
  double mass_norm = 0;      ///< ‖M(q)‖_F [kg·m²]
  double coriolis_norm = 0;  ///< ‖C(q, q̇)‖_F (Christoffel C) [kg·m²/s]
  double gravity_norm = 0;   ///< ‖G(q)‖_2 [N·m]
  double energy = 0;         ///< kinetic + potential [J]
  Eigen::VectorXd disturbance;  ///< T_d(time()) [N·m]
  Eigen::VectorXd friction;     ///< F(q̇) [N·m]
};

/// Paper eq 3, M(q) q̈ + C(q,q̇) q̇ + G(q) + F(q̇) = τ − T_d(t), advanced one control period at a
/// time under a zero-order-held τ. Not thread-safe (one simulator per thread).
class PlantSimulator {
 public:
  virtual ~PlantSimulator() = default;

  /// Sets the state. Throws std::invalid_argument on a wrong size or non-finite value.
  virtual void reset(const Eigen::VectorXd& q0, const Eigen::VectorXd& qd0, double t0 = 0) = 0;
  /// Advances by `period` [s] holding `tau` (size dof). No allocation, no exceptions. A state that
  /// diverged reads as non-finite q.
  virtual void step(const Eigen::VectorXd& tau, double period) = 0;

  virtual const Eigen::VectorXd& q() const = 0;
  virtual const Eigen::VectorXd& qd() const = 0;
  virtual double time() const = 0;

  /// T_d(t): the torque disturbances, subtracted from τ.
  virtual DisturbanceSet& disturbances() = 0;
  /// Sets (does not add) a point mass at the distal end of `link`, as ArmModel::set_payload
  /// places it; the state is kept. Throws std::invalid_argument on a bad link or mass. An event.
  virtual void set_payload(int link, double mass_kg) = 0;
  /// The payload currently on `link` [kg].
  virtual double payload(int link) const = 0;

  /// The arm's description: dof, joint names, limits (for a MuJoCo plant the nominal URDF model,
  /// not the dynamics it steps).
  virtual const ArmModel& model() const = 0;
  /// Kinetic + potential energy at the current state [J].
  virtual double energy() const = 0;
  /// Norms of M, C, G, energy, T_d(time()) and F(q̇) at the current state, into `out` (its
  /// vectors reused: the RK4 simulator's allocates nothing once they have dof() entries).
  virtual void read_truth(PlantTruth& out) const = 0;
  PlantTruth truth() const {
    PlantTruth t;
    read_truth(t);
    return t;
  }
};

}  // namespace adaptarm::plant
