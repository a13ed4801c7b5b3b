// Choosing the plant backend from a robot file (`plant:`) or `--plant` (config::select_plant_backend),
// and the robot-file side of public URDFs (effort_limit for unknown efforts, accept_nonphysical_inertia):
// what sim::PlantRunner then steps, and the errors a user sees.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include "adaptarm/config/config_error.hpp"
#include "adaptarm/config/robot_config.hpp"
#include "adaptarm/config/run_config.hpp"
#include "adaptarm/plant/mujoco_simulator.hpp"
#include "adaptarm/plant/simulator.hpp"
#include "adaptarm/sim/closed_loop.hpp"
#include "adaptarm/sim/plant_backend.hpp"

namespace adaptarm {
namespace {

namespace fs = std::filesystem;
const std::string kConfig = ADAPTARM_CONFIG_DIR;

class RobotFiles : public ::testing::Test {
 protected:
  fs::path dir_ = fs::temp_directory_path() / ("adaptarm_backend_" + std::to_string(::getpid()));
  void SetUp() override { fs::create_directories(dir_); }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) const {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  std::string error_of(const std::string& robot_yaml) const {
    try {
      config::load_robot_config(write("robot.yaml", robot_yaml));
    } catch (const config::ConfigError& e) {
      return e.what();
    }
    return "(accepted)";
  }
  std::string three_link() const { return "urdf: { file: " + kConfig + "/robots/three_link.urdf, base_link: base_link, tip_link: tool }\n"; }
};

TEST_F(RobotFiles, MujocoBackendTakesTheRobotsFrictionAndItsOwnKeys) {
  const config::RobotConfig robot = config::load_robot_config(kConfig + "/robots/seven_dof_mujoco.yaml");
  EXPECT_EQ(robot.plant.backend, "mujoco");
  const auto simulator = sim::make_plant_simulator(robot, 1e-4);
  const auto* mujoco = dynamic_cast<const plant::MujocoSimulator*>(simulator.get());
  ASSERT_NE(mujoco, nullptr);
  for (int i = 0; i < 7; ++i) {
    EXPECT_EQ(mujoco->damping()[i], robot.friction[static_cast<std::size_t>(i)].viscous);
    EXPECT_EQ(mujoco->frictionloss()[i], robot.friction[static_cast<std::size_t>(i)].coulomb);
    EXPECT_EQ(mujoco->armature()[i], robot.plant.armature[static_cast<std::size_t>(i)]);
  }
  // The controller's nominal model stays the URDF's (KDL): the plant's model() describes it.
  EXPECT_EQ(simulator->model().joint_names(), config::make_arm_model(robot)->joint_names());
  // `--plant rk4` on the same file: adaptarm's RK4 on the KDL model.
  config::RobotConfig rk4 = robot;
  config::select_plant_backend(rk4, "rk4");
  EXPECT_NE(dynamic_cast<const plant::ArmSimulator*>(sim::make_plant_simulator(rk4, 1e-4).get()), nullptr);
}

TEST_F(RobotFiles, PlantKeysAreCheckedWithTheFileAndKey) {
  EXPECT_NE(error_of("model: urdf\n" + three_link() + "plant: { damping: 0.1 }\n").find("plant.damping"), std::string::npos)
      << error_of("model: urdf\n" + three_link() + "plant: { damping: 0.1 }\n");
  EXPECT_NE(error_of("model: urdf\n" + three_link() + "plant: { damping: 0.1 }\n").find("only for backend: mujoco"),
            std::string::npos);
  EXPECT_NE(error_of("model: urdf\n" + three_link() + "plant: { backend: bullet }\n").find("plant.backend"),
            std::string::npos);
  EXPECT_NE(error_of("model: urdf\n" + three_link() + "plant: { backend: mujoco, armature: [1, 2] }\n").find("plant.armature"),
            std::string::npos);
  const std::string analytic = error_of("model: two_link_paper\nplant: { backend: mujoco }\n");
  EXPECT_NE(analytic.find("plant backend mujoco needs model: urdf"), std::string::npos) << analytic;
  const std::string stribeck =
      error_of("model: urdf\n" + three_link() + "friction: { coulomb: 0.2, stribeck: 0.1 }\nplant: { backend: mujoco }\n");
  EXPECT_NE(stribeck.find("friction[0].stribeck = 0.1"), std::string::npos) << stribeck;
  EXPECT_NE(stribeck.find("the MuJoCo plant has no Stribeck term"), std::string::npos) << stribeck;
  config::RobotConfig robot = config::load_robot_config(write("ok.yaml", "model: urdf\n" + three_link()));
  EXPECT_THROW(config::select_plant_backend(robot, "ode"), config::ConfigError);
}

TEST_F(RobotFiles, UnknownEffortIsGivenByTheRobotFilesEffortLimit) {
  std::string urdf;
  {
    std::ifstream in(kConfig + "/robots/three_link.urdf");
    urdf.assign(std::istreambuf_iterator<char>(in), {});
  }
  const std::string unknown = "effort=\"0\"";
  urdf.replace(urdf.find("effort=\"60\""), std::string("effort=\"60\"").size(), unknown);
  const std::string urdf_path = write("vendor.urdf", urdf);
  const std::string base = "model: urdf\nurdf: { file: " + urdf_path + ", base_link: base_link, tip_link: tool }\n";
  const std::string refused = error_of(base);
  EXPECT_NE(refused.find("joint 'elbow' <limit effort> = 0: the joint's effort limit is unknown; give the arm's "
                         "limits in the robot file as effort_limit"),
            std::string::npos)
      << refused;
  const config::RobotConfig robot = config::load_robot_config(write("limits.yaml", base + "effort_limit: [150, 120, 40]\n"));
  EXPECT_EQ(config::make_arm_model(robot)->limits().effort, Eigen::Vector3d(150, 120, 40));
  EXPECT_NE(error_of(base + "effort_limit: [150, 120]\n").find("effort_limit has 2 entries: expected 1 or 3"),
            std::string::npos);
}

TEST_F(RobotFiles, NonPhysicalInertiaIsAcceptedOnlyBehindTheFlagWithANote) {
  std::string urdf;
  {
    std::ifstream in(kConfig + "/robots/three_link.urdf");
    urdf.assign(std::istreambuf_iterator<char>(in), {});
  }
  // link 3 as it was shipped before: izz 0.03 > ixx + iyy.
  const std::string fixed = "iyy=\"0.02\" iyz=\"0\" izz=\"0.02\"";
  urdf.replace(urdf.find(fixed), fixed.size(), "iyy=\"0.02\" iyz=\"0\" izz=\"0.03\"");
  const std::string path = write("old_three_link.urdf", urdf);
  const std::string refused = error_of("model: urdf\nurdf: { file: " + path + ", base_link: base_link, tip_link: tool }\n");
  EXPECT_NE(refused.find("link 'link3' <inertial> <inertia> ixx 0.001, iyy 0.02, izz 0.03"), std::string::npos) << refused;
  EXPECT_NE(refused.find("breaks the triangle inequality"), std::string::npos) << refused;
  const config::RobotConfig robot = config::load_robot_config(write(
      "accepting.yaml",
      "model: urdf\nurdf: { file: " + path + ", base_link: base_link, tip_link: tool, accept_nonphysical_inertia: true }\n"));
  ASSERT_EQ(robot.notes.size(), 1u);
  EXPECT_NE(robot.notes[0].find("accepted (accept_nonphysical_inertia): link 'link3'"), std::string::npos) << robot.notes[0];
}

// KDL = MuJoCo on every URDF robot file shipped in config/robots (and below it: public arms
// included), as the robot file loads it (its gravity, its effort limits), with armature off
// (armature is what the MuJoCo plant adds on purpose). Relative to each quantity's largest
// entry; both engines are exact up to rounding.
TEST(MujocoAgreement, EveryShippedUrdfRobotFileEqualsKdl) {
  int arms = 0;
  for (const auto& entry : fs::recursive_directory_iterator(kConfig + "/robots")) {
    if (entry.path().extension() != ".yaml") continue;
    const config::RobotConfig robot = config::load_robot_config(entry.path().string());
    if (robot.model != "urdf") continue;
    plant::MujocoPlantOptions options = sim::mujoco_options(robot, 1e-4);
    options.armature = {0.0};
    const std::shared_ptr<const plant::ArmModel> kdl = config::make_arm_model(robot);
    const plant::MujocoSimulator mujoco(kdl, options);
    plant::ArmData data = kdl->make_data();
    const int n = kdl->dof();
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> angle(-M_PI, M_PI), speed(-2, 2);
    double worst_M = 0, worst_bias = 0;
    Eigen::MatrixXd M_kdl, M_mj;
    Eigen::VectorXd c, G, bias;
    for (int trial = 0; trial < 40; ++trial) {
      Eigen::VectorXd q(n), qd(n);
      for (int i = 0; i < n; ++i) q[i] = angle(rng), qd[i] = speed(rng);
      kdl->mass_matrix(data, q, M_kdl);
      kdl->coriolis_vector(data, q, qd, c);
      kdl->gravity(data, q, G);
      mujoco.dynamics(q, qd, M_mj, bias);
      worst_M = std::max(worst_M, (M_mj - M_kdl).cwiseAbs().maxCoeff() / M_kdl.cwiseAbs().maxCoeff());
      const Eigen::VectorXd kdl_bias = c + G;
      worst_bias = std::max(worst_bias, (bias - kdl_bias).cwiseAbs().maxCoeff() / kdl_bias.cwiseAbs().maxCoeff());
    }
    std::printf("[ agreement ] %s (%d joints): max relative error M %.2e, C q̇ + G %.2e\n",
                fs::relative(entry.path(), kConfig).c_str(), n, worst_M, worst_bias);
    EXPECT_LT(worst_M, 1e-9) << entry.path();
    EXPECT_LT(worst_bias, 1e-9) << entry.path();
    ++arms;
  }
  EXPECT_GE(arms, 4);  // two_link_paper_urdf, three_link, seven_dof, seven_dof_mujoco at least
}

// The MuJoCo plant under the closed loop: deterministic (two runs bit for bit, the premise of
// lockstep = sim), and the scenario's payload reaches it.
TEST(MujocoClosedLoop, RunsAreBitIdenticalAndThePayloadEventReachesThePlant) {
  config::RunConfig run = config::load_run_config(kConfig + "/runs/seven_dof_mujoco.yaml");
  run.scenario.duration = 3.0;  // through the payload at 2 s
  std::vector<double> first, second;
  const auto record = [](std::vector<double>& out) {
    return [&out](const sim::StepView& v) { out.insert(out.end(), v.plant.q().data(), v.plant.q().data() + 7); };
  };
  const sim::RunResult a = sim::run_closed_loop(run, record(first));
  const sim::RunResult b = sim::run_closed_loop(run, record(second));
  ASSERT_FALSE(a.failed()) << a.metrics.failure;
  EXPECT_EQ(a.steps, 3000u);
  EXPECT_EQ(first, second);
  EXPECT_EQ(a.final_q, b.final_q);

  config::RunConfig light = run;
  light.scenario.payloads.clear();
  const sim::RunResult c = sim::run_closed_loop(light);
  EXPECT_GT((c.final_q - a.final_q).cwiseAbs().maxCoeff(), 1e-6);  // 1 kg at the flange moves the arm
}

}  // namespace
}  // namespace adaptarm
