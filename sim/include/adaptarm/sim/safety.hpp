#pragma once
// The safety limits of a robot file, shared by `adaptarm sim` and the supervisor process so an
// in-process run fails exactly where the distributed run would be e-stopped.
#include "adaptarm/config/robot_config.hpp"
#include "adaptarm/supervisor/safety_monitor.hpp"

namespace adaptarm::sim {

/// The robot's safety section, else the model's URDF limits, else none (±inf).
supervisor::SafetyLimits safety_limits_for(const config::RobotConfig& robot);

}  // namespace adaptarm::sim
