#pragma once
// ArmFrames of a robot file: its URDF (model urdf) or, for the paper's analytic two-link arm,
// a URDF generated from its lengths and masses, with simple visuals, so it shows in 3D too.

#include <string>

#include "adaptarm/config/robot_config.hpp"
#include "adaptarm/frames/arm_frames.hpp"

namespace adaptarm::frames {

/// Reads robot.urdf_file for a URDF robot (std::runtime_error naming it if that fails).
ArmFrames robot_frames(const config::RobotConfig& robot);

/// Where the mesh `uri` of a URDF in `urdf_dir` is on disk: file:///abs, an absolute path, or a
/// path relative to the URDF. Empty with `why_not` set for what cannot be resolved (package://:
/// no ROS package path here; other schemes).
std::string mesh_path(const std::string& uri, const std::string& urdf_dir, std::string& why_not);

/// The paper arm (plant::TwoLinkPaperArm) as a URDF: the geometry of config/robots/
/// two_link_paper.urdf (vertical x-z plane, both joints about -y, q1 from the horizontal), with
/// `joint_names` for its two joints, a cylinder along each link and a sphere at each point mass.
std::string two_link_paper_urdf(const plant::TwoLinkParams& params, const std::vector<std::string>& joint_names);

}  // namespace adaptarm::frames
