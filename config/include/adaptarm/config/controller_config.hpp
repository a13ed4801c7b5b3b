#pragma once
// Controller files: config/controllers/*.yaml → controller::ControllerConfig.
#include <string>

#include "adaptarm/controller/config.hpp"

namespace adaptarm::config {

/// Loads and checks a controller file for an arm of `dof` joints (per-joint lists must have 1 or
/// dof entries). Unknown keys, wrong types, non-positive gains are ConfigErrors.
controller::ControllerConfig load_controller_config(const std::string& path, int dof);

}  // namespace adaptarm::config
