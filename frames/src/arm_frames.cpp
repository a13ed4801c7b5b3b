// The URDF's joints as KDL segments (the recipe of ROS's kdl_parser, which Debian ships only
// with ROS): joint origin point and axis in the parent frame, tip frame = the joint's <origin>,
// so Segment::pose(q) is the child link frame in the parent link frame at q. The plant builds
// its own KDL chain (base → tip, with inertias, for dynamics); a viewer needs every joint of the
// tree, fixed ones and branches off the controlled chain included.
#include "adaptarm/frames/arm_frames.hpp"

#include <kdl/frames.hpp>
#include <kdl/joint.hpp>
#include <kdl/segment.hpp>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <map>
#include <stdexcept>

namespace adaptarm::frames {
namespace {

[[noreturn]] void fail(const std::string& source, const std::string& what) {
  throw std::runtime_error(source + ": " + what);
}

KDL::Vector to_kdl(const urdf::Vector3& v) { return KDL::Vector(v.x, v.y, v.z); }

KDL::Frame to_kdl(const urdf::Pose& pose) {
  double x, y, z, w;
  pose.rotation.getQuaternion(x, y, z, w);
  return KDL::Frame(KDL::Rotation::Quaternion(x, y, z, w), to_kdl(pose.position));
}

KDL::Segment to_segment(const urdf::Joint& joint, const std::string& source) {
  const KDL::Frame origin = to_kdl(joint.parent_to_joint_origin_transform);
  const KDL::Vector axis = origin.M * to_kdl(joint.axis);
  switch (joint.type) {
    case urdf::Joint::REVOLUTE:
    case urdf::Joint::CONTINUOUS:
      return KDL::Segment(joint.child_link_name, KDL::Joint(joint.name, origin.p, axis, KDL::Joint::RotAxis), origin);
    case urdf::Joint::PRISMATIC:
      return KDL::Segment(joint.child_link_name, KDL::Joint(joint.name, origin.p, axis, KDL::Joint::TransAxis), origin);
    case urdf::Joint::FIXED:
      return KDL::Segment(joint.child_link_name, KDL::Joint(joint.name, KDL::Joint::None), origin);
    default:
      fail(source, "joint '" + joint.name + "': a floating or planar joint has no single position to show");
  }
}

}  // namespace

struct ArmFrames::Impl {
  struct Joint {
    std::string parent, child;
    KDL::Segment segment;
    int q_index = -1;  // -1: not in the chain (held at 0) or fixed
  };
  std::string root;
  std::vector<Joint> joints;  // parents before children
  std::vector<std::string> meshes;
};

ArmFrames::ArmFrames(std::string urdf, const std::vector<std::string>& joints, const std::string& source)
    : urdf_(std::move(urdf)), dof_(static_cast<int>(joints.size())), impl_(std::make_unique<Impl>()) {
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(urdf_);
  if (!model || !model->getRoot()) fail(source, "the robot description is not a URDF urdfdom can read");
  impl_->root = model->getRoot()->name;
  std::map<std::string, int> index_of;
  for (std::size_t i = 0; i < joints.size(); ++i) index_of[joints[i]] = static_cast<int>(i);
  // Depth first from the root: every joint after the one that carries its parent link.
  std::vector<urdf::LinkConstSharedPtr> open{model->getRoot()};
  while (!open.empty()) {
    const urdf::LinkConstSharedPtr link = open.back();
    open.pop_back();
    for (const urdf::VisualSharedPtr& visual : link->visual_array) {
      if (!visual || !visual->geometry || visual->geometry->type != urdf::Geometry::MESH) continue;
      const std::string& uri = static_cast<const urdf::Mesh&>(*visual->geometry).filename;
      if (std::find(impl_->meshes.begin(), impl_->meshes.end(), uri) == impl_->meshes.end()) impl_->meshes.push_back(uri);
    }
    for (const urdf::JointSharedPtr& joint : link->child_joints) {
      Impl::Joint j{joint->parent_link_name, joint->child_link_name, to_segment(*joint, source), -1};
      if (const auto it = index_of.find(joint->name); it != index_of.end()) {
        if (j.segment.getJoint().getType() == KDL::Joint::None) {
          fail(source, "joint '" + joint->name + "' is fixed: it cannot take a joint state's position");
        }
        j.q_index = it->second;
        index_of.erase(it);
      }
      impl_->joints.push_back(std::move(j));
    }
    for (const urdf::LinkSharedPtr& child : link->child_links) open.push_back(child);
  }
  if (!index_of.empty()) fail(source, "no joint '" + index_of.begin()->first + "' in the robot description");
}

ArmFrames::~ArmFrames() = default;
ArmFrames::ArmFrames(ArmFrames&&) noexcept = default;
ArmFrames& ArmFrames::operator=(ArmFrames&&) noexcept = default;

const std::string& ArmFrames::root_frame() const { return impl_->root; }
const std::vector<std::string>& ArmFrames::mesh_uris() const { return impl_->meshes; }

void ArmFrames::transforms(const Eigen::VectorXd& q, std::vector<FrameTransform>& out) const {
  if (q.size() != dof_) {
    throw std::invalid_argument("ArmFrames::transforms: q has " + std::to_string(q.size()) + " values, the arm " +
                                std::to_string(dof_) + " joints");
  }
  out.resize(impl_->joints.size());
  for (std::size_t i = 0; i < impl_->joints.size(); ++i) {
    const Impl::Joint& j = impl_->joints[i];
    const KDL::Frame pose = j.segment.pose(j.q_index >= 0 ? q[j.q_index] : 0.0);
    FrameTransform& t = out[i];
    t.parent_frame = j.parent;
    t.child_frame = j.child;
    t.translation = {pose.p.x(), pose.p.y(), pose.p.z()};
    double x, y, z, w;
    pose.M.GetQuaternion(x, y, z, w);
    t.rotation = Eigen::Quaterniond(w, x, y, z);
  }
}

}  // namespace adaptarm::frames
