#include "adaptarm/plant/simulator.hpp"
#include "adaptarm/plant/two_link_paper_arm.hpp"
#include "adaptarm/plant/urdf_arm.hpp"

#include "plant_test_util.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <random>
#include <string>

namespace adaptarm::plant {
namespace {

const std::string kRobots = ADAPTARM_ROBOTS_DIR;
const Eigen::Vector3d kPaperGravity(0, 0, -10);

std::unique_ptr<ArmModel> paper_urdf() {
  return load_urdf_arm(kRobots + "/two_link_paper.urdf", "base_link", "tip", kPaperGravity);
}

TEST(UrdfArm, TwoLinkMatchesAnalyticModel) {
  const auto urdf = paper_urdf();
  const TwoLinkPaperArm analytic{TwoLinkParams{}};
  ArmData u = urdf->make_data(), a = analytic.make_data();
  ASSERT_EQ(urdf->dof(), 2);
  std::mt19937_64 rng(5);
  Eigen::MatrixXd M_u, M_a, C_u, C_a;
  Eigen::VectorXd c_u, c_a, G_u, G_a;
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::VectorXd q = test::random_vector(rng, 2, M_PI);
    const Eigen::VectorXd qd = test::random_vector(rng, 2, 3.0);
    urdf->mass_matrix(u, q, M_u);
    analytic.mass_matrix(a, q, M_a);
    urdf->coriolis_vector(u, q, qd, c_u);
    analytic.coriolis_vector(a, q, qd, c_a);
    urdf->gravity(u, q, G_u);
    analytic.gravity(a, q, G_a);
    // The spec's 1e-9; the URDF's 1e-12 point-mass inertias add ≤ 3e-12 to M.
    EXPECT_LT((M_u - M_a).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT((c_u - c_a).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT((G_u - G_a).cwiseAbs().maxCoeff(), 1e-9);
    // The differenced C: ~2e-11·|M|·|q̇| ≈ 1e-9 (kMassDerivativeStep analysis), bound 1e-7.
    urdf->coriolis_matrix(u, q, qd, C_u);
    analytic.coriolis_matrix(a, q, qd, C_a);
    EXPECT_LT((C_u - C_a).cwiseAbs().maxCoeff(), 1e-7);
    // Potential energies agree up to the constant (both are 0 at q = 0).
    EXPECT_NEAR(urdf->potential_energy(u, q), analytic.potential_energy(a, q), 1e-9);
  }
}

TEST(UrdfArm, TwoLinkPayloadMatchesAnalyticPayload) {
  const auto urdf = paper_urdf();
  const TwoLinkPaperArm analytic{TwoLinkParams{}};
  ArmData u = urdf->make_data(), a = analytic.make_data();
  ArmData nominal = urdf->make_data();  // evaluated in between: the payloads stay in their data
  urdf->set_payload(u, 0, 0.7);
  urdf->set_payload(u, 1, 1.5);
  analytic.set_payload(a, 0, 0.7);
  analytic.set_payload(a, 1, 1.5);
  const Eigen::Vector2d q(0.3, -0.8);
  Eigen::MatrixXd M_u, M_a, M_n, M_n_ref;
  Eigen::VectorXd G_u, G_a, G_n, G_n_ref;
  ArmData a_nominal = analytic.make_data();
  analytic.mass_matrix(a_nominal, q, M_n_ref);
  analytic.gravity(a_nominal, q, G_n_ref);
  urdf->mass_matrix(u, q, M_u);
  urdf->mass_matrix(nominal, q, M_n);
  analytic.mass_matrix(a, q, M_a);
  urdf->gravity(u, q, G_u);
  urdf->gravity(nominal, q, G_n);
  analytic.gravity(a, q, G_a);
  EXPECT_LT((M_u - M_a).cwiseAbs().maxCoeff(), 1e-9);  // as in the nominal comparison
  EXPECT_LT((G_u - G_a).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((M_n - M_n_ref).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((G_n - G_n_ref).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_DOUBLE_EQ(u.payload(1), 1.5);
  EXPECT_DOUBLE_EQ(nominal.payload(1), 0.0);
  urdf->set_payload(u, 1, 0.0);  // sets, not adds: back to nominal on link 2
  analytic.set_payload(a, 1, 0.0);
  urdf->mass_matrix(u, q, M_u);
  analytic.mass_matrix(a, q, M_a);
  EXPECT_LT((M_u - M_a).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_THROW(urdf->set_payload(u, 2, 1.0), std::invalid_argument);
  EXPECT_THROW(urdf->set_payload(u, 0, -1.0), std::invalid_argument);
}

// Independent model of config/robots/three_link.urdf: forward kinematics by hand and
// M = Σ m Jvᵀ Jv + Jωᵀ R I Rᵀ Jω, G = −Σ m Jvᵀ g, C q̇ from the Lagrangian by finite differences.
struct ThreeLinkReference {
  struct Body {
    double mass;
    Eigen::Vector3d com;      // in the link frame
    Eigen::Matrix3d inertia;  // about the COM, in the link frame
  };
  Body bodies[3];
  Eigen::Vector3d gravity{0, 0, -9.81};

  ThreeLinkReference() {
    const Eigen::Matrix3d turn = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    bodies[0] = {4.0, {0, 0, 0.1}, Eigen::Vector3d(0.02, 0.02, 0.01).asDiagonal()};
    bodies[1] = {2.5, {0.25, 0, 0}, Eigen::Vector3d(0.002, 0.05, 0.05).asDiagonal()};
    bodies[2] = {1.5, {0.2, 0, 0},
                 turn * Eigen::Vector3d(0.001, 0.02, 0.02).asDiagonal() * turn.transpose()};
  }

  // Link frames (world pose) and world joint axes.
  void kinematics(const Eigen::Vector3d& q, Eigen::Isometry3d frames[3], Eigen::Vector3d axes[3]) const {
    using Eigen::AngleAxisd;
    using Eigen::Translation3d;
    using Eigen::Vector3d;
    frames[0] = Translation3d(0, 0, 0.3) * AngleAxisd(q[0], Vector3d::UnitZ());
    frames[1] = frames[0] * Translation3d(0, 0, 0.2) * AngleAxisd(q[1], Vector3d::UnitY());
    frames[2] = frames[1] * Translation3d(0.5, 0, 0) * AngleAxisd(q[2], Vector3d::UnitY());
    axes[0] = frames[0].linear() * Vector3d::UnitZ();
    axes[1] = frames[1].linear() * Vector3d::UnitY();
    axes[2] = frames[2].linear() * Vector3d::UnitY();
  }

  // Each body's COM velocity and angular velocity Jacobians (world frame), and its rotation.
  struct BodyJacobians {
    Eigen::Matrix3d Jv = Eigen::Matrix3d::Zero(), Jw = Eigen::Matrix3d::Zero(), R;
  };
  std::array<BodyJacobians, 3> jacobians(const Eigen::Vector3d& q) const {
    Eigen::Isometry3d frames[3];
    Eigen::Vector3d axes[3];
    kinematics(q, frames, axes);
    std::array<BodyJacobians, 3> out;
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d com = frames[i] * bodies[i].com;
      for (int j = 0; j <= i; ++j) {
        out[i].Jw.col(j) = axes[j];
        out[i].Jv.col(j) = axes[j].cross(com - frames[j].translation());
      }
      out[i].R = frames[i].linear();
    }
    return out;
  }

  Eigen::Matrix3d mass(const Eigen::Vector3d& q) const {
    const std::array<BodyJacobians, 3> J = jacobians(q);
    Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
    for (int i = 0; i < 3; ++i) {
      M += bodies[i].mass * J[i].Jv.transpose() * J[i].Jv +
           J[i].Jw.transpose() * J[i].R * bodies[i].inertia * J[i].R.transpose() * J[i].Jw;
    }
    return M;
  }

  // G = −Σ m_i Jv_iᵀ g: the gradient of the potential energy.
  Eigen::Vector3d gravity_torque(const Eigen::Vector3d& q) const {
    const std::array<BodyJacobians, 3> J = jacobians(q);
    Eigen::Vector3d G = Eigen::Vector3d::Zero();
    for (int i = 0; i < 3; ++i) G -= bodies[i].mass * J[i].Jv.transpose() * gravity;
    return G;
  }

  // Lagrange: C q̇ = Ṁ q̇ − ½ ∂(q̇ᵀ M q̇)/∂q, both by central differences with step ε.
  Eigen::Vector3d coriolis(const Eigen::Vector3d& q, const Eigen::Vector3d& qd) const {
    const double eps = 1e-6;
    const Eigen::Matrix3d M_rate = (mass(q + eps * qd) - mass(q - eps * qd)) / (2 * eps);
    Eigen::Vector3d gradient;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d step = eps * Eigen::Vector3d::Unit(k);
      gradient[k] = (qd.dot(mass(q + step) * qd) - qd.dot(mass(q - step) * qd)) / (2 * eps);
    }
    return M_rate * qd - 0.5 * gradient;
  }
};

TEST(UrdfArm, ThreeLinkMatchesIndependentLagrangian) {
  const auto urdf = load_urdf_arm(kRobots + "/three_link.urdf", "base_link", "tool");
  const ThreeLinkReference reference;
  ASSERT_EQ(urdf->dof(), 3);
  ArmData data = urdf->make_data();
  std::mt19937_64 rng(9);
  Eigen::MatrixXd M;
  Eigen::VectorXd cqd, G;
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector3d q = test::random_vector(rng, 3, 2.0);
    const Eigen::Vector3d qd = test::random_vector(rng, 3, 2.0);
    urdf->mass_matrix(data, q, M);
    urdf->coriolis_vector(data, q, qd, cqd);
    urdf->gravity(data, q, G);
    EXPECT_LT((M - reference.mass(q)).cwiseAbs().maxCoeff(), 1e-12);  // both exact up to rounding
    EXPECT_LT((G - reference.gravity_torque(q)).cwiseAbs().maxCoeff(), 1e-12);
    // ε = 1e-6 differences: rounding 1e-16·|M q̇²| / 1e-6 ≈ 1e-9, truncation ε²·… ≈ 1e-11.
    EXPECT_LT((cqd - reference.coriolis(q, qd)).cwiseAbs().maxCoeff(), 1e-7);
  }
  const JointLimits& limits = urdf->limits();
  EXPECT_EQ(limits.effort, Eigen::Vector3d(150, 120, 60));
  EXPECT_EQ(limits.position_min, Eigen::Vector3d(-3.0, -2.0, -2.5));
  EXPECT_EQ(limits.velocity, Eigen::Vector3d(2.0, 2.0, 3.0));
}

class UrdfRobot : public ::testing::TestWithParam<const char*> {
 protected:
  std::unique_ptr<ArmModel> load() const {
    const std::string name = GetParam();
    return load_urdf_arm(kRobots + "/" + name + ".urdf", "base_link",
                         name == std::string("seven_dof") ? "flange" : "tool");
  }
};

TEST_P(UrdfRobot, MassMatrixSymmetricPositiveDefiniteAndSkewProperty) {
  const auto arm = load();
  const int n = arm->dof();
  ArmData data = arm->make_data();
  std::mt19937_64 rng(21);
  Eigen::MatrixXd M, C;
  Eigen::VectorXd cqd;
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q = test::random_vector(rng, n, 2.0);
    const Eigen::VectorXd qd = test::random_vector(rng, n, 2.0);
    arm->mass_matrix(data, q, M);
    EXPECT_LT((M - M.transpose()).cwiseAbs().maxCoeff(), 1e-12);  // both triangles filled
    // The lightest distal body (0.3 kg, 1e-3 kg·m²) bounds the smallest eigenvalue well above 1e-5.
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M).eigenvalues().minCoeff(), 1e-5);
    arm->coriolis_matrix(data, q, qd, C);
    arm->coriolis_vector(data, q, qd, cqd);
    // ε = 1e-5 for Ṁ along q̇: ~1e-9 error, like the 2e-11·|M| of C's own differences.
    const Eigen::MatrixXd N = test::mass_matrix_rate(*arm, data, q, qd, 1e-5) - 2 * C;
    EXPECT_LT((N + N.transpose()).cwiseAbs().maxCoeff(), 1e-7);
    EXPECT_LT((C * qd - cqd).cwiseAbs().maxCoeff(), 1e-7);  // differenced C vs the Newton–Euler C q̇
    Eigen::VectorXd G;
    arm->gravity(data, q, G);
    EXPECT_LT((G - test::potential_gradient(*arm, data, q, 1e-6)).cwiseAbs().maxCoeff(), 1e-6);  // ε² + 1e-16·V/ε
  }
}

TEST_P(UrdfRobot, EnergyConservedInFreeMotion) {
  ArmSimulator sim(load(), {}, SimulatorOptions{1e-4});
  const int n = sim.model().dof();
  sim.reset(Eigen::VectorXd::Constant(n, 0.3), Eigen::VectorXd::Constant(n, 0.5));
  const double initial = sim.energy();
  for (int k = 0; k < 1000; ++k) sim.step(Eigen::VectorXd::Zero(n), 1e-3);  // 1 s
  // RK4 at h = 1e-4 with speeds of a few rad/s: truncation ≪ 1e-9 J; rounding ~1e-12 J.
  EXPECT_NEAR(sim.energy(), initial, 1e-8);
}

INSTANTIATE_TEST_SUITE_P(Robots, UrdfRobot, ::testing::Values("three_link", "seven_dof"));

// Every kind of joint the loader takes, on axes that are not a frame axis, with a fixed joint
// (its link merged into the moving one before it) and rotated inertial frames: the sweeps' G
// against the gradient of the potential (KDL's frames, another code path), and M, C q̇, G together
// through the energy of a free motion under gravity; both with payloads on every link.
TEST(UrdfArm, PrismaticTiltedAndFixedJointsMatchEnergyAndPotential) {
  const std::string xml = R"(<robot name="mixed">
  <link name="base"/>
  <joint name="yaw" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0.1 0 0.2" rpy="0.1 0.2 0.3"/><axis xyz="0.2 0.1 1"/><limit effort="10" velocity="5" lower="-3" upper="3"/></joint>
  <link name="l1"><inertial><origin xyz="0.05 0.02 0.1" rpy="0.3 -0.2 0.5"/><mass value="2"/>
    <inertia ixx="0.03" ixy="0.002" ixz="-0.001" iyy="0.025" iyz="0.003" izz="0.02"/></inertial></link>
  <joint name="bolt" type="fixed"><parent link="l1"/><child link="l1b"/><origin xyz="0 0.1 0.3" rpy="0 0.4 0"/></joint>
  <link name="l1b"><inertial><origin xyz="0.01 0 0.05"/><mass value="0.5"/>
    <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.001"/></inertial></link>
  <joint name="slide" type="prismatic"><parent link="l1b"/><child link="l2"/>
    <origin xyz="0.2 0 0.1" rpy="-0.3 0 0.2"/><axis xyz="1 0.3 -0.2"/><limit effort="50" velocity="1" lower="-0.5" upper="0.5"/></joint>
  <link name="l2"><inertial><origin xyz="0.1 -0.03 0" rpy="0.2 0.1 -0.4"/><mass value="1.2"/>
    <inertia ixx="0.01" ixy="0.001" ixz="0" iyy="0.012" iyz="-0.002" izz="0.008"/></inertial></link>
  <joint name="wrist" type="continuous"><parent link="l2"/><child link="l3"/>
    <origin xyz="0.25 0.05 0" rpy="0.5 0.3 0.1"/><axis xyz="0 1 0.4"/></joint>
  <link name="l3"><inertial><origin xyz="0.04 0.01 0.02" rpy="-0.1 0.6 0.2"/><mass value="0.6"/>
    <inertia ixx="0.004" ixy="0.0005" ixz="0.0002" iyy="0.003" iyz="0" izz="0.005"/></inertial></link>
</robot>)";
  const auto arm = parse_urdf_arm(xml, "base", "l3", Eigen::Vector3d(0.5, -0.3, -9.81), "mixed.urdf");
  ASSERT_EQ(arm->dof(), 3);
  for (const bool loaded : {false, true}) {
    ArmData data = arm->make_data();
    if (loaded) {
      for (int link = 0; link < 3; ++link) arm->set_payload(data, link, 0.4 + 0.3 * link);
    }
    std::mt19937_64 rng(5);
    Eigen::MatrixXd M, C;
    Eigen::VectorXd cqd, G, cqd_alone, G_alone;
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::VectorXd q = test::random_vector(rng, 3, 1.0);
      const Eigen::VectorXd qd = test::random_vector(rng, 3, 2.0);
      arm->dynamics_terms(data, q, qd, M, cqd, G);
      EXPECT_LT((M - M.transpose()).cwiseAbs().maxCoeff(), 1e-15);
      EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M).eigenvalues().minCoeff(), 1e-4);
      EXPECT_LT((G - test::potential_gradient(*arm, data, q, 1e-6)).cwiseAbs().maxCoeff(), 1e-6);
      arm->coriolis_matrix(data, q, qd, C);
      EXPECT_LT((C * qd - cqd).cwiseAbs().maxCoeff(), 1e-7);  // differenced M vs the Newton–Euler sweep
      arm->coriolis_vector(data, q, qd, cqd_alone);
      arm->gravity(data, q, G_alone);
      EXPECT_EQ(cqd_alone, cqd);  // the single-term queries are the same sweep
      EXPECT_EQ(G_alone, G);
    }
  }
  ArmSimulator sim(parse_urdf_arm(xml, "base", "l3", Eigen::Vector3d(0.5, -0.3, -9.81), "mixed.urdf"), {},
                   SimulatorOptions{1e-4});
  sim.set_payload(1, 0.7);
  sim.reset(Eigen::Vector3d(0.3, 0.1, -0.4), Eigen::Vector3d(1.0, -0.5, 2.0));
  const double initial = sim.energy();
  for (int k = 0; k < 1000; ++k) sim.step(Eigen::VectorXd::Zero(3), 1e-3);  // 1 s
  EXPECT_NEAR(sim.energy(), initial, 1e-8);  // as EnergyConservedInFreeMotion
}

