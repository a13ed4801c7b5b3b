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

namespace {

// SPEC §4, one row per topic: everything a topic's QoS depends on besides the clock mode.
constexpr TopicQosTraits kTopicQos[] = {
    {topics::kJointState, TopicRole::kLoop, 2.0},
    {topics::kJointCommand, TopicRole::kLoop, 3.0},
    {topics::kControllerStatus, TopicRole::kTelemetry, 0.0},
    {topics::kPlantTruth, TopicRole::kTelemetry, 0.0},
    {topics::kParamRequest, TopicRole::kEveryMessage, 0.0},
    {topics::kEvent, TopicRole::kEveryMessage, 0.0},
    {topics::kParamEvent, TopicRole::kLatestForLateJoiners, 0.0},
    {topics::kDisturbance, TopicRole::kAllForLateJoiners, 0.0},
};

}  // namespace

const TopicQosTraits& topic_qos_traits(std::string_view topic_suffix) {
  for (const TopicQosTraits& t : kTopicQos) {
    if (t.topic == topic_suffix) return t;
  }
  throw std::invalid_argument("default_qos: unknown topic suffix '" + std::string(topic_suffix) + "'");
}

QosProfile default_qos(std::string_view topic_suffix, ClockMode mode, double period_s) {
  if (!(std::isfinite(period_s) && period_s > 0.0)) {
    throw std::invalid_argument("default_qos: period_s must be finite and > 0, got " +
                                std::to_string(period_s));
  }
  using R = QosProfile::Reliability;
  using D = QosProfile::Durability;
  using H = QosProfile::History;
  const TopicQosTraits& traits = topic_qos_traits(topic_suffix);
  QosProfile qos;  // reliable, volatile, keep-last 1, no deadline
  switch (traits.role) {
    case TopicRole::kLoop:
      // Lockstep must not lose a state or command (the loop would stall); in realtime the next
      // sample replaces a lost one, and reliable retransmission would only add latency.
      qos.reliability = mode == ClockMode::kLockstep ? R::kReliable : R::kBestEffort;
      qos.deadline_s = traits.deadline_periods * period_s;
      break;
    case TopicRole::kTelemetry:
      qos.reliability = R::kBestEffort;
      break;
    case TopicRole::kEveryMessage:
      qos.history = H::kKeepAll;
      break;
    case TopicRole::kLatestForLateJoiners:
      qos.durability = D::kTransientLocal;  // a late joiner (UI, recorder) gets the current set
      qos.reader_keeps_all = true;          // of every process, and every answer
      break;
    case TopicRole::kAllForLateJoiners:
      // A plant that starts after the supervisor still gets the whole schedule: the supervisor
      // publishes each scheduled disturbance once, so keep all of them for late joiners.
      qos.durability = D::kTransientLocal;
      qos.history = H::kKeepAll;
      break;
  }
  return qos;
}

QosProfile reader_qos(QosProfile qos) {
  if (qos.reader_keeps_all) qos.history = QosProfile::History::kKeepAll;
  return qos;
}

ClockMode clock_mode_from_string(std::string_view name) {
  if (name == "lockstep") return ClockMode::kLockstep;
  if (name == "realtime") return ClockMode::kRealtime;
  throw std::invalid_argument("clock mode: expected 'lockstep' or 'realtime', got '" +
                              std::string(name) + "'");
}

}  // namespace adaptarm::transport
