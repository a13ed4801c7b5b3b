#pragma once
// The arm as a 3D viewer sees it (SPEC §12): its robot description (URDF text) and every URDF
// joint's parent → child link transform at a joint state, from Orocos KDL's segment poses. Pure:
// no I/O; transforms() fills a caller-owned vector (no allocation once it has the right size).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

namespace adaptarm::frames {

/// The pose of `child_frame` in `parent_frame` (foxglove.FrameTransform's meaning: a point p in
/// the child frame is rotation * p + translation in the parent frame).
struct FrameTransform {
  std::string parent_frame, child_frame;
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
};

class ArmFrames {
 public:
  /// `urdf`: the robot description; `joints`: the URDF joints a joint state's q[i] positions, in
  /// that order (the arm's controlled chain). Every other moving joint of the URDF stays at 0.
  /// Throws std::runtime_error naming `source` for a URDF urdfdom cannot read, a joint of
  /// `joints` the URDF does not have or that does not move, or an unsupported joint type.
  ArmFrames(std::string urdf, const std::vector<std::string>& joints, const std::string& source);
  ~ArmFrames();
  ArmFrames(ArmFrames&&) noexcept;
  ArmFrames& operator=(ArmFrames&&) noexcept;

  const std::string& robot_description() const { return urdf_; }
  const std::string& root_frame() const;
  int dof() const { return dof_; }
  /// The <mesh filename> of every visual, as written in the URDF (each once).
  const std::vector<std::string>& mesh_uris() const;
  /// One transform per URDF joint (fixed ones too), parents before children. q.size() == dof().
  void transforms(const Eigen::VectorXd& q, std::vector<FrameTransform>& out) const;

 private:
  struct Impl;
  std::string urdf_;
  int dof_ = 0;
  std::unique_ptr<Impl> impl_;
};

}  // namespace adaptarm::frames
