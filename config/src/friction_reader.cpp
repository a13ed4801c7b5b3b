#include "friction_reader.hpp"

namespace adaptarm::config::detail {
namespace {

plant::JointFriction read_friction(MapReader r) {
  plant::JointFriction f;
  f.coulomb = r.number_or("coulomb", 0, Bound::NonNegative);
  f.viscous = r.number_or("viscous", 0, Bound::NonNegative);
  f.stribeck = r.number_or("stribeck", 0, Bound::NonNegative);
  f.stribeck_velocity = r.number_or("stribeck_velocity", 0.1, Bound::Positive);
  r.finish();
  return f;
}

}  // namespace

std::vector<plant::JointFriction> read_joint_frictions(MapReader& r, const std::string& key, std::size_t dof) {
  if (!r.raw(key).IsSequence()) return std::vector<plant::JointFriction>(dof, read_friction(r.map(key)));
  std::vector<plant::JointFriction> out;
  auto list = r.list(key);
  if (list.size() != dof) {
    r.fail_value(key, "expected one mapping for every joint or a list of " + std::to_string(dof) + " (one per joint)",
                 std::to_string(list.size()) + " entries");
  }
  for (auto& item : list) out.push_back(read_friction(item));
  return out;
}

}  // namespace adaptarm::config::detail
