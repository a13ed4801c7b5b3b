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
#include "adaptarm/plant/urdf_arm.hpp"

namespace adaptarm::config {

/// Limits the supervisor's safety monitor enforces (SPEC §8); each list has 1 or dof entries,
/// empty = the model's limit (URDF) or none.
struct SafetyConfig {
  std::vector<double> torque, position_min, position_max, velocity, tracking_error;
};

/// Which simulator steps the arm (`plant:` in a robot file, or `--plant`): the controller's nominal
/// model is the robot's model whatever steps it.
struct PlantConfig {
  std::string backend = "rk4";  ///< "rk4" (plant::ArmSimulator on the model) | "mujoco" (plant::MujocoSimulator)
  /// mujoco: an MJCF file (absolute path) to step instead of the URDF chain; its joints must be the URDF's.
  std::string mjcf_file;
  std::string tip;  ///< mujoco + mjcf: the site or body carrying the last link's payload (default tip_link)
  std::string integrator = "euler";  ///< mujoco: "euler" | "rk4" | "implicit" (MuJoCo's integrators)
  /// mujoco: per-joint damping [N·m·s/rad], frictionloss [N·m], armature [kg·m²]; 0, 1 or dof
  /// entries. Empty damping/frictionloss: the robot's friction (viscous, Coulomb) with a URDF,
  /// the MJCF's own with an MJCF; empty armature: 0 (URDF) or the MJCF's.
  std::vector<double> damping, frictionloss, armature;
  /// The friction the plant steps with when it is not the robot file's (a model error the
  /// controllers are not told: a run file's `plant_friction:`, a campaign's
  /// nominal_friction_error), one per joint; empty: RobotConfig::friction. Set with set_plant_friction.
  std::vector<plant::JointFriction> friction;
};

struct RobotConfig {
  std::string name;
  std::string source_file;           ///< the YAML it came from (for messages)
  std::string model = "two_link_paper";  ///< "two_link_paper" | "urdf"
  plant::TwoLinkParams two_link;     ///< model == two_link_paper
  std::string urdf_file;             ///< model == urdf: absolute path (resolved from the YAML's dir)
  std::string base_link, tip_link;   ///< model == urdf: the serial chain to control
  std::array<double, 3> gravity{0, 0, -9.81};  ///< model == urdf: in the base frame [m/s²]
  /// model == urdf (urdf.accept_nonphysical_inertia): keep an inertia no rigid body has, with a note.
  bool accept_nonphysical_inertia = false;
  /// What loading the model noted without refusing it (joints off the chain, an accepted
  /// inertia): the processes print each once at start.
  std::vector<std::string> notes;
  int dof = 2;                       ///< joints of the chain (known after loading the model)
  /// The robot file's friction, size dof: the nominal every controller is given (make_friction),
  /// and the plant's too unless plant.friction says otherwise (plant_friction).
  std::vector<plant::JointFriction> friction;
  /// Torque disturbances that are part of the plant itself (the paper's T_d = 0.5 sin t).
  std::vector<plant::DisturbanceProfile> disturbances;
  /// Optional override of the model's effort limits [N·m], 1 or dof entries: a URDF model's
  /// limits become these (required when the URDF says effort="0", unknown), so the plant's clamp,
  /// the supervisor and the controllers all use them.
  std::vector<double> effort_limit;
  SafetyConfig safety;
  PlantConfig plant;
};

/// Loads and checks a robot file; a URDF model is loaded here too, to learn dof and check it.
RobotConfig load_robot_config(const std::string& path);
/// The dynamics model of a robot (fresh instance each call).
std::unique_ptr<plant::ArmModel> make_arm_model(const RobotConfig& robot);
/// A URDF robot's model with what another engine needs of it (chain text, payload sites).
plant::UrdfArm load_urdf_arm(const RobotConfig& robot);
/// Selects the plant backend ("rk4" | "mujoco", the `--plant` flag), checking that the robot can
/// have it: MuJoCo needs a URDF model (the controller's nominal) and has no Stribeck term (in the
/// friction it steps, plant_friction()), and its plant.damping/frictionloss exclude plant.friction.
/// Throws ConfigError naming the robot file.
void select_plant_backend(RobotConfig& robot, const std::string& backend);
/// The robot file's friction: the controllers' nominal.
plant::FrictionModel make_friction(const RobotConfig& robot);
/// The friction the plant steps with: plant.friction, else the robot file's.
const std::vector<plant::JointFriction>& plant_friction(const RobotConfig& robot);
/// Gives the plant its own friction (size dof), checked against the backend as select_plant_backend
/// does. Throws ConfigError naming the robot file.
void set_plant_friction(RobotConfig& robot, std::vector<plant::JointFriction> friction);

}  // namespace adaptarm::config
