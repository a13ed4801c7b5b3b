#include "adaptarm/config/robot_config.hpp"

#include <Eigen/Core>

#include "adaptarm/config/config_error.hpp"
#include "adaptarm/plant/urdf_arm.hpp"
#include "disturbance_reader.hpp"
#include "friction_reader.hpp"
#include "yaml_reader.hpp"

namespace adaptarm::config {
namespace {

using detail::Bound;
using detail::MapReader;

void read_plant(MapReader p, RobotConfig& robot) {
  PlantConfig& plant = robot.plant;
  plant.backend = p.choice_or("backend", plant.backend, {"rk4", "mujoco"});
  const bool mujoco = plant.backend == "mujoco";
  for (const char* key : {"mjcf", "tip", "integrator", "damping", "frictionloss", "armature"}) {
    if (!mujoco && p.has(key)) p.fail(key, "only for backend: mujoco");
  }
  if (p.has("mjcf")) plant.mjcf_file = p.resolve_path(p.string("mjcf"));
  plant.tip = p.string_or("tip", robot.tip_link);
  if (p.has("tip") && plant.mjcf_file.empty()) p.fail("tip", "only with mjcf (a URDF's tip is urdf.tip_link)");
  plant.integrator = p.choice_or("integrator", plant.integrator, {"euler", "rk4", "implicit"});
  const std::vector<size_t> sizes{1, static_cast<size_t>(robot.dof)};
  plant.damping = p.numbers_or("damping", {}, Bound::NonNegative, sizes);
  plant.frictionloss = p.numbers_or("frictionloss", {}, Bound::NonNegative, sizes);
  plant.armature = p.numbers_or("armature", {}, Bound::NonNegative, sizes);
  p.finish();
}

void read_robot(MapReader& r, RobotConfig& robot) {
  robot.name = r.string_or("name", "robot");
  robot.model = r.choice("model", {"two_link_paper", "urdf"});
  if (robot.model == "two_link_paper") {
    if (auto p = r.optional_map("two_link")) {
      robot.two_link.m1 = p->number_or("m1", robot.two_link.m1, Bound::Positive);
      robot.two_link.m2 = p->number_or("m2", robot.two_link.m2, Bound::Positive);
      robot.two_link.l1 = p->number_or("l1", robot.two_link.l1, Bound::Positive);
      robot.two_link.l2 = p->number_or("l2", robot.two_link.l2, Bound::Positive);
      robot.two_link.g = p->number_or("g", robot.two_link.g, Bound::NonNegative);
      robot.two_link.paper_typo_g1 = p->boolean_or("paper_typo_g1", false);
      p->finish();
    }
    robot.dof = 2;
  } else {
    auto u = r.map("urdf");
    robot.urdf_file = u.resolve_path(u.string("file"));
    robot.base_link = u.string("base_link");
    robot.tip_link = u.string("tip_link");
    const auto g = u.numbers_or("gravity", {0, 0, -9.81}, Bound::Any, {3});
    robot.gravity = {g[0], g[1], g[2]};
    robot.accept_nonphysical_inertia = u.boolean_or("accept_nonphysical_inertia", false);
    u.finish();
    // The URDF's unknown efforts (effort="0") need these before the model loads; their count is
    // checked against the chain's joints by the loader.
    robot.effort_limit = r.numbers_or("effort_limit", {}, Bound::Positive);
    try {
      plant::UrdfArm arm = load_urdf_arm(robot);
      robot.dof = arm.model->dof();
      robot.notes = std::move(arm.notes);
    } catch (const std::exception& e) {
      throw ConfigError(robot.source_file + ": key 'urdf.file': cannot load '" + robot.urdf_file + "': " + e.what());
    }
  }
  const auto n = static_cast<size_t>(robot.dof);
  robot.friction = r.has("friction") ? detail::read_joint_frictions(r, "friction", n)
                                     : std::vector<plant::JointFriction>(n, plant::JointFriction{});
  for (auto& d : r.list_or_empty("disturbances")) {
    robot.disturbances.push_back(detail::read_disturbance(d, robot.dof));
  }
  if (robot.model != "urdf") robot.effort_limit = r.numbers_or("effort_limit", {}, Bound::Positive, {1, n});
  if (auto sr = r.optional_map("safety")) {
    robot.safety.torque = sr->numbers_or("torque", {}, Bound::Positive, {1, n});
    robot.safety.position_min = sr->numbers_or("position_min", {}, Bound::Any, {1, n});
    robot.safety.position_max = sr->numbers_or("position_max", {}, Bound::Any, {1, n});
    robot.safety.velocity = sr->numbers_or("velocity", {}, Bound::Positive, {1, n});
    robot.safety.tracking_error = sr->numbers_or("tracking_error", {}, Bound::Positive, {1, n});
    sr->finish();
  }
  if (auto p = r.optional_map("plant")) read_plant(*p, robot);
  select_plant_backend(robot, robot.plant.backend);
}

// What MuJoCo steps (damping + frictionloss) can be the plant's friction: no Stribeck term in it,
// and a plant.friction of its own not beside the robot file's explicit plant.damping/frictionloss
// (two answers to one question). The nominal of a plant with its own friction is the controllers' only.
void check_mujoco_friction(const RobotConfig& robot) {
  const bool own = !robot.plant.friction.empty();
  if (own && (!robot.plant.damping.empty() || !robot.plant.frictionloss.empty())) {
    throw ConfigError(robot.source_file + ": plant.damping/frictionloss set MuJoCo's friction, and so does the plant friction "
                      "given beside the robot file (a run's plant_friction, a campaign's nominal_friction_error): "
                      "give one of them");
  }
  const std::vector<plant::JointFriction>& stepped = own ? robot.plant.friction : robot.friction;
  for (std::size_t i = 0; i < stepped.size(); ++i) {
    if (stepped[i].stribeck != 0) {
      throw ConfigError(robot.source_file + ": " +
                        (own ? "plant friction of joint " + std::to_string(i + 1) + ": stribeck"
                             : "friction[" + std::to_string(i) + "].stribeck") +
                        " = " + std::to_string(stepped[i].stribeck) +
                        ": the MuJoCo plant has no Stribeck term (its friction is damping + frictionloss); "
                        "set it to 0 or use plant backend rk4");
    }
  }
}

}  // namespace

RobotConfig load_robot_config(const std::string& path) {
  return detail::read_config_file<RobotConfig>(path, read_robot);
}

std::unique_ptr<plant::ArmModel> make_arm_model(const RobotConfig& robot) {
  if (robot.model == "two_link_paper") return std::make_unique<plant::TwoLinkPaperArm>(robot.two_link);
  return load_urdf_arm(robot).model;
}

plant::UrdfArm load_urdf_arm(const RobotConfig& robot) {
  plant::UrdfArmOptions options;
  options.gravity = Eigen::Vector3d(robot.gravity[0], robot.gravity[1], robot.gravity[2]);
  options.effort_limit = robot.effort_limit;
  options.accept_nonphysical_inertia = robot.accept_nonphysical_inertia;
  return plant::load_urdf(robot.urdf_file, robot.base_link, robot.tip_link, options);
}

void select_plant_backend(RobotConfig& robot, const std::string& backend) {
  if (backend != "rk4" && backend != "mujoco") {
    throw ConfigError(robot.source_file + ": plant backend '" + backend + "': expected rk4 or mujoco");
  }
  if (backend == "mujoco") {
    if (robot.model != "urdf") {
      throw ConfigError(robot.source_file + ": plant backend mujoco needs model: urdf (the controller's nominal "
                        "model, and the arm MuJoCo loads unless plant.mjcf names another), got model: " + robot.model);
    }
    check_mujoco_friction(robot);
  }
  robot.plant.backend = backend;
}

plant::FrictionModel make_friction(const RobotConfig& robot) { return plant::FrictionModel(robot.friction); }

const std::vector<plant::JointFriction>& plant_friction(const RobotConfig& robot) {
  return robot.plant.friction.empty() ? robot.friction : robot.plant.friction;
}

void set_plant_friction(RobotConfig& robot, std::vector<plant::JointFriction> friction) {
  if (friction.size() != static_cast<std::size_t>(robot.dof)) {
    throw ConfigError(robot.source_file + ": plant friction for " + std::to_string(friction.size()) + " joints, the arm has " +
                      std::to_string(robot.dof));
  }
  robot.plant.friction = std::move(friction);
  if (robot.plant.backend == "mujoco") check_mujoco_friction(robot);
}

}  // namespace adaptarm::config
