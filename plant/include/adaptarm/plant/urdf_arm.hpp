#pragma once
/// @file
/// ArmModel of the serial chain base_link → tip_link of a URDF (target adaptarm_plant_urdf).
/// M, C q̇ and G come from Orocos KDL's ChainDynParam; the Christoffel C matrix from central
/// differences of M (docs/plant.md). Each moving URDF joint (revolute, continuous, prismatic)
/// is one ArmModel joint, in chain order; fixed joints merge their child link into the
/// previous moving link. Links without <inertial> are massless.
///
/// Joint limits come from <limit>; continuous joints have infinite position limits, and an
/// effort or velocity of 0 (the URDF default when omitted) means unlimited.
/// A payload on link i is a point mass at the origin of joint i+1 (for the last link: at the
/// origin of tip_link), i.e. at the link's distal end.
///
/// KDL's solver and arrays live in each ArmData (make_data()): the model itself is immutable and
/// shared across threads like any ArmModel. A payload change rebuilds the data's KDL solver.

#include "adaptarm/plant/arm_model.hpp"

#include <Eigen/Core>
#include <memory>
#include <string>

namespace adaptarm::plant {

/// Loads `path` and builds the chain. `gravity` is the gravitational acceleration in the
/// base_link frame [m/s²]. Throws std::runtime_error naming the file and the offending
/// element/attribute on any problem: missing or unreadable file, malformed XML or URDF,
/// unknown link, tip not below base (not a serial chain), unsupported joint type (floating,
/// planar), non-positive or non-finite mass or inertia, no moving joint, or a joint that moves
/// no mass (singular M).
std::unique_ptr<ArmModel> load_urdf_arm(const std::string& path, const std::string& base_link,
                                        const std::string& tip_link,
                                        const Eigen::Vector3d& gravity = {0, 0, -9.81});

/// As load_urdf_arm, from the XML text; `source_name` names it in error messages.
std::unique_ptr<ArmModel> parse_urdf_arm(const std::string& xml, const std::string& base_link,
                                         const std::string& tip_link,
                                         const Eigen::Vector3d& gravity,
                                         const std::string& source_name);

}  // namespace adaptarm::plant
