#pragma once
// The topic types of idl/adaptarm.idl as plain C++ structs: the only message types application code
// sees. Vendor-generated types never leave the transport backends. Field meanings: docs/topics.md.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include "adaptarm/transport/qos.hpp"

namespace adaptarm::msg {

/// IDL bounds; the CDR encoder refuses samples that exceed them (Fast DDS does not check).
inline constexpr std::size_t kMaxJoints = 16;          // every sequence<double, 16>
inline constexpr std::size_t kShortStringBound = 32;   // string<32>: controller, target, id, source
inline constexpr std::size_t kNameStringBound = 64;    // string<64>: parameter names
inline constexpr std::size_t kLongStringBound = 256;   // string<256>: reason, detail
inline constexpr std::size_t kMaxParameters = 64;      // ParamEvent.parameters

/// plant -> all. q, qd measured; tau = torque applied over the period that ended at stamp_ns.
struct JointState {
  std::uint64_t stamp_ns = 0;
  std::uint64_t seq = 0;
  std::vector<double> q;
  std::vector<double> qd;
  std::vector<double> tau;
};

/// controller -> plant. state_seq: the JointState.seq this command answers.
struct JointCommand {
  std::uint64_t stamp_ns = 0;
  std::uint64_t seq = 0;
  std::uint64_t state_seq = 0;
  std::vector<double> tau;
};

/// controller -> recorder/UI: per-step telemetry (SPEC §2.2).
struct ControllerStatus {
  std::uint64_t stamp_ns = 0;
  std::uint64_t seq = 0;
  std::uint64_t state_seq = 0;
  std::string controller;
  std::vector<double> q_desired;
  std::vector<double> qd_desired;
  std::vector<double> error;
  std::vector<double> s;
  std::vector<double> robust;
  std::vector<double> weight_norms;
  double lyapunov = 0.0;
  double m_hat_norm = 0.0;
  double c_hat_norm = 0.0;
  double g_hat_norm = 0.0;
  double f_hat_norm = 0.0;
  std::uint64_t compute_ns = 0;
  bool adaptation_frozen = false;
};

/// plant -> recorder: ground truth for comparison plots.
struct PlantTruth {
  std::uint64_t stamp_ns = 0;
  std::uint64_t seq = 0;
  double m_norm = 0.0;
  double c_norm = 0.0;
  double g_norm = 0.0;
  double energy = 0.0;
  std::vector<double> disturbance;
  std::vector<double> friction;
  std::vector<double> payload;
  bool safe_mode = false;
};

/// CLI -> controller / plant / supervisor; target names the process role.
struct ParamRequest {
  std::uint64_t request_id = 0;
  std::string target;
  std::string name;
  std::vector<double> values;
};

/// One named parameter value (element of ParamEvent.parameters; not a topic of its own).
struct Parameter {
  std::string name;
  std::vector<double> values;
};

/// Answer to a ParamRequest (request_id 0: unsolicited publication of the current set).
/// applied_at_seq: first JointState.seq whose command used the new value.
struct ParamEvent {
  std::uint64_t request_id = 0;
  std::string target;
  std::string name;
  bool accepted = false;
  std::string reason;
  std::uint64_t applied_at_seq = 0;
  std::vector<Parameter> parameters;
};

/// Same order and values as the IDL enum (the wire carries the ordinal as uint32).
enum class DisturbanceKind : std::uint32_t {
  kSine,
  kStep,
  kChirp,
  kNoise,
  kPayload,
  kClear,
  kDropCommands,
  kDelayCommands,
  kFreezeState,
};
inline constexpr std::uint32_t kDisturbanceKindCount = 9;

/// supervisor -> plant: a scheduled torque profile, payload change or fault, on stack time.
struct Disturbance {
  std::uint64_t stamp_ns = 0;
  std::string id;
  DisturbanceKind kind = DisturbanceKind::kSine;
  std::vector<double> amplitude;
  double omega = 0.0;
  double omega_end = 0.0;
  double phase = 0.0;
  double start_s = 0.0;
  double end_s = 0.0;
  double sample_period_s = 0.0;
  std::uint64_t seed = 0;
  std::int32_t link = 0;
  double mass_kg = 0.0;
  double delay_s = 0.0;
};

/// Same order and values as the IDL enum.
enum class EventKind : std::uint32_t {
  kRunStart,
  kRunEnd,
  kEstop,
  kEstopClear,
  kSafeModeEnter,
  kSafeModeExit,
  kDeadlineMissed,
  kInvalidState,
  kParamChanged,
  kError,
  kInfo,
};
inline constexpr std::uint32_t kEventKindCount = 11;

/// any -> all. joint = -1 when not about one joint.
struct Event {
  std::uint64_t stamp_ns = 0;
  std::uint64_t seq = 0;
  std::string source;
  EventKind kind = EventKind::kInfo;
  std::int32_t joint = -1;
  double value = 0.0;
  double limit = 0.0;
  std::string detail;
};

// Field-wise equality (exact, so NaN != NaN): used by tests and by change detection.
inline bool operator==(const JointState& a, const JointState& b) {
  return std::tie(a.stamp_ns, a.seq, a.q, a.qd, a.tau) == std::tie(b.stamp_ns, b.seq, b.q, b.qd, b.tau);
}
inline bool operator==(const JointCommand& a, const JointCommand& b) {
  return std::tie(a.stamp_ns, a.seq, a.state_seq, a.tau) ==
         std::tie(b.stamp_ns, b.seq, b.state_seq, b.tau);
}
inline bool operator==(const ControllerStatus& a, const ControllerStatus& b) {
  return std::tie(a.stamp_ns, a.seq, a.state_seq, a.controller, a.q_desired, a.qd_desired, a.error,
                  a.s, a.robust, a.weight_norms, a.lyapunov, a.m_hat_norm, a.c_hat_norm,
                  a.g_hat_norm, a.f_hat_norm, a.compute_ns, a.adaptation_frozen) ==
         std::tie(b.stamp_ns, b.seq, b.state_seq, b.controller, b.q_desired, b.qd_desired, b.error,
                  b.s, b.robust, b.weight_norms, b.lyapunov, b.m_hat_norm, b.c_hat_norm,
                  b.g_hat_norm, b.f_hat_norm, b.compute_ns, b.adaptation_frozen);
}
inline bool operator==(const PlantTruth& a, const PlantTruth& b) {
  return std::tie(a.stamp_ns, a.seq, a.m_norm, a.c_norm, a.g_norm, a.energy, a.disturbance,
                  a.friction, a.payload, a.safe_mode) ==
         std::tie(b.stamp_ns, b.seq, b.m_norm, b.c_norm, b.g_norm, b.energy, b.disturbance,
                  b.friction, b.payload, b.safe_mode);
}
inline bool operator==(const ParamRequest& a, const ParamRequest& b) {
  return std::tie(a.request_id, a.target, a.name, a.values) ==
         std::tie(b.request_id, b.target, b.name, b.values);
}
inline bool operator==(const Parameter& a, const Parameter& b) {
  return std::tie(a.name, a.values) == std::tie(b.name, b.values);
}
inline bool operator==(const ParamEvent& a, const ParamEvent& b) {
  return std::tie(a.request_id, a.target, a.name, a.accepted, a.reason, a.applied_at_seq,
                  a.parameters) == std::tie(b.request_id, b.target, b.name, b.accepted, b.reason,
                                            b.applied_at_seq, b.parameters);
}
inline bool operator==(const Disturbance& a, const Disturbance& b) {
  return std::tie(a.stamp_ns, a.id, a.kind, a.amplitude, a.omega, a.omega_end, a.phase, a.start_s,
                  a.end_s, a.sample_period_s, a.seed, a.link, a.mass_kg, a.delay_s) ==
         std::tie(b.stamp_ns, b.id, b.kind, b.amplitude, b.omega, b.omega_end, b.phase, b.start_s,
                  b.end_s, b.sample_period_s, b.seed, b.link, b.mass_kg, b.delay_s);
}
inline bool operator==(const Event& a, const Event& b) {
  return std::tie(a.stamp_ns, a.seq, a.source, a.kind, a.joint, a.value, a.limit, a.detail) ==
         std::tie(b.stamp_ns, b.seq, b.source, b.kind, b.joint, b.value, b.limit, b.detail);
}
}  // namespace adaptarm::msg

