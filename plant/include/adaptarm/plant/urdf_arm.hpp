#pragma once
/// @file
/// ArmModel of the serial chain base_link → tip_link of a URDF (target adaptarm_plant_urdf).
/// M, C q̇ and G come from one sweep of the chain's rigid bodies (composite rigid bodies for M and
/// G, recursive Newton–Euler for C q̇; equal to Orocos KDL's ChainDynParam to rounding); the
/// Christoffel C matrix from central differences of M (docs/plant.md). Each moving URDF joint (revolute, continuous, prismatic)
/// is one ArmModel joint, in chain order; fixed joints merge their child link into the
/// previous moving link. Links without <inertial> are massless.
///
/// Public URDFs load as urdfdom, KDL and MuJoCo read them: a link with mass 0 (and no inertia) is
/// a massless frame link, like one without <inertial>; an inertia no rigid body has (not positive
/// definite, or principal moments with A + B < C) is refused naming the link and its numbers
/// (UrdfArmOptions::accept_nonphysical_inertia keeps it, with a note); moving joints off the
/// base → tip chain (a gripper, mimic joints) are ignored with one note.
///
/// Joint limits come from <limit>; continuous joints have infinite position limits. A velocity
/// of 0 means unlimited; an effort of 0 means unknown, which is refused unless
/// UrdfArmOptions::effort_limit gives the limits.
/// A payload on link i is a point mass at the origin of joint i+1 (for the last link: at the
/// origin of tip_link), i.e. at the link's distal end.
///
/// The sweeps' arrays and the payload-carrying bodies live in each ArmData (make_data()): the
/// model itself is immutable and shared across threads like any ArmModel.

#include "adaptarm/plant/arm_model.hpp"

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

namespace adaptarm::plant {

/// How to read what a URDF leaves open or gets wrong.
struct UrdfArmOptions {
  Eigen::Vector3d gravity{0, 0, -9.81};  ///< in the base_link frame [m/s²]
  /// Replaces every joint's <limit effort> [N·m or N]: one entry for all joints, or one per joint.
  /// Required when a joint says effort="0" (unknown).
  std::vector<double> effort_limit;
  /// Keep an <inertia> no rigid body has (with a note) instead of refusing it.
  bool accept_nonphysical_inertia = false;
};

/// A loaded URDF arm and what the loader noted about it.
struct UrdfArm {
  std::unique_ptr<ArmModel> model;
  /// What was ignored or accepted without being refused (joints off the chain, a non-physical
  /// inertia kept by the option), one sentence each, for the user to see once.
  std::vector<std::string> notes;
  /// The chain alone as URDF text (base_link, the chain's links with their inertials, its joints;
  /// no geometry, no branches): what another engine (the MuJoCo plant) loads to simulate the same arm.
  std::string chain_urdf;
  /// Where a payload on link i sits (ArmModel::set_payload), in the frame of the URDF link that
  /// joint i moves (fixed joints merged into it): joint i+1's origin, for the last link tip_link's.
  std::vector<Eigen::Vector3d> payload_sites;
};

/// Loads `path` and builds the chain base_link → tip_link. Throws std::runtime_error naming the
/// file and the offending element/attribute (see load_urdf_arm).
UrdfArm load_urdf(const std::string& path, const std::string& base_link, const std::string& tip_link,
                  const UrdfArmOptions& options = {});
/// As load_urdf, from the XML text; `source_name` names it in error messages.
UrdfArm parse_urdf(const std::string& xml, const std::string& base_link, const std::string& tip_link,
                   const UrdfArmOptions& options, const std::string& source_name);

/// load_urdf's model with default options but `gravity`. `gravity` is the gravitational acceleration in the
/// base_link frame [m/s²]. Throws std::runtime_error naming the file and the offending
/// element/attribute on any problem: missing or unreadable file, malformed XML or URDF,
/// unknown link, tip not below base (not a serial chain), unsupported joint type (floating,
/// planar), a negative or non-finite mass, an inertia no rigid body has, an unknown effort
/// (effort="0"), a mimic joint on the chain, no moving joint, or a joint that moves no mass
/// (singular M).
std::unique_ptr<ArmModel> load_urdf_arm(const std::string& path, const std::string& base_link,
                                        const std::string& tip_link,
                                        const Eigen::Vector3d& gravity = {0, 0, -9.81});

/// parse_urdf's model with default options but `gravity`; `source_name` names it in error messages.
std::unique_ptr<ArmModel> parse_urdf_arm(const std::string& xml, const std::string& base_link,
                                         const std::string& tip_link,
                                         const Eigen::Vector3d& gravity,
                                         const std::string& source_name);

}  // namespace adaptarm::plant
