#include "adaptarm/config/robot_config.hpp"

#include <Eigen/Core>

#include "adaptarm/config/config_error.hpp"
#include "adaptarm/plant/urdf_arm.hpp"
#include "disturbance_reader.hpp"
#include "yaml_reader.hpp"

namespace adaptarm::config {
namespace {

using detail::Bound;
using detail::MapReader;

plant::JointFriction read_friction(MapReader r) {
  plant::JointFriction f;
  f.coulomb = r.number_or("coulomb", 0, Bound::NonNegative);
  f.viscous = r.number_or("viscous", 0, Bound::NonNegative);
  f.stribeck = r.number_or("stribeck", 0, Bound::NonNegative);
  f.stribeck_velocity = r.number_or("stribeck_velocity", 0.1, Bound::Positive);
  r.finish();
  return f;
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
    u.finish();
    try {
      robot.dof = make_arm_model(robot)->dof();
    } catch (const std::exception& e) {
      throw ConfigError(robot.source_file + ": key 'urdf.file': cannot load '" + robot.urdf_file + "': " + e.what());
    }
  }
  const auto n = static_cast<size_t>(robot.dof);
  // friction: one mapping for all joints, or a list of one per joint.
  if (r.has("friction") && r.raw("friction").IsSequence()) {
    auto list = r.list("friction");
    if (list.size() != n) {
      r.fail_value("friction", "expected 1 or " + std::to_string(n) + " entries",
                   std::to_string(list.size()));
    }
    for (auto& item : list) robot.friction.push_back(read_friction(item));
  } else {
    const plant::JointFriction f = r.has("friction") ? read_friction(r.map("friction")) : plant::JointFriction{};
    robot.friction.assign(n, f);
  }
  for (auto& d : r.list_or_empty("disturbances")) {
    robot.disturbances.push_back(detail::read_disturbance(d, robot.dof));
  }
  robot.effort_limit = r.numbers_or("effort_limit", {}, Bound::Positive, {1, n});
  if (auto sr = r.optional_map("safety")) {
    robot.safety.torque = sr->numbers_or("torque", {}, Bound::Positive, {1, n});
    robot.safety.position_min = sr->numbers_or("position_min", {}, Bound::Any, {1, n});
    robot.safety.position_max = sr->numbers_or("position_max", {}, Bound::Any, {1, n});
    robot.safety.velocity = sr->numbers_or("velocity", {}, Bound::Positive, {1, n});
    robot.safety.tracking_error = sr->numbers_or("tracking_error", {}, Bound::Positive, {1, n});
    sr->finish();
  }
}

}  // namespace

RobotConfig load_robot_config(const std::string& path) {
  return detail::read_config_file<RobotConfig>(path, read_robot);
}

std::unique_ptr<plant::ArmModel> make_arm_model(const RobotConfig& robot) {
  if (robot.model == "two_link_paper") return std::make_unique<plant::TwoLinkPaperArm>(robot.two_link);
  return plant::load_urdf_arm(robot.urdf_file, robot.base_link, robot.tip_link,
                              Eigen::Vector3d(robot.gravity[0], robot.gravity[1], robot.gravity[2]));
}

plant::FrictionModel make_friction(const RobotConfig& robot) { return plant::FrictionModel(robot.friction); }

}  // namespace adaptarm::config
