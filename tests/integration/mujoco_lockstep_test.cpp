// The MuJoCo plant over DDS: a lockstep run (recorder, supervisor, plant, controller processes)
// whose robot file selects `plant: { backend: mujoco }`, with a payload and a disturbance sent by
// the supervisor, records the very states `adaptarm sim` computes with the same backend, bit for
// bit; and `--set plant=mujoco` on a robot file without the key does the same.
#include <gtest/gtest.h>

#include <fstream>

#include "stack_harness.hpp"

namespace adaptarm::testing {
namespace {

struct MujocoCase {
  std::string name;
  std::string robot;  // robot file
  std::vector<std::string> launch_extra;  // e.g. --set plant=mujoco
  std::string sim_robot;  // the robot file the in-process reference uses (with the backend in it)
  int domain;
};

std::string write_files(const TempDir& dir, const MujocoCase& c, const std::string& robot) {
  // 2 s of the 7-DOF MuJoCo case: the payload at 1 s, the disturbance from 1.5 s, both over DDS.
  std::ofstream(dir.file("scenario.yaml"))
      << "name: mujoco_lockstep\nduration: 2.0\n"
      << "initial: { q: [0.05, 0.35, -0.35, 0.35, -0.15, 0.35, 0.05], qd: [0.0] }\n"
      << "trajectory: { type: sine, amplitude: [0.3, 0.2, 0.3, 0.2, 0.3, 0.2, 0.3], omega: [0.8, 0.9, 1.0, 1.1, 1.2, "
         "1.3, 1.4], offset: [0.0, 0.4, -0.4, 0.4, -0.2, 0.4, 0.0] }\n"
      << "payloads: [{ at: 1.0, link: 6, mass: 1.0 }]\n"
      << "disturbances: [{ id: d, kind: sine, amplitude: [1.9, 16.0, 0.6, 2.6, 0.06, 0.038, 0.005], omega: 10.0, start: 1.5 }]\n";
  const std::string run = dir.file(c.name + "_run.yaml");
  std::ofstream(run) << "robot: " << robot << "\ncontroller: " << config_dir() << "/controllers/rbf_smc.yaml\n"
                     << "scenario: " << dir.file("scenario.yaml") << "\ncontrol_period: 0.001\nplant_substep: 0.0001\n";
  return run;
}

class MujocoLockstep : public ::testing::TestWithParam<MujocoCase> {};

TEST_P(MujocoLockstep, RecordedStatesEqualMujocoSimBitForBit) {
  const MujocoCase c = GetParam();
  TempDir dir;
  const std::string run = write_files(dir, c, c.robot);
  const std::string stack = dir.file("stack.yaml");
  std::ofstream(stack) << "name: mujoco_lockstep\ndefaults:\n  run: " << run << "\n  domain: \"" << test_domain(c.domain)
                       << "\"\n  mode: lockstep\nenvironment: { ADAPTARM_DDS: cyclonedds }\nprocesses:\n"
                       << "  - { name: recorder, verb: record, args: [--output, " << dir.file("run.mcap") << "] }\n"
                       << "  - { name: supervisor, verb: supervisor, ends_run: true }\n"
                       << "  - { name: plant, verb: plant, args: [--wait-for-supervisor] }\n"
                       << "  - { name: controller, verb: controller }\n";
  std::vector<std::string> args{"launch", stack, "--grace", "5"};
  args.insert(args.end(), c.launch_extra.begin(), c.launch_extra.end());
  const int rc = run_adaptarm(args, dir.file("launch.log"), 150);
  ASSERT_EQ(rc, 0) << read_file(dir.file("launch.log"));
  // The reference: `sim` of the same run with the backend in its robot file.
  std::string sim_robot = c.sim_robot;
  if (sim_robot.empty()) {  // the launched robot file plus `plant: { backend: mujoco }`
    std::string text = read_file(c.robot);
    const std::string relative = "file: seven_dof.urdf";
    text.replace(text.find(relative), relative.size(), "file: " + config_dir() + "/robots/seven_dof.urdf");
    sim_robot = dir.file("robot_mujoco.yaml");
    std::ofstream(sim_robot) << text << "plant: { backend: mujoco }\n";
  }
  const std::string reference = write_files(dir, {c.name + "_ref", "", {}, "", 0}, sim_robot);
  const SimComparison comparison = compare_with_sim(reference, dir.file("run.mcap"), 2.0);
  EXPECT_TRUE(comparison.equal()) << comparison.summary() << "\n" << read_file(dir.file("launch.log"));
  EXPECT_EQ(comparison.states, comparison.expected);
}

const std::string kMujocoRobot = config_dir() + "/robots/seven_dof_mujoco.yaml";

INSTANTIATE_TEST_SUITE_P(
    Backends, MujocoLockstep,
    ::testing::Values(MujocoCase{"robot_file", kMujocoRobot, {}, kMujocoRobot, 91},
                      // --set reaches every process; only the plant steps the arm. seven_dof.yaml has
                      // the same friction and no armature: the reference is seven_dof_mujoco without it.
                      MujocoCase{"set_flag", config_dir() + "/robots/seven_dof.yaml", {"--set", "plant=mujoco"}, "", 92}),
    [](const auto& param) { return param.param.name; });

}  // namespace
}  // namespace adaptarm::testing
