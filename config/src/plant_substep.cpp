#include "adaptarm/config/plant_substep.hpp"

#include <cmath>
#include <sstream>

#include "adaptarm/controller/arm_scales.hpp"
#include "adaptarm/plant/simulator.hpp"

namespace adaptarm::config {

namespace {
// The steepest slope of the Stribeck term f_s e^{−(v/v_s)²}: at v = v_s/√2, f_s·√2·e^{−1/2}/v_s.
double stribeck_slope(const plant::JointFriction& f) {
  return f.stribeck > 0 ? f.stribeck * std::sqrt(2.0) * std::exp(-0.5) / f.stribeck_velocity : 0.0;
}
}  // namespace

std::string PlantSubstep::describe() const {
  std::ostringstream out;
  out << (backend_default ? "sub-step " : "RK4 sub-step ") << substep * 1e3 << " ms (" << per_period << " per control period), ";
  if (backend_default) {
    out << "the MuJoCo backend's default; plant_substep in the run file or --substep overrides it";
  } else if (derived) {
    out << "derived from the arm's fastest mode " << fastest_rate << "/s";
    if (joint >= 0) out << " (joint " << joint + 1 << ")";
    out << "; plant_substep in the run file or --substep overrides it";
  } else {
    out << "as given (plant_substep / --substep)";
  }
  return out.str();
}

PlantSubstep derive_plant_substep(const RobotConfig& robot, const controller::ControllerConfig* controller,
                                  double control_period) {
  if (robot.plant.backend != "rk4") {  // MuJoCo's integrators are not RK4: their own timestep
    PlantSubstep result = explicit_plant_substep(1e-4, control_period);
    result.derived = true;
    result.backend_default = true;
    return result;
  }
  const plant::FrictionModel friction = make_friction(robot);
  controller::ArmScales scales;
  if (controller && controller->arm.known()) {
    scales = controller->arm;
  } else {
    scales = controller::sample_arm(*make_arm_model(robot), &friction);
  }
  controller::FrameGains gains;
  if (controller) gains = controller::make_frame_gains(controller->frame, scales.dof());
  const std::vector<plant::JointFriction>& stepped = plant_friction(robot);
  PlantSubstep result;
  result.derived = true;
  for (int i = 0; i < scales.dof(); ++i) {
    double damping = 0;  // N·m·s/rad acting on joint i's speed
    if (controller) {
      damping += gains.K[i];
      if (gains.boundary_layer != controller::BoundaryLayer::Sign) damping += gains.Ks[i] / gains.phi;
    }
    if (!stepped.empty()) {  // the plant integrates its own friction (plant.friction, else the robot file's)
      const plant::JointFriction& f = stepped[static_cast<std::size_t>(i)];
      damping += f.viscous + stribeck_slope(f);
    }
    const double rate = damping / scales.effective_inertia[i];
    if (rate > result.fastest_rate) {
      result.fastest_rate = rate;
      result.joint = i;
    }
  }
  result.substep = plant::substep_for_rate(result.fastest_rate, control_period);
  result.per_period = static_cast<int>(std::lround(control_period / result.substep));
  return result;
}

PlantSubstep explicit_plant_substep(double substep, double control_period) {
  PlantSubstep result;
  result.substep = substep;
  result.per_period = static_cast<int>(std::ceil(control_period / substep * (1 - 1e-9)));
  return result;
}

}  // namespace adaptarm::config
