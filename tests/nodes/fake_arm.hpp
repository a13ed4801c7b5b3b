#pragma once
// A test double for a real arm behind the ArmInterface seam: a unit mass per joint (q̈ = τ) that
// records every period it was given, so a test sees exactly what the arm node did to the arm.
#include <vector>

#include "adaptarm/nodes/arm_interface.hpp"

namespace adaptarm::nodes::testing {

class FakeArm final : public ArmInterface {
 public:
  struct Period {
    bool braked;
    Eigen::VectorXd tau;  ///< zero when braked
  };

  FakeArm(int dof, double period_s, double effort_limit)
      : period_s_(period_s), limits_{Eigen::VectorXd::Constant(dof, effort_limit)}, q_(Eigen::VectorXd::Zero(dof)),
        qd_(Eigen::VectorXd::Zero(dof)), tau_(Eigen::VectorXd::Zero(dof)) {}

  std::string describe() const override { return "fake arm"; }
  int dof() const override { return static_cast<int>(q_.size()); }
  std::uint64_t seq() const override { return periods_.size(); }
  double time_s() const override { return static_cast<double>(periods_.size()) * period_s_; }
  const Eigen::VectorXd& q() const override { return q_; }
  const Eigen::VectorXd& qd() const override { return qd_; }
  const Eigen::VectorXd& applied_torque() const override { return tau_; }
  const ArmLimits& limits() const override { return limits_; }
  void write_torque(const Eigen::VectorXd& tau) override {
    tau_ = tau;
    q_ += period_s_ * qd_;
    qd_ += period_s_ * tau;
    periods_.push_back({false, tau});
  }
  void brake() override {
    tau_.setZero();
    qd_.setZero();
    periods_.push_back({true, tau_});
  }

  const std::vector<Period>& periods() const { return periods_; }

 private:
  double period_s_;
  ArmLimits limits_;
  Eigen::VectorXd q_, qd_, tau_;
  std::vector<Period> periods_;
};

}  // namespace adaptarm::nodes::testing
