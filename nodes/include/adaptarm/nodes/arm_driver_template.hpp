#pragma once
// A starting point for a real arm's driver (docs/arm-driver.md): copy this class, keep the
// method contracts of ArmInterface, and replace each `// your arm:` line with your SDK's call.
// It compiles as it is (tests/nodes build it) and behaves as an arm that never moves, so the
// arm node can be run against it before any hardware is attached. A real arm implements
// ArmInterface only: no SimulatedArm, so the node refuses simulated disturbances, payload
// changes and faults for it before the run starts.
#include <string>

#include "adaptarm/nodes/arm_interface.hpp"

namespace adaptarm::nodes {

class TemplateArmDriver final : public ArmInterface {
 public:
  /// dof: the arm's joints; effort_limit [N·m] per joint (from its datasheet or URDF).
  TemplateArmDriver(int dof, double period_s, Eigen::VectorXd effort_limit)
      : period_s_(period_s), limits_{std::move(effort_limit)}, q_(Eigen::VectorXd::Zero(dof)),
        qd_(Eigen::VectorXd::Zero(dof)), tau_(Eigen::VectorXd::Zero(dof)) {}
  ~TemplateArmDriver() override {
    // your arm: disconnect. The node deactivates the arm at the end of a run; a real driver's own
    // watchdog should brake it too when commands stop (a driver process that dies cannot).
  }

  std::string describe() const override { return "template arm driver"; }
  int dof() const override { return static_cast<int>(q_.size()); }
  const ArmLimits& limits() const override { return limits_; }

  void configure() override {
    // your arm: connect, read its limits and the first state (q_, qd_); stay on the brakes.
  }
  void activate() override {
    // your arm: switch to torque mode; the brakes are released by the first write_torque().
    active_ = true;
  }
  void deactivate() override {
    // your arm: engage the brakes, torque mode off.
    active_ = false;
  }

  std::uint64_t seq() const override { return seq_; }
  /// your arm: the timestamp of the reading, on the clock the stack runs on (monotonic).
  double time_s() const override { return static_cast<double>(seq_) * period_s_; }
  const Eigen::VectorXd& q() const override { return q_; }
  const Eigen::VectorXd& qd() const override { return qd_; }
  const Eigen::VectorXd& applied_torque() const override { return tau_; }

  void write_torque(const Eigen::VectorXd& tau) override {
    tau_ = tau;  // your arm: send τ (already within limits()); the realtime loop calls this once per period, on time
    read_state();
  }
  void brake() override {
    tau_.setZero();  // your arm: engage the holding brakes (or hold position) for this period
    qd_.setZero();
    read_state();
  }

  bool active() const { return active_; }

 private:
  void read_state() {
    ++seq_;  // your arm: read q and q̇ (joint encoders) into q_ and qd_
  }

  double period_s_;
  ArmLimits limits_;
  Eigen::VectorXd q_, qd_, tau_;
  std::uint64_t seq_ = 0;
  bool active_ = false;
};

}  // namespace adaptarm::nodes
