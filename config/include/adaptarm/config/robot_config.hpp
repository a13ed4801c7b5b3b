#pragma once
// The arm a run simulates or drives: config/robots/*.yaml.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "adaptarm/plant/arm_model.hpp"
#include "adaptarm/plant/disturbance.hpp"
#include "adaptarm/plant/friction.hpp"
#include "adaptarm/plant/two_link_paper_arm.hpp"

namespace adaptarm::config {

/// Limits the supervisor's safety monitor enforces (SPEC §8); each list has 1 or dof entries,
/// empty = the model's limit (URDF) or none.
struct SafetyConfig {
  std::vector<double> torque, position_min, position_max, velocity, tracking_error;
};

struct RobotConfig {
  std::string name;
  std::string source_file;           ///< the YAML it came from (for messages)
  std::string model = "two_link_paper";  ///< "two_link_paper" | "urdf"
  plant::TwoLinkParams two_link;     ///< model == two_link_paper
  std::string urdf_file;             ///< model == urdf: absolute path (resolved from the YAML's dir)
  std::string base_link, tip_link;   ///< model == urdf: the serial chain to control
  std::array<double, 3> gravity{0, 0, -9.81};  ///< model == urdf: in the base frame [m/s²]
  int dof = 2;                       ///< joints of the chain (known after loading the model)
  std::vector<plant::JointFriction> friction;  ///< size dof
  /// Torque disturbances that are part of the plant itself (the paper's T_d = 0.5 sin t).
  std::vector<plant::DisturbanceProfile> disturbances;
  std::vector<double> effort_limit;  ///< optional override of the model's effort limits [N·m]
  SafetyConfig safety;
};

/// Loads and checks a robot file; a URDF model is loaded here too, to learn dof and check it.
RobotConfig load_robot_config(const std::string& path);
/// The dynamics model of a robot (fresh instance each call).
std::unique_ptr<plant::ArmModel> make_arm_model(const RobotConfig& robot);
plant::FrictionModel make_friction(const RobotConfig& robot);

}  // namespace adaptarm::config
