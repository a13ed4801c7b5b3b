#include "adaptarm/sim/plant_runner.hpp"

#include "adaptarm/sim/plant_backend.hpp"

#include <algorithm>
#include <stdexcept>

namespace adaptarm::sim {

PlantRunner::PlantRunner(const config::RobotConfig& robot, double control_period, double substep,
                         const Eigen::VectorXd& q0, const Eigen::VectorXd& qd0)
    : sim_(make_plant_simulator(robot, substep)), period_(control_period) {
  if (!(control_period > 0)) {
    throw std::invalid_argument("PlantRunner: control_period must be > 0, got " + std::to_string(control_period));
  }
  sim_->reset(q0, qd0, 0.0);
  applied_tau_.setZero(sim_->model().dof());
  for (const auto& d : robot.disturbances) sim_->disturbances().add(d);
}

void PlantRunner::add_disturbance(const plant::DisturbanceProfile& profile) { sim_->disturbances().add(profile); }

bool PlantRunner::remove_disturbance(const std::string& id) { return sim_->disturbances().remove(id); }

void PlantRunner::add_payload_event(const config::PayloadEvent& event) {
  if (event.link < 0 || event.link >= dof()) {
    throw std::invalid_argument("payload event: link must be in [0, " + std::to_string(dof() - 1) + "], got " +
                                std::to_string(event.link));
  }
  const auto pos = std::upper_bound(pending_payloads_.begin(), pending_payloads_.end(), event,
                                    [](const auto& a, const auto& b) { return a.at < b.at; });
  pending_payloads_.insert(pos, event);
  apply_due_payloads();  // an event at or before now takes effect before the next step
}

void PlantRunner::add_scenario(const config::ScenarioConfig& scenario) {
  for (const auto& d : scenario.disturbances) add_disturbance(d);
  for (const auto& p : scenario.payloads) add_payload_event(p);
}

double PlantRunner::time() const { return static_cast<double>(seq_) * period_; }

void PlantRunner::apply_due_payloads() {
  // Half a period of tolerance: an event "at 5.0" fires at the boundary nearest 5.0 s, whatever
  // the rounding of k·period.
  const double now = time() + 0.5 * period_;
  size_t fired = 0;
  while (fired < pending_payloads_.size() && pending_payloads_[fired].at < now) {
    sim_->set_payload(pending_payloads_[fired].link, pending_payloads_[fired].mass_kg);
    ++fired;
  }
  pending_payloads_.erase(pending_payloads_.begin(), pending_payloads_.begin() + static_cast<long>(fired));
}

void PlantRunner::step(const Eigen::VectorXd& tau) {
  sim_->step(tau, period_);
  applied_tau_ = tau;
  ++seq_;
  // Events due at the new boundary take effect now, so state k already reflects them.
  if (!pending_payloads_.empty()) apply_due_payloads();
}

void PlantRunner::step_held() {
  ++seq_;
  held_q_ = sim_->q();
  sim_->reset(held_q_, Eigen::VectorXd::Zero(dof()), time());
  applied_tau_.setZero();
  if (!pending_payloads_.empty()) apply_due_payloads();
}

void PlantRunner::clamp_to_effort(Eigen::VectorXd& tau) const {
  const Eigen::VectorXd& limit = sim_->model().limits().effort;
  if (limit.size() == tau.size()) tau = tau.cwiseMax(-limit).cwiseMin(limit);
}

std::vector<double> PlantRunner::payloads() const {
  std::vector<double> out;
  read_payloads(out);
  return out;
}

void PlantRunner::read_payloads(std::vector<double>& out) const {
  out.resize(static_cast<size_t>(dof()));
  for (int i = 0; i < dof(); ++i) out[static_cast<size_t>(i)] = sim_->payload(i);
}

}  // namespace adaptarm::sim
