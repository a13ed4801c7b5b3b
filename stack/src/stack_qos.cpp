#include "adaptarm/stack/stack_qos.hpp"

#include <tuple>
#include <type_traits>

#include "adaptarm/transport/messages.hpp"

namespace adaptarm::stack {

const std::vector<std::pair<std::string, std::string>>& recordable_topics() {
  static const std::vector<std::pair<std::string, std::string>> topics = [] {
    std::vector<std::pair<std::string, std::string>> out;
    std::apply(
        [&](const auto&... sample) {
          (out.emplace_back(std::string(transport::TopicTraits<std::decay_t<decltype(sample)>>::kTopic),
                            describe(&sample).name),
           ...);
        },
        msg::TopicTypes{});
    return out;
  }();
  return topics;
}

transport::QosProfile stack_qos(std::string_view topic, const StackSettings& stack) {
  transport::QosProfile qos = transport::default_qos(topic, stack.mode, stack.control_period);
  const transport::TopicQosTraits& traits = transport::topic_qos_traits(topic);
  if (stack.mode == transport::ClockMode::kLockstep) {
    if (traits.role == transport::TopicRole::kLoop) qos.deadline_s = stack.lockstep_deadline_s;
    // One sample per step at lockstep speed: a reliable writer keeps only `depth` samples for
    // readers that have not acknowledged yet, so keep-last 1 would let a recorder that acks a
    // little late lose states the controller got. The loop itself pairs on seq, so depth does
    // not change what it uses; it never blocks on it (keep-last overwrites).
    if (traits.per_step()) {
      qos.reliability = transport::QosProfile::Reliability::kReliable;
      qos.depth = kLockstepHistoryDepth;
    }
  }
  return qos;
}

transport::QosProfile loop_reader_qos(std::string_view topic, const StackSettings& stack) {
  transport::QosProfile qos = stack_qos(topic, stack);
  if (stack.mode == transport::ClockMode::kLockstep &&
      (topic == transport::topics::kJointState || topic == transport::topics::kJointCommand)) {
    qos.reliability = transport::QosProfile::Reliability::kBestEffort;
  }
  return qos;
}

transport::QosProfile recorded_qos(std::string_view topic, const StackSettings& stack) {
  transport::QosProfile qos = stack_qos(topic, stack);
  if (stack.mode == transport::ClockMode::kLockstep && transport::topic_qos_traits(topic).per_step()) {
    qos.durability = transport::QosProfile::Durability::kTransientLocal;
  }
  return qos;
}

transport::QosProfile ros2_default_qos() {
  transport::QosProfile qos;
  qos.reliability = transport::QosProfile::Reliability::kReliable;
  qos.durability = transport::QosProfile::Durability::kVolatile;
  qos.history = transport::QosProfile::History::kKeepLast;
  qos.depth = 10;
  return qos;
}

transport::QosProfile ros2_joint_states_qos(const StackSettings& stack) {
  transport::QosProfile qos = ros2_default_qos();
  if (stack.mode == transport::ClockMode::kLockstep) {
    qos.durability = transport::QosProfile::Durability::kTransientLocal;
    qos.depth = kLockstepHistoryDepth;
  }
  return qos;
}

}  // namespace adaptarm::stack
