#include "adaptarm/supervisor/supervisor.hpp"

#include <algorithm>

namespace adaptarm::supervisor {

Supervisor::Supervisor(SafetyLimits limits, std::uint64_t end_seq, std::string name, Notify notify)
    : monitor_(std::move(limits)), end_seq_(end_seq), notify_(std::move(notify)), registry_(std::move(name), monitor_.dof()) {
  visit_limit_parameters([this](const common::ParameterSpec& spec, Eigen::VectorXd SafetyLimits::*which) {
    registry_.add_per_joint(spec.name, spec.constraint, spec.units, [this, which] { return monitor_.limits().*which; },
                            [this, which](const Eigen::VectorXd& v) {
                              SafetyLimits l = monitor_.limits();
                              l.*which = v;
                              monitor_ = SafetyMonitor(std::move(l));  // the registry checked v: cannot throw
                            });
  });
  registry_.add_flag("estop", [this] { return estop_; }, [this](bool on) { set_estop(on); });
}

void Supervisor::on_state(std::uint64_t seq, const Joints& q, const Joints& qd, const Joints& tau) {
  if (stats_.states == 0 || seq > stats_.last_seq) ++stats_.states_distinct;  // a re-sent copy is not a new state
  ++stats_.states;
  stats_.last_seq = std::max(stats_.last_seq, seq);
  if (auto breach = monitor_.check_state(q, qd, tau)) trip(*breach, seq);
}

void Supervisor::on_tracking_error(std::uint64_t state_seq, const Joints& error) {
  if (auto breach = monitor_.check_tracking(error)) trip(*breach, state_seq);
}

void Supervisor::on_unchecked(SafetyBreach::Limit which, std::uint64_t count, std::uint64_t newest_seq,
                              std::size_t capacity) {
  if (which == SafetyBreach::Limit::UncheckedStates) {
    stats_.states_unchecked += count;
    stats_.last_seq = std::max(stats_.last_seq, newest_seq);
  } else {
    stats_.tracking_unchecked += count;
  }
  if (count > 0) trip(SafetyBreach::unchecked(which, count, capacity), stats_.last_seq);
}

void Supervisor::trip(const SafetyBreach& breach, std::uint64_t seq) {
  if (estop_) return;  // latched: the first breach is the one that counts
  estop_ = true;
  ++stats_.estops;
  const std::string what = breach.limit == SafetyBreach::Limit::Operator ? "requested (parameter estop = 1)" : breach.describe();
  if (stats_.first_estop.empty()) stats_.first_estop = "e-stop at step " + std::to_string(seq) + ": " + what;
  notify_({Transition::Kind::Estop, seq, breach, what});
}

void Supervisor::set_estop(bool on) {
  if (on) {
    trip(SafetyBreach::operator_request(), stats_.last_seq);
  } else if (estop_) {
    estop_ = false;
    notify_({Transition::Kind::Clear, stats_.last_seq, SafetyBreach::operator_request(), "cleared by parameter request"});
  }
}

}  // namespace adaptarm::supervisor
