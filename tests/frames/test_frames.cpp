// ArmFrames against independent forward kinematics: the paper arm's closed form, and for the
// 7-DOF URDF Orocos KDL's own chain solver (ChainFkSolverPos_recursive on the chain base → tip
// of a KDL::Tree built from the URDF). The transforms go through their CDR encoding first, so
// what is checked is what a viewer decodes.
#include <gtest/gtest.h>

#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/tree.hpp>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "adaptarm/config/robot_config.hpp"
#include "adaptarm/frames/frame_messages.hpp"
#include "adaptarm/frames/robot_frames.hpp"

namespace adaptarm::frames {
namespace {

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<FrameTransform> decoded_transforms(const ArmFrames& arm, const Eigen::VectorXd& q, std::uint64_t stamp) {
  std::vector<FrameTransform> t;
  arm.transforms(q, t);
  std::vector<std::uint8_t> bytes;
  encode_frame_transforms(stamp, t, bytes);
  std::vector<FrameTransform> back;
  std::uint64_t stamp_back = 0;
  EXPECT_TRUE(decode_frame_transforms(bytes.data(), bytes.size(), stamp_back, back));
  EXPECT_EQ(stamp_back, stamp);
  return back;
}

// The pose of `link` in the root frame, composed from the parent → child transforms.
Eigen::Isometry3d pose_of(const std::vector<FrameTransform>& transforms, const std::string& link) {
  std::map<std::string, const FrameTransform*> by_child;
  for (const auto& t : transforms) by_child[t.child_frame] = &t;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  for (auto it = by_child.find(link); it != by_child.end(); it = by_child.find(it->second->parent_frame)) {
    Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
    step.linear() = it->second->rotation.toRotationMatrix();
    step.translation() = it->second->translation;
    pose = step * pose;
  }
  return pose;
}

TEST(ArmFrames, PaperArmTipIsTheClosedFormAtEveryState) {
  const config::RobotConfig robot = config::load_robot_config(ADAPTARM_CONFIG_DIR "/robots/two_link_paper.yaml");
  const ArmFrames arm = robot_frames(robot);
  ASSERT_EQ(arm.dof(), 2);
  EXPECT_EQ(arm.root_frame(), "base_link");
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-3.1, 3.1);
  const double l1 = robot.two_link.l1, l2 = robot.two_link.l2;
  for (int k = 0; k < 50; ++k) {
    const Eigen::Vector2d q(angle(rng), angle(rng));
    const auto t = decoded_transforms(arm, q, 1234567890123u + k);
    // q1 from the horizontal in the vertical x-z plane, q2 relative to link 1.
    const Eigen::Vector3d elbow(l1 * std::cos(q[0]), 0, l1 * std::sin(q[0]));
    const Eigen::Vector3d tip = elbow + Eigen::Vector3d(l2 * std::cos(q[0] + q[1]), 0, l2 * std::sin(q[0] + q[1]));
    EXPECT_LT((pose_of(t, "link2").translation() - elbow).norm(), 1e-12) << "q " << q.transpose();
    EXPECT_LT((pose_of(t, "tip").translation() - tip).norm(), 1e-12) << "q " << q.transpose();
  }
}

// KDL's tree from the URDF, as ROS's kdl_parser builds it (kept here: the oracle is KDL's solver).
void add_children(const urdf::LinkConstSharedPtr& link, KDL::Tree& tree) {
  for (const urdf::JointSharedPtr& j : link->child_joints) {
    double x, y, z, w;
    j->parent_to_joint_origin_transform.rotation.getQuaternion(x, y, z, w);
    const auto& p = j->parent_to_joint_origin_transform.position;
    const KDL::Frame origin(KDL::Rotation::Quaternion(x, y, z, w), KDL::Vector(p.x, p.y, p.z));
    const KDL::Vector axis = origin.M * KDL::Vector(j->axis.x, j->axis.y, j->axis.z);
    const KDL::Joint joint = j->type == urdf::Joint::FIXED ? KDL::Joint(j->name, KDL::Joint::None)
                             : j->type == urdf::Joint::PRISMATIC
                                 ? KDL::Joint(j->name, origin.p, axis, KDL::Joint::TransAxis)
                                 : KDL::Joint(j->name, origin.p, axis, KDL::Joint::RotAxis);
    tree.addSegment(KDL::Segment(j->child_link_name, joint, origin), link->name);
  }
  for (const urdf::LinkSharedPtr& child : link->child_links) add_children(child, tree);
}

TEST(ArmFrames, SevenDofUrdfEqualsKdlChainSolver) {
  const config::RobotConfig robot = config::load_robot_config(ADAPTARM_CONFIG_DIR "/robots/seven_dof.yaml");
  const ArmFrames arm = robot_frames(robot);
  ASSERT_EQ(arm.dof(), 7);
  EXPECT_EQ(arm.robot_description(), read(robot.urdf_file));  // the URDF text itself
  const auto model = urdf::parseURDF(read(robot.urdf_file));
  KDL::Tree tree(model->getRoot()->name);
  add_children(model->getRoot(), tree);
  KDL::Chain chain;
  ASSERT_TRUE(tree.getChain(robot.base_link, robot.tip_link, chain));
  KDL::ChainFkSolverPos_recursive solver(chain);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> angle(-2.5, 2.5);
  for (int k = 0; k < 50; ++k) {
    Eigen::VectorXd q(7);
    for (int i = 0; i < 7; ++i) q[i] = angle(rng);
    KDL::JntArray jq(7);
    jq.data = q;
    KDL::Frame expected;
    ASSERT_GE(solver.JntToCart(jq, expected), 0);
    const Eigen::Isometry3d got = pose_of(decoded_transforms(arm, q, 1), robot.tip_link);
    EXPECT_LT((got.translation() - Eigen::Vector3d(expected.p.x(), expected.p.y(), expected.p.z())).norm(), 1e-12);
    double x, y, z, w;
    expected.M.GetQuaternion(x, y, z, w);
    EXPECT_LT(Eigen::Quaterniond(got.linear()).angularDistance(Eigen::Quaterniond(w, x, y, z)), 1e-9);
  }
}

TEST(ArmFrames, EveryJointOnceParentsFirst) {
  const config::RobotConfig robot = config::load_robot_config(ADAPTARM_CONFIG_DIR "/robots/seven_dof.yaml");
  const ArmFrames arm = robot_frames(robot);
  std::vector<FrameTransform> t;
  arm.transforms(Eigen::VectorXd::Zero(7), t);
  const auto model = urdf::parseURDF(arm.robot_description());
  EXPECT_EQ(t.size(), model->joints_.size());
  std::vector<std::string> known{arm.root_frame()};
  for (const auto& f : t) {
    EXPECT_NE(std::find(known.begin(), known.end(), f.parent_frame), known.end()) << f.parent_frame;
    known.push_back(f.child_frame);
  }
}

TEST(ArmFrames, RefusesJointsTheDescriptionDoesNotMove) {
  const config::RobotConfig robot = config::load_robot_config(ADAPTARM_CONFIG_DIR "/robots/two_link_paper.yaml");
  const std::string urdf = two_link_paper_urdf(robot.two_link, {"a", "b"});
  EXPECT_THROW(ArmFrames(urdf, {"a", "c"}, "x.urdf"), std::runtime_error);
  try {
    ArmFrames(urdf, {"a", "tip_joint"}, "x.urdf");
    FAIL() << "a fixed joint was taken";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'tip_joint' is fixed"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ArmFrames("<robot", {"a"}, "x.urdf"), std::runtime_error);
  const ArmFrames arm(urdf, {"a", "b"}, "x.urdf");
  std::vector<FrameTransform> t;
  EXPECT_THROW(arm.transforms(Eigen::VectorXd::Zero(3), t), std::invalid_argument);
}

TEST(FrameMessages, TruncatedBytesAreRefused) {
  const config::RobotConfig robot = config::load_robot_config(ADAPTARM_CONFIG_DIR "/robots/two_link_paper.yaml");
  const ArmFrames arm = robot_frames(robot);
  std::vector<FrameTransform> t, back;
  arm.transforms(Eigen::Vector2d(0.3, -0.2), t);
  std::vector<std::uint8_t> bytes;
  encode_frame_transforms(5, t, bytes);
  std::uint64_t stamp = 0;
  for (std::size_t n = 0; n < bytes.size(); n += 7) {
    EXPECT_FALSE(decode_frame_transforms(bytes.data(), n, stamp, back)) << n << " bytes";
  }
  EXPECT_TRUE(decode_frame_transforms(bytes.data(), bytes.size(), stamp, back));
}

}  // namespace
}  // namespace adaptarm::frames