TEST(UrdfArm, SevenDofLimitsAndPayloadAtFlange) {
  const auto arm = load_urdf_arm(kRobots + "/seven_dof.urdf", "base_link", "flange");
  ASSERT_EQ(arm->dof(), 7);
  EXPECT_DOUBLE_EQ(arm->limits().effort[0], 320);
  EXPECT_DOUBLE_EQ(arm->limits().position_max[6], 3.05);
  EXPECT_DOUBLE_EQ(arm->limits().velocity[5], 3.14);
  // Straight up (q = 0) a flange payload loads no joint; tilted by joint 2, joint 2 carries
  // m g × (horizontal distance of the flange from the joint-2 axis); tilting about +y lowers the
  // flange, so G2 = ∂V/∂q2 = −m g L sin q2.
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7), G0, G1;
  q[1] = 0.5;
  ArmData data = arm->make_data();
  arm->gravity(data, q, G0);
  arm->set_payload(data, 6, 2.0);
  arm->gravity(data, q, G1);
  const double arm_above_joint2 = 0.2045 + 0.2155 + 0.1845 + 0.2155 + 0.081 + 0.045;
  EXPECT_NEAR(G1[1] - G0[1], -2.0 * 9.81 * arm_above_joint2 * std::sin(0.5), 1e-9);  // rounding only
}

