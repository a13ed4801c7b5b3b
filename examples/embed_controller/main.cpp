// Your control loop, adaptarm's controller: RBF-SMC (config/controllers/rbf_smc.yaml) tracks the
// paper's reference on the two-link arm. The simulated arm stands in for your robot: replace
// arm.q()/arm.qd() by your encoders and arm.step(tau, dt) by your torque command.
//   embed_controller [CONFIG_DIR]     (default: the installed share/adaptarm/config)
#include <adaptarm/config/controller_config.hpp>
#include <adaptarm/config/robot_config.hpp>
#include <adaptarm/controller/controller.hpp>
#include <adaptarm/plant/simulator.hpp>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

using namespace adaptarm;

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : ADAPTARM_CONFIG_DIR;
  const config::RobotConfig robot = config::load_robot_config(dir + "/robots/two_link_paper.yaml");
  const double dt = 1e-3, duration = 10.0;
  auto model = config::make_arm_model(robot);
  const plant::FrictionModel friction = config::make_friction(robot);
  // The file leaves Λ, K, K_s open: they are derived from this arm's inertia at this period
  // (and explicit ones checked against the discrete-time bound).
  const auto controller = controller::make_controller(
      controller::resolve_for_arm(config::load_controller_config(dir + "/controllers/rbf_smc.yaml", robot.dof),
                               *model, &friction, dt),
      robot.dof, std::shared_ptr<const plant::ArmModel>(config::make_arm_model(robot)));  // its G(q(0)) holds the start

  plant::ArmSimulator arm(std::move(model), friction);
  for (const auto& d : robot.disturbances) arm.disturbances().add(d);  // the paper's T_d
  arm.reset(Eigen::Vector2d(0.3, -0.3), Eigen::Vector2d::Zero());

  const auto trajectory = controller::SineTrajectory::paper(robot.dof);  // q_d = 0.5 sin t
  controller::Reference ref(robot.dof);
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(robot.dof);
  double sum_sq = 0;  // Σ |e|² over the last 5 s
  int samples = 0;
  for (int k = 0; k * dt < duration; ++k) {
    const double t = k * dt;
    trajectory.evaluate(t, ref);
    const auto status = controller->step(t, arm.q(), arm.qd(), ref, dt, tau);
    if (status != controller::StepStatus::Ok) {
      std::fprintf(stderr, "controller step at t = %g s: %s\n", t, std::string(to_string(status)).c_str());
      return 1;
    }
    arm.step(tau, dt);  // your robot: send tau, wait for the next period
    if (t >= duration - 5.0) {
      sum_sq += controller->telemetry().e.squaredNorm();
      ++samples;
    }
  }
  trajectory.evaluate(duration, ref);
  std::printf("final tracking error |e| = %.3e rad after %.0f s (RMS over the last 5 s: %.3e rad)\n",
              (ref.q - arm.q()).norm(), duration, std::sqrt(sum_sq / samples));
  return 0;
}
