// The MuJoCo plant (adaptarm_plant_mujoco): MuJoCo's M, C q̇ + G equal the KDL model's on every
// shipped arm, with and without payloads; its energy, damping, frictionloss and armature behave
// as MuJoCo documents them; bad models and options are refused with what is wrong.
#include "adaptarm/plant/mujoco_simulator.hpp"
#include "adaptarm/plant/urdf_arm.hpp"

#include "plant_test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

namespace adaptarm::plant {
namespace {

const std::string kRobots = ADAPTARM_ROBOTS_DIR;

struct ShippedArm {
  const char* urdf;
  const char* tip;
  Eigen::Vector3d gravity;
};
const ShippedArm kArms[] = {{"two_link_paper", "tip", {0, 0, -10}},
                            {"three_link", "tool", {0, 0, -9.81}},
                            {"seven_dof", "flange", {0, 0, -9.81}},
                            {"sixteen_dof", "flange", {0, 0, -9.81}}};

struct Loaded {
  UrdfArm urdf;
  std::shared_ptr<const ArmModel> model;
  std::unique_ptr<MujocoSimulator> mujoco;
};

Loaded load(const ShippedArm& arm, MujocoPlantOptions options = {}) {
  UrdfArmOptions urdf_options;
  urdf_options.gravity = arm.gravity;
  Loaded out;
  out.urdf = load_urdf(kRobots + "/" + arm.urdf + ".urdf", "base_link", arm.tip, urdf_options);
  out.model = std::move(out.urdf.model);
  options.urdf_text = out.urdf.chain_urdf;
  options.payload_sites = out.urdf.payload_sites;
  options.gravity = arm.gravity;
  out.mujoco = std::make_unique<MujocoSimulator>(out.model, options);
  return out;
}

double relative(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
}

class MujocoAgreement : public ::testing::TestWithParam<ShippedArm> {};

// adaptarm's model (KDL through adaptarm's URDF loader) = MuJoCo's (its own URDF importer, its
// CRB and RNE) to 1e-9 relative at random states: the two engines read the same arm. Relative
// to the largest entry of each quantity; both are exact up to rounding, ~1e-15 of it.
TEST_P(MujocoAgreement, MassMatrixAndBiasEqualKdlsAtRandomStates) {
  const Loaded arm = load(GetParam());
  const int n = arm.model->dof();
  ArmData data = arm.model->make_data();
  std::mt19937_64 rng(19);
  Eigen::MatrixXd M_kdl, M_mj;
  Eigen::VectorXd c_kdl, G_kdl, bias_mj;
  double worst_M = 0, worst_bias = 0;
  for (int payload_case = 0; payload_case < 2; ++payload_case) {
    if (payload_case == 1) {  // a payload on every link, as a scenario event would set it
      for (int link = 0; link < n; ++link) {
        arm.model->set_payload(data, link, 0.5 + 0.1 * link);
        arm.mujoco->set_payload(link, 0.5 + 0.1 * link);
      }
    }
    for (int trial = 0; trial < 40; ++trial) {
      const Eigen::VectorXd q = test::random_vector(rng, n, M_PI);
      const Eigen::VectorXd qd = test::random_vector(rng, n, 2.0);
      arm.model->mass_matrix(data, q, M_kdl);
      arm.model->coriolis_vector(data, q, qd, c_kdl);
      arm.model->gravity(data, q, G_kdl);
      arm.mujoco->dynamics(q, qd, M_mj, bias_mj);
      worst_M = std::max(worst_M, relative(M_mj, M_kdl));
      worst_bias = std::max(worst_bias, relative(bias_mj, c_kdl + G_kdl));
    }
  }
  std::printf("[ agreement ] %s: max relative error M %.2e, C q̇ + G %.2e\n", GetParam().urdf, worst_M, worst_bias);
  RecordProperty("max_relative_error_M", std::to_string(worst_M));
  RecordProperty("max_relative_error_bias", std::to_string(worst_bias));
  EXPECT_LT(worst_M, 1e-9);
  EXPECT_LT(worst_bias, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(ShippedArms, MujocoAgreement, ::testing::ValuesIn(kArms),
                         [](const auto& param) { return std::string(param.param.urdf); });

TEST(MujocoPlant, PayloadIsSetNotAddedAndZeroRestoresTheArm) {
  const Loaded arm = load(kArms[2]);
  const Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(7, -0.6, 0.9), qd = Eigen::VectorXd::Constant(7, 0.3);
  Eigen::MatrixXd M0, M1, M2;
  Eigen::VectorXd b0, b1, b2;
  arm.mujoco->dynamics(q, qd, M0, b0);
  arm.mujoco->set_payload(6, 1.0);
  arm.mujoco->set_payload(6, 1.0);
  arm.mujoco->dynamics(q, qd, M1, b1);
  EXPECT_DOUBLE_EQ(arm.mujoco->payload(6), 1.0);
  EXPECT_GT((M1 - M0).norm(), 1e-3);  // 1 kg at the flange: m_66 and the wrist terms change
  arm.mujoco->set_payload(6, 0.0);
  arm.mujoco->dynamics(q, qd, M2, b2);
  EXPECT_LT(relative(M2, M0), 1e-12);
  EXPECT_LT(relative(b2, b0), 1e-12);
  EXPECT_THROW(arm.mujoco->set_payload(7, 1.0), std::invalid_argument);
  EXPECT_THROW(arm.mujoco->set_payload(0, -1.0), std::invalid_argument);
}

TEST(MujocoPlant, ArmatureAddsToTheMassMatrixDiagonal) {
  MujocoPlantOptions options;
  options.armature = {0.1, 0.2, 0.3};
  const Loaded plain = load(kArms[1]), geared = load(kArms[1], options);
  const Eigen::Vector3d q(0.3, -0.4, 0.8), qd(0, 0, 0);
  Eigen::MatrixXd M_plain, M_geared;
  Eigen::VectorXd b;
  plain.mujoco->dynamics(q, qd, M_plain, b);
  geared.mujoco->dynamics(q, qd, M_geared, b);
  const Eigen::MatrixXd difference = M_geared - M_plain;
  EXPECT_LT((difference - Eigen::Vector3d(0.1, 0.2, 0.3).asDiagonal().toDenseMatrix()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(geared.mujoco->armature(), Eigen::Vector3d(0.1, 0.2, 0.3));
}

TEST(MujocoPlant, EnergyIsConservedInFreeMotionWithRk4AndDampingDissipatesIt) {
  MujocoPlantOptions rk4;
  rk4.integrator = MujocoIntegrator::RK4;
  const Loaded arm = load(kArms[1], rk4);
  arm.mujoco->reset(Eigen::Vector3d(0.3, 0.3, 0.3), Eigen::Vector3d(0.5, 0.5, 0.5));
  const double initial = arm.mujoco->energy();
  for (int k = 0; k < 1000; ++k) arm.mujoco->step(Eigen::Vector3d::Zero(), 1e-3);  // 1 s
  // RK4 at 0.1 ms, as the RK4 plant's own test: truncation far below 1e-8 J.
  EXPECT_NEAR(arm.mujoco->energy(), initial, 1e-8);
  EXPECT_DOUBLE_EQ(arm.mujoco->time(), 1.0);

  // MuJoCo's default integrator (semi-implicit Euler) stays within a bounded drift; with
  // damping the energy only falls, at the rate of the damping's power −d q̇².
  MujocoPlantOptions damped;
  damped.damping = {0.5};
  const Loaded damped_arm = load(kArms[1], damped);
  damped_arm.mujoco->reset(Eigen::Vector3d(0.3, 0.3, 0.3), Eigen::Vector3d(0.5, 0.5, 0.5));
  const double damped_start = damped_arm.mujoco->energy();
  double previous = damped_start;
  for (int k = 0; k < 500; ++k) {
    damped_arm.mujoco->step(Eigen::Vector3d::Zero(), 1e-3);
    const double now = damped_arm.mujoco->energy();
    // Euler's own error per period ~h·|Ė|·ω ≪ 1e-4 J; the damping removes ~d q̇² per second.
    EXPECT_LT(now, previous + 1e-4) << "step " << k;
    previous = now;
  }
  EXPECT_LT(previous, damped_start - 0.05);
}

// One vertical-axis joint (gravity along the axis: no gravity torque), a 0.05 kg·m² body.
std::string turntable_urdf() {
  return "<robot name='t'><link name='base'/><link name='disc'><inertial><origin xyz='0 0 0'/><mass value='2'/>"
         "<inertia ixx='0.03' ixy='0' ixz='0' iyy='0.03' iyz='0' izz='0.05'/></inertial></link>"
         "<joint name='spin' type='continuous'><parent link='base'/><child link='disc'/><origin xyz='0 0 0'/>"
         "<axis xyz='0 0 1'/></joint></robot>";
}

// The turntable as the MuJoCo plant builds it from its URDF chain, with `options` besides.
MujocoSimulator turntable(MujocoPlantOptions options) {
  UrdfArm urdf = parse_urdf(turntable_urdf(), "base", "disc", {}, "turntable.urdf");
  options.urdf_text = urdf.chain_urdf;
  options.payload_sites = urdf.payload_sites;
  return MujocoSimulator(std::move(urdf.model), options);
}

TEST(MujocoPlant, FrictionlossHoldsBelowItAndSubtractsAboveIt) {
  MujocoPlantOptions options;
  options.frictionloss = {0.3};
  MujocoSimulator plant = turntable(options);
  EXPECT_EQ(plant.frictionloss()[0], 0.3);
  // Below the friction: a constraint, not sgn(q̇) — MuJoCo's is soft (solref), so the joint
  // creeps, slowly: 1 s at 0.2 N·m stays well under what frictionless motion reaches (2 rad/s).
  const Eigen::VectorXd small = Eigen::VectorXd::Constant(1, 0.2), large = Eigen::VectorXd::Constant(1, 0.8);
  for (int k = 0; k < 1000; ++k) plant.step(small, 1e-3);
  EXPECT_LT(std::abs(plant.qd()[0]), 0.05);
  // Above it: q̈ ≈ (τ − F_c)/I = 10 rad/s² once sliding.
  plant.reset(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Constant(1, 0.5));
  for (int k = 0; k < 200; ++k) plant.step(large, 1e-3);
  const double v0 = plant.qd()[0];
  for (int k = 0; k < 100; ++k) plant.step(large, 1e-3);
  EXPECT_NEAR((plant.qd()[0] - v0) / 0.1, (0.8 - 0.3) / 0.05, 0.3);
  // The truth's friction is what MuJoCo applied: ≈ +F_c against the motion.
  EXPECT_NEAR(plant.truth().friction[0], 0.3, 0.02);
}

TEST(MujocoPlant, ViscousDampingDecaysASpinAtDOverI) {
  MujocoPlantOptions options;
  options.damping = {0.1};
  options.integrator = MujocoIntegrator::RK4;
  MujocoSimulator plant = turntable(options);
  plant.reset(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Constant(1, 1.0));
  for (int k = 0; k < 1000; ++k) plant.step(Eigen::VectorXd::Zero(1), 1e-3);
  EXPECT_NEAR(plant.qd()[0], std::exp(-0.1 / 0.05 * 1.0), 1e-8);  // q̇ = e^{−(d/I) t}
}

TEST(MujocoPlant, DisturbanceIsSubtractedFromTheTorque) {
  MujocoSimulator plant = turntable({});
  DisturbanceProfile step;
  step.id = "push";
  step.kind = DisturbanceProfile::Kind::Step;
  step.amplitude = Eigen::VectorXd::Constant(1, 0.5);
  plant.disturbances().add(step);
  for (int k = 0; k < 100; ++k) plant.step(Eigen::VectorXd::Constant(1, 1.0), 1e-3);
  EXPECT_NEAR(plant.qd()[0], (1.0 - 0.5) / 0.05 * 0.1, 1e-9);  // q̈ = (τ − T_d)/I, exact for constant q̈
}

TEST(MujocoPlant, BadModelsAndOptionsAreRefusedWithWhatIsWrong) {
  const ShippedArm seven = kArms[2];
  MujocoPlantOptions options;
  options.damping = {0.1, 0.2};
  try {
    load(seven, options);
    FAIL() << "accepted 2 damping values for 7 joints";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "damping.size = 2: must be 1 or the arm's dof 7");
  }
  options.damping = {-1};
  EXPECT_THROW(load(seven, options), std::invalid_argument);

  // An MJCF whose joints are not the URDF chain's.
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "adaptarm_mujoco_test";
  std::filesystem::create_directories(dir);
  const std::string mjcf = (dir / "other.xml").string();
  std::ofstream(mjcf) << "<mujoco><worldbody><body name='b'><joint name='hinge_a' type='hinge' axis='0 1 0'/>"
                         "<inertial pos='0 0 0.1' mass='1' diaginertia='0.01 0.01 0.01'/></body></worldbody></mujoco>";
  UrdfArm urdf = parse_urdf(turntable_urdf(), "base", "disc", {}, "turntable.urdf");
  MujocoPlantOptions from_file;
  from_file.mjcf_file = mjcf;
  from_file.tip = "b";
  try {
    MujocoSimulator plant(std::move(urdf.model), from_file);
    FAIL() << "accepted an MJCF without the URDF's joint";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), mjcf + " in MuJoCo: no joint named 'spin' (the URDF chain's joint 1)");
  }
  from_file.mjcf_file = (dir / "missing.xml").string();
  UrdfArm again = parse_urdf(turntable_urdf(), "base", "disc", {}, "turntable.urdf");
  try {
    MujocoSimulator plant(std::move(again.model), from_file);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("missing.xml: MuJoCo cannot load it: "), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(MujocoPlant, MjcfOfTheSameArmStepsLikeTheUrdfChain) {
  // The turntable as MJCF, its payload site on a named site: the same dynamics as its URDF.
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "adaptarm_mujoco_mjcf";
  std::filesystem::create_directories(dir);
  const std::string mjcf = (dir / "turntable.xml").string();
  std::ofstream(mjcf) << "<mujoco><option gravity='0 0 -9.81'/><worldbody><body name='disc'>"
                         "<joint name='spin' type='hinge' axis='0 0 1' damping='0.1'/>"
                         "<inertial pos='0 0 0' mass='2' diaginertia='0.03 0.03 0.05'/>"
                         "<site name='rim' pos='0.2 0 0'/></body></worldbody></mujoco>";
  UrdfArm urdf = parse_urdf(turntable_urdf(), "base", "disc", {}, "turntable.urdf");
  MujocoPlantOptions from_file;
  from_file.mjcf_file = mjcf;
  from_file.tip = "rim";
  MujocoSimulator plant(std::move(urdf.model), from_file);
  EXPECT_EQ(plant.damping()[0], 0.1);  // the MJCF's own
  plant.set_payload(0, 1.0);           // 1 kg at 0.2 m: I = 0.05 + 0.04
  Eigen::MatrixXd M;
  Eigen::VectorXd bias;
  plant.dynamics(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1), M, bias);
  EXPECT_NEAR(M(0, 0), 0.09, 1e-12);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace adaptarm::plant
