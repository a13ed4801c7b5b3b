// Public URDFs load as urdfdom, KDL and MuJoCo load them (SPEC §3.1): massless frame links,
// unknown efforts, inertias no rigid body has, joints off the base → tip chain. Each edge case
// with the message the user sees.
#include "adaptarm/plant/urdf_arm.hpp"

#include <gtest/gtest.h>

#include <string>

namespace adaptarm::plant {
namespace {

std::string inertial(const std::string& mass, const std::string& ixx = "0.01", const std::string& iyy = "0.01",
                     const std::string& izz = "0.01", const std::string& ixy = "0") {
  return "<inertial><origin xyz='0 0 0.1'/><mass value='" + mass + "'/><inertia ixx='" + ixx + "' ixy='" + ixy +
         "' ixz='0' iyy='" + iyy + "' iyz='0' izz='" + izz + "'/></inertial>";
}

std::string joint(const std::string& name, const std::string& parent, const std::string& child,
                  const std::string& type = "revolute", const std::string& effort = "50",
                  const std::string& extra = "") {
  std::string xml = "<joint name='" + name + "' type='" + type + "'><parent link='" + parent + "'/><child link='" +
                    child + "'/><origin xyz='0 0 0.3'/>";
  if (type != "fixed") xml += "<axis xyz='0 1 0'/>";
  if (type == "revolute" || type == "prismatic") {
    xml += "<limit lower='-2' upper='2' effort='" + effort + "' velocity='2'/>";
  }
  return xml + extra + "</joint>";
}

// A two-joint arm ending in a fixed flange, the way vendors write it.
std::string arm(const std::string& flange_inertial, const std::string& link2_inertial = inertial("1"),
                const std::string& effort2 = "50", const std::string& extra = "") {
  return "<robot name='r'><link name='base'/><link name='l1'>" + inertial("2") + "</link><link name='l2'>" +
         link2_inertial + "</link><link name='flange'>" + flange_inertial + "</link>" + joint("j1", "base", "l1") +
         joint("j2", "l1", "l2", "revolute", effort2) + joint("j_flange", "l2", "flange", "fixed") + extra + "</robot>";
}

UrdfArm parse(const std::string& xml, const UrdfArmOptions& options = {}) {
  return parse_urdf(xml, "base", "flange", options, "vendor.urdf");
}

std::string error_of(const std::string& xml, const UrdfArmOptions& options = {}) {
  try {
    parse(xml, options);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(accepted)";
}

Eigen::MatrixXd mass_at(const ArmModel& model, const Eigen::VectorXd& q) {
  ArmData data = model.make_data();
  Eigen::MatrixXd M;
  model.mass_matrix(data, q, M);
  return M;
}

TEST(UrdfPublic, ZeroMassFrameLinkIsMassless) {
  // Franka's panda_link8: <mass value="0"/> with a zero inertia on the fixed flange.
  const UrdfArm with = parse(arm(inertial("0", "0", "0", "0")));
  const UrdfArm without = parse(arm(""));
  ASSERT_EQ(with.model->dof(), 2);
  EXPECT_TRUE(with.notes.empty());
  const Eigen::Vector2d q(0.4, -0.7);
  EXPECT_EQ(mass_at(*with.model, q), mass_at(*without.model, q));  // the same arm, bit for bit
}

TEST(UrdfPublic, ZeroMassWithInertiaOrNegativeMassIsRefused) {
  EXPECT_EQ(error_of(arm(inertial("0"))),
            "vendor.urdf: link 'flange' <inertial> <mass value> = 0 with <inertia> ixx 0.01, iyy 0.01, izz 0.01, "
            "ixy 0, ixz 0, iyz 0: a massless link has no rotational inertia (give its mass, or zero the inertia)");
  EXPECT_EQ(error_of(arm(inertial("-1"))),
            "vendor.urdf: link 'flange' <inertial> <mass value> = -1: must be finite and >= 0 (0 or no <inertial>: "
            "a massless link)");
}

TEST(UrdfPublic, ZeroMassOnTheOnlyLinkAJointMovesIsSingular) {
  // Massless is fine for a frame; a joint that then moves nothing is still refused.
  const std::string xml = "<robot name='r'><link name='base'/><link name='flange'>" + inertial("0", "0", "0", "0") +
                          "</link>" + joint("j1", "base", "flange") + "</robot>";
  EXPECT_NE(error_of(xml).find("joint 'j1' moves no mass or inertia (singular mass matrix)"), std::string::npos)
      << error_of(xml);
}

TEST(UrdfPublic, UnknownEffortNeedsTheRobotFilesLimit) {
  const std::string xml = arm("", inertial("1"), "0");
  EXPECT_EQ(error_of(xml),
            "vendor.urdf: joint 'j2' <limit effort> = 0: the joint's effort limit is unknown; give the arm's limits "
            "in the robot file as effort_limit: [one per joint, or one for all] (N·m or N)");
  UrdfArmOptions options;
  options.effort_limit = {30};
  EXPECT_EQ(parse(xml, options).model->limits().effort, Eigen::Vector2d(30, 30));
  options.effort_limit = {80, 30};
  EXPECT_EQ(parse(xml, options).model->limits().effort, Eigen::Vector2d(80, 30));
  options.effort_limit = {80, 30, 10};
  EXPECT_EQ(error_of(xml, options), "vendor.urdf: effort_limit has 3 entries: expected 1 or 2 (one per joint)");
  options.effort_limit = {80, -1};
  EXPECT_EQ(error_of(xml, options), "vendor.urdf: effort_limit[1] = -1: must be finite and > 0");
}

TEST(UrdfPublic, InertiaBreakingTheTriangleInequalityIsRefusedNamingTheNumbers) {
  // three_link.urdf's link 3 before the fix: 0.001 + 0.02 < 0.03.
  const std::string xml = arm("", inertial("1.5", "0.001", "0.02", "0.03"));
  EXPECT_EQ(error_of(xml),
            "vendor.urdf: link 'l2' <inertial> <inertia> ixx 0.001, iyy 0.02, izz 0.03, ixy 0, ixz 0, iyz 0 breaks "
            "the triangle inequality: principal moments 0.001 + 0.02 < 0.03 (no rigid body has it); fix the URDF, or "
            "accept it with the robot file's urdf: { accept_nonphysical_inertia: true }");
  // A thin plate (A + B = C exactly) is a rigid body.
  EXPECT_EQ(parse(arm("", inertial("1", "0.01", "0.02", "0.03"))).model->dof(), 2);
}

TEST(UrdfPublic, InertiaNotPositiveDefiniteIsRefused) {
  // Diagonal fine, product of inertia too large: eigenvalues 0.01 ± 0.02.
  const std::string error = error_of(arm("", inertial("1", "0.01", "0.01", "0.01", "0.02")));
  EXPECT_NE(error.find("link 'l2' <inertial> <inertia> ixx 0.01, iyy 0.01, izz 0.01, ixy 0.02, ixz 0, iyz 0 is not "
                       "positive definite (principal moments -0.00999"),
            std::string::npos)
      << error;
  EXPECT_NE(error_of(arm("", inertial("1", "0", "0", "0"))).find("is not positive definite"), std::string::npos);
}

TEST(UrdfPublic, NonPhysicalInertiaAcceptedBehindTheFlagWithANote) {
  UrdfArmOptions options;
  options.accept_nonphysical_inertia = true;
  const UrdfArm loaded = parse(arm("", inertial("1.5", "0.001", "0.02", "0.03")), options);
  EXPECT_EQ(loaded.model->dof(), 2);
  ASSERT_EQ(loaded.notes.size(), 1u);
  EXPECT_EQ(loaded.notes[0],
            "vendor.urdf: accepted (accept_nonphysical_inertia): link 'l2' <inertial> <inertia> ixx 0.001, iyy 0.02, "
            "izz 0.03, ixy 0, ixz 0, iyz 0 breaks the triangle inequality: principal moments 0.001 + 0.02 < 0.03 (no "
            "rigid body has it)");
}

TEST(UrdfPublic, JointsOffTheChainAreIgnoredWithOneNote) {
  // A gripper on the flange: one finger, the other mimicking it, off the base → flange chain.
  const std::string gripper = "<link name='finger_a'>" + inertial("0.1") + "</link><link name='finger_b'>" +
                              inertial("0.1") + "</link>" + joint("finger_a_joint", "flange", "finger_a", "prismatic") +
                              joint("finger_b_joint", "flange", "finger_b", "prismatic", "50",
                                    "<mimic joint='finger_a_joint'/>");
  const UrdfArm loaded = parse(arm("", inertial("1"), "50", gripper));
  EXPECT_EQ(loaded.model->dof(), 2);
  ASSERT_EQ(loaded.notes.size(), 1u);
  EXPECT_EQ(loaded.notes[0],
            "vendor.urdf: 2 joint(s) off the base_link → tip_link chain ignored, with the links they carry: "
            "'finger_a_joint', 'finger_b_joint' (mimic)");
  // The chain text another engine loads has neither finger.
  EXPECT_EQ(loaded.chain_urdf.find("finger"), std::string::npos);
  EXPECT_NE(loaded.chain_urdf.find("<joint name=\"j_flange\" type=\"fixed\">"), std::string::npos);
}

TEST(UrdfPublic, MimicJointOnTheChainIsRefused) {
  const std::string xml = "<robot name='r'><link name='base'/><link name='l1'>" + inertial("2") +
                          "</link><link name='flange'>" + inertial("1") + "</link>" + joint("j1", "base", "l1") +
                          joint("j2", "l1", "flange", "revolute", "50", "<mimic joint='j1'/>") + "</robot>";
  EXPECT_EQ(error_of(xml),
            "vendor.urdf: joint 'j2' on the chain <mimic joint> = 'j1': adaptarm's arm has independent joints only "
            "(end the chain before it with tip_link)");
}

TEST(UrdfPublic, PayloadSitesAreInTheMovedLinksFrame) {
  // j2 sits 0.3 m up l1; the flange 0.3 m up l2 through the fixed joint.
  const UrdfArm loaded = parse(arm(""));
  ASSERT_EQ(loaded.payload_sites.size(), 2u);
  EXPECT_EQ(loaded.payload_sites[0], Eigen::Vector3d(0, 0, 0.3));
  EXPECT_EQ(loaded.payload_sites[1], Eigen::Vector3d(0, 0, 0.3));
}

}  // namespace
}  // namespace adaptarm::plant