namespace adaptarm::transport {

/// Default topic prefix; the full DDS topic name is prefix + suffix ("adaptarm/joint_state").
inline constexpr std::string_view kDefaultTopicPrefix = "adaptarm/";

/// Topic suffixes (SPEC §4), appended to TransportConfig::topic_prefix.
namespace topics {
inline constexpr std::string_view kJointState = "joint_state";
inline constexpr std::string_view kJointCommand = "joint_command";
inline constexpr std::string_view kControllerStatus = "controller_status";
inline constexpr std::string_view kPlantTruth = "plant_truth";
inline constexpr std::string_view kParamRequest = "param_request";
inline constexpr std::string_view kParamEvent = "param_event";
inline constexpr std::string_view kDisturbance = "disturbance";
inline constexpr std::string_view kEvent = "event";
}  // namespace topics

/// Per topic type: the topic suffix, the DDS type name (identical for every vendor) and the default
/// QoS. Defined for the eight topic types; msg::Parameter is only a nested type.
template <class T>
struct TopicTraits;

#define ADAPTARM_TOPIC_TRAITS(Type, suffix)                                   \
  template <>                                                                 \
  struct TopicTraits<msg::Type> {                                             \
    static constexpr std::string_view kTopic = suffix;                        \
    static constexpr std::string_view kTypeName = "adaptarm::msg::" #Type;    \
    static QosProfile default_qos(ClockMode mode, double period_s) {          \
      return transport::default_qos(kTopic, mode, period_s);                  \
    }                                                                         \
  };
ADAPTARM_TOPIC_TRAITS(JointState, topics::kJointState)
ADAPTARM_TOPIC_TRAITS(JointCommand, topics::kJointCommand)
ADAPTARM_TOPIC_TRAITS(ControllerStatus, topics::kControllerStatus)
ADAPTARM_TOPIC_TRAITS(PlantTruth, topics::kPlantTruth)
ADAPTARM_TOPIC_TRAITS(ParamRequest, topics::kParamRequest)
ADAPTARM_TOPIC_TRAITS(ParamEvent, topics::kParamEvent)
ADAPTARM_TOPIC_TRAITS(Disturbance, topics::kDisturbance)
ADAPTARM_TOPIC_TRAITS(Event, topics::kEvent)
#undef ADAPTARM_TOPIC_TRAITS

}  // namespace adaptarm::transport
