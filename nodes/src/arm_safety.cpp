#include "adaptarm/nodes/arm_safety.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace adaptarm::nodes {

bool SafeModeState::engage(bool on) {
  if (on == active_) return false;
  active_ = on;
  return true;
}

void SafeModeState::step(ArmInterface& arm) {
  if (behaviour_ == SafeMode::Hold) {
    arm.brake();
  } else {
    tau_ = -damping_ * arm.qd();
    arm.write_torque(tau_);
  }
}

GraceWindow::GraceWindow(double grace_s, double period_s) : period_s_(period_s) {
  if (!(std::isfinite(period_s) && period_s > 0)) {
    throw std::invalid_argument("grace window: period must be finite and > 0 s, got " + std::to_string(period_s));
  }
  set_grace(grace_s);
}

void GraceWindow::set_grace(double grace_s) {
  // The plant table's constraint and name, as the run file and the live registry check it.
  common::require_valid(config::arm_parameter_spec(&config::ArmParameters::deadline_grace), "", grace_s);
  grace_s_ = grace_s;
  // Whole periods; the epsilon keeps 0.01 / 0.001 at 10, not 9.
  grace_periods_ = static_cast<std::uint64_t>(std::floor(grace_s / period_s_ + 1e-9));
}

GraceWindow::Action GraceWindow::next(bool fresh, bool missed, bool safe) {
  if (fresh) {
    in_miss_ = false;
    held_in_miss_ = 0;
    return Action::kApply;
  }
  if (missed) in_miss_ = true;
  if (safe) return Action::kBrake;
  if (!in_miss_) return Action::kApply;
  if (held_in_miss_ < grace_periods_) {
    ++held_in_miss_;
    return Action::kHold;
  }
  return Action::kBrake;
}

FaultInjector::FaultInjector(int dof, double period_s)
    : period_s_(period_s), ring_(kHistory, Eigen::VectorXd::Zero(dof)), out_(Eigen::VectorXd::Zero(dof)) {}

const stack::ScheduledFault* FaultInjector::active(stack::FaultKind kind, double t) const {
  for (const auto& f : faults_) {
    if (f.kind == kind && t >= f.start - 1e-12 && t < f.end - 1e-12) return &f;
  }
  return nullptr;
}

const Eigen::VectorXd& FaultInjector::delayed(const Eigen::VectorXd& command, double t) {
  ring_[stored_++ % kHistory] = command;
  const stack::ScheduledFault* delay = active(stack::FaultKind::DelayCommands, t);
  if (!delay) return command;
  // The command that answered the state `lag` periods ago: a transport delay of delay_s (lag 0 is
  // the current command).
  const auto lag = static_cast<std::size_t>(std::llround(delay->delay_s / period_s_));
  if (lag < std::min(stored_, kHistory)) return ring_[(stored_ - 1 - lag) % kHistory];
  out_.setZero();
  return out_;
}

}  // namespace adaptarm::nodes
