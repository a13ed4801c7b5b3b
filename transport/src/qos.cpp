#include "adaptarm/transport/qos.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "adaptarm/transport/messages.hpp"

namespace adaptarm::transport {
namespace {

void require_positive_seconds(const char* field, const std::optional<double>& seconds) {
  if (seconds && !(std::isfinite(*seconds) && *seconds > 0.0)) {
    throw std::invalid_argument(std::string("QosProfile.") + field +
                                ": must be finite and > 0 s, got " + std::to_string(*seconds));
  }
}

}  // namespace

void validate_qos(const QosProfile& qos) {
  if (qos.history == QosProfile::History::kKeepLast && qos.depth < 1) {
    throw std::invalid_argument("QosProfile.depth: keep-last depth must be >= 1, got " +
                                std::to_string(qos.depth));
  }
  require_positive_seconds("deadline_s", qos.deadline_s);
  require_positive_seconds("lease_s", qos.lease_s);
}

QosProfile default_qos(std::string_view topic_suffix, ClockMode mode, double period_s) {
  if (!(std::isfinite(period_s) && period_s > 0.0)) {
    throw std::invalid_argument("default_qos: period_s must be finite and > 0, got " +
                                std::to_string(period_s));
  }
  using R = QosProfile::Reliability;
  using D = QosProfile::Durability;
  using H = QosProfile::History;
  QosProfile qos;  // reliable, volatile, keep-last 1, no deadline
  // Lockstep must not lose a state or command (the loop would stall); in realtime the next
  // sample replaces a lost one, and reliable retransmission would only add latency.
  const R control_reliability = mode == ClockMode::kLockstep ? R::kReliable : R::kBestEffort;
  if (topic_suffix == topics::kJointState) {
    qos.reliability = control_reliability;
    qos.deadline_s = 2.0 * period_s;
  } else if (topic_suffix == topics::kJointCommand) {
    qos.reliability = control_reliability;
    qos.deadline_s = 3.0 * period_s;
  } else if (topic_suffix == topics::kControllerStatus || topic_suffix == topics::kPlantTruth) {
    qos.reliability = R::kBestEffort;
  } else if (topic_suffix == topics::kParamRequest || topic_suffix == topics::kEvent) {
    qos.history = H::kKeepAll;
  } else if (topic_suffix == topics::kParamEvent) {
    // A late joiner (UI, recorder) gets the current parameter set.
    qos.durability = D::kTransientLocal;
  } else if (topic_suffix == topics::kDisturbance) {
    // A plant that starts after the supervisor still gets the whole schedule: the supervisor
    // publishes each scheduled disturbance once, so keep all of them for late joiners.
    qos.durability = D::kTransientLocal;
    qos.history = H::kKeepAll;
  } else {
    throw std::invalid_argument("default_qos: unknown topic suffix '" + std::string(topic_suffix) +
                                "'");
  }
  return qos;
}

ClockMode clock_mode_from_string(std::string_view name) {
  if (name == "lockstep") return ClockMode::kLockstep;
  if (name == "realtime") return ClockMode::kRealtime;
  throw std::invalid_argument("clock mode: expected 'lockstep' or 'realtime', got '" +
                              std::string(name) + "'");
}

}  // namespace adaptarm::transport