// ---- malformed input: a clear std::runtime_error naming the source, never a crash ----

void expect_error(const std::string& xml, const std::string& base, const std::string& tip,
                  const std::string& expected_fragment) {
  try {
    parse_urdf_arm(xml, base, tip, {0, 0, -9.81}, "test.urdf");
    FAIL() << "accepted; expected an error containing '" << expected_fragment << "'";
  } catch (const std::runtime_error& error) {
    const std::string what = error.what();
    EXPECT_EQ(what.rfind("test.urdf: ", 0), 0u) << what;
    EXPECT_NE(what.find(expected_fragment), std::string::npos) << what;
  }
}

std::string link_xml(const std::string& name, const std::string& mass = "1") {
  return "<link name='" + name + "'><inertial><origin xyz='0.5 0 0'/><mass value='" + mass +
         "'/><inertia ixx='0.01' ixy='0' ixz='0' iyy='0.01' iyz='0' izz='0.01'/></inertial></link>";
}
std::string joint_xml(const std::string& name, const std::string& parent, const std::string& child,
                      const std::string& type = "continuous") {
  return "<joint name='" + name + "' type='" + type + "'><parent link='" + parent +
         "'/><child link='" + child + "'/><origin xyz='0.5 0 0'/><axis xyz='0 1 0'/></joint>";
}

