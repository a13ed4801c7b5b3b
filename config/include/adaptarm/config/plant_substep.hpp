#pragma once
// The RK4 sub-step of a run that does not fix one: from the arm's fastest mode (docs/plant.md,
// "Sub-step").
#include <string>

#include "adaptarm/config/robot_config.hpp"
#include "adaptarm/controller/config.hpp"

namespace adaptarm::config {

struct PlantSubstep {
  double substep = 1e-4;    ///< RK4 step [s]
  int per_period = 10;      ///< sub-steps per control period
  double fastest_rate = 0;  ///< the fastest mode ω [1/s]
  int joint = -1;           ///< the joint it is on (0-based), −1 = none
  bool derived = false;     ///< false: the run file's (or a flag's) plant_substep
  bool backend_default = false;  ///< derived = the backend's own default (MuJoCo: not RK4's rule)

  /// One line for a log: the step, how many per period, and where it comes from.
  std::string describe() const;
};

/// The sub-step for `robot` at `control_period`: per joint i the rate
/// ω_i = (K_i + K_s,i/φ + f_v,i + 0.86·f_s,i/v_s,i) / m_eff,i — the law's feedback (its frame gains;
/// K_s/φ only with a smooth boundary layer) and the friction's viscous and Stribeck slopes over the
/// joint's effective inertia (min over the workspace sample of 1/(M⁻¹)_ii) — and
/// plant::substep_for_rate(max_i ω_i). `controller` (resolved for the robot) may be null: the arm
/// and its friction alone. The rule is RK4's: a robot on the MuJoCo backend gets its 0.1 ms.
PlantSubstep derive_plant_substep(const RobotConfig& robot, const controller::ControllerConfig* controller,
                                  double control_period);

/// An explicit sub-step (a run file's plant_substep, a flag) described the same way.
PlantSubstep explicit_plant_substep(double substep, double control_period);

}  // namespace adaptarm::config
