#pragma once
// A starting point for a real arm's driver (docs/arm-driver.md): copy this class, keep the
// method contracts of ArmBackend, and replace each `// your arm:` line with your SDK's call.
// It compiles as it is (tests/nodes build it) and behaves as an arm that never moves, so the
// arm node can be run against it before any hardware is attached.
#include <string>

#include "adaptarm/nodes/arm_backend.hpp"

namespace adaptarm::nodes {

class TemplateArmDriver final : public ArmBackend {
 public:
  /// dof: the arm's joints; effort_limit [N·m] per joint (from its datasheet or URDF).
  TemplateArmDriver(int dof, double period_s, Eigen::VectorXd effort_limit)
      : period_s_(period_s), limit_(std::move(effort_limit)), q_(Eigen::VectorXd::Zero(dof)),
        qd_(Eigen::VectorXd::Zero(dof)), tau_(Eigen::VectorXd::Zero(dof)) {
    // your arm: connect, switch to torque mode, release nothing yet (stay on the brakes).
  }
  ~TemplateArmDriver() override {
    // your arm: engage the brakes and disconnect. The node never relies on this: it brakes itself
    // when commands stop, and a real driver's own watchdog should too.
  }

  std::string describe() const override { return "template arm driver"; }
  int dof() const override { return static_cast<int>(q_.size()); }
  std::uint64_t seq() const override { return seq_; }
  /// your arm: the timestamp of the reading, on the clock the stack runs on (monotonic).
  double time_s() const override { return static_cast<double>(seq_) * period_s_; }
  const Eigen::VectorXd& q() const override { return q_; }
  const Eigen::VectorXd& qd() const override { return qd_; }
  const Eigen::VectorXd& applied_torque() const override { return tau_; }

  void clamp_to_effort(Eigen::VectorXd& tau) const override { tau = tau.cwiseMax(-limit_).cwiseMin(limit_); }
  void apply_torque(const Eigen::VectorXd& tau) override {
    tau_ = tau;  // your arm: send τ; the realtime loop calls this once per period, on time
    read_state();
  }
  void brake() override {
    tau_.setZero();  // your arm: engage the holding brakes (or hold position) for this period
    qd_.setZero();
    read_state();
  }

 private:
  void read_state() {
    ++seq_;  // your arm: read q and q̇ (joint encoders) into q_ and qd_
  }

  double period_s_;
  Eigen::VectorXd limit_, q_, qd_, tau_;
  std::uint64_t seq_ = 0;
};

}  // namespace adaptarm::nodes