TEST(UrdfArm, MissingFileNamesThePath) {
  try {
    load_urdf_arm("/nonexistent/arm.urdf", "base_link", "tip");
    FAIL();
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("/nonexistent/arm.urdf"), std::string::npos);
  }
}

TEST(UrdfArm, MalformedInputGivesClearErrors) {
  expect_error("<robot name='r'><link name='a'>", "a", "b", "invalid URDF");
  expect_error("not xml at all", "a", "b", "invalid URDF");
  expect_error("", "a", "b", "invalid URDF");
  const std::string two = "<robot name='r'><link name='base'/>" + link_xml("l1") +
                          joint_xml("j1", "base", "l1") + "</robot>";
  expect_error(two, "base", "missing", "tip_link 'missing': no such <link>");
  expect_error(two, "nope", "l1", "base_link 'nope': no such <link>");
  expect_error(two, "l1", "base", "not below base_link");
  // Tip on another branch of the tree: not a serial chain from base to tip.
  const std::string branched = "<robot name='r'><link name='base'/>" + link_xml("l1") +
                               link_xml("l2") + joint_xml("j1", "base", "l1") +
                               joint_xml("j2", "base", "l2") + "</robot>";
  expect_error(branched, "l1", "l2", "not below base_link 'l1'");
  expect_error("<robot name='r'><link name='base'/>" + link_xml("l1", "0") +
                   joint_xml("j1", "base", "l1") + "</robot>",
               "base", "l1", "link 'l1' <inertial> <mass value> = 0");
  expect_error("<robot name='r'><link name='base'/>" + link_xml("l1") +
                   joint_xml("j1", "base", "l1", "floating") + "</robot>",
               "base", "l1", "joint 'j1' type");
  expect_error("<robot name='r'><link name='base'/><link name='l1'/>" +
                   joint_xml("j1", "base", "l1") + "</robot>",
               "base", "l1", "joint 'j1' moves no mass");
  expect_error("<robot name='r'><link name='base'/>" + link_xml("l1") +
                   joint_xml("j1", "base", "l1", "fixed") + "</robot>",
               "base", "l1", "no revolute, continuous or prismatic joint");
  expect_error("<robot name='r'><link name='base'/>" + link_xml("l1", "abc") +
                   joint_xml("j1", "base", "l1") + "</robot>",
               "base", "l1", "j1");  // urdfdom either rejects the number or drops the inertial (0 mass and
                                     // inertia: a massless link, so j1 moves no mass)
}

