#pragma once
// Reading per-joint friction; shared by robot files (`friction:`, the controllers' nominal and the
// plant's) and run files (`plant_friction:`, the plant's own when it differs from the nominal).
#include <cstddef>
#include <string>
#include <vector>

#include "adaptarm/plant/friction.hpp"
#include "yaml_reader.hpp"

namespace adaptarm::config::detail {

/// `key` of `r`: one mapping {coulomb, viscous, stribeck, stribeck_velocity} for every joint, or a
/// list of `dof` such mappings. Coulomb, viscous, Stribeck ≥ 0 [N·m, N·m·s/rad, N·m], Stribeck
/// velocity > 0 [rad/s] (default 0.1); errors name the file, the key (e.g. friction[2].coulomb) and the value.
std::vector<plant::JointFriction> read_joint_frictions(MapReader& r, const std::string& key, std::size_t dof);

}  // namespace adaptarm::config::detail