// Text that is not UTF-8 is refused before TinyXML reads it: a multi-byte sequence cut short at the
// end made it read past the buffer (fuzz_urdf). The error gives the line, the byte and its value.
TEST(UrdfArm, TextThatIsNotUtf8IsRefusedWithWhereItIs) {
  const std::string arm = "<robot name='r'><link name='base'/>" + link_xml("l1") +
                          joint_xml("j1", "base", "l1") + "</robot>";
  const std::string cut = arm + "\n<!-- \xE2";  // the first of three bytes, then the end
  expect_error(cut, "base", "l1", "line 2, byte " + std::to_string(arm.size() + 6) + " (0xE2): not UTF-8");
  expect_error(arm + "\xE2\x82", "base", "l1", "(0xE2): not UTF-8");   // two of three
  expect_error(arm + "\xC0\xAF", "base", "l1", "(0xC0): not UTF-8");   // overlong '/'
  expect_error(arm + "\xED\xA0\x80", "base", "l1", "(0xED): not UTF-8");  // a surrogate
  expect_error(arm + "\xF4\x90\x80\x80", "base", "l1", "(0xF4): not UTF-8");  // above U+10FFFF
  expect_error(arm + "\x80", "base", "l1", "(0x80): not UTF-8");
  // Well-formed characters of every length load: names and comments may be any language.
  EXPECT_EQ(parse_urdf_arm("<!-- \xC2\xB0 \xE2\x82\xAC \xF0\x9F\xA4\x96 -->" + arm, "base", "l1", {0, 0, -9.81}, "test.urdf")->dof(), 1);
}

}  // namespace
}  // namespace adaptarm::plant
