#pragma once
// The topic types of idl/adaptarm.idl as plain C++ structs: the only message types application code
// sees. Vendor-generated types never leave the transport backends. Field meanings: docs/topics.md.
//
// Each struct is followed by its field list (describe()), in IDL order: equality, the CDR codec,
// the largest sample size, Cyclone's C sample and the recorder's seq peek all derive from it, so a
// new field is the IDL line, the member and its describe() entry here (a static_assert catches a
// member without an entry). A new topic type is added to TopicTypes and given TopicTraits below.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "adaptarm/transport/qos.hpp"

namespace adaptarm::msg {

/// One field of message M, in IDL order: its IDL name, the member, and the IDL bound of a
/// string or sequence (0 for scalars and enums).
template <class M, class T>
struct Field {
  using Message = M;
  using Type = T;
  const char* name;
  T M::*member;
  std::size_t bound;
};
template <class M, class T>
constexpr Field<M, T> field(const char* name, T M::*member, std::size_t bound = 0) {
  return {name, member, bound};
}

/// A message's short name ("JointState", for error messages) and its fields.
template <class... F>
struct Description {
  const char* name;
  std::tuple<F...> fields;
};
template <class... F>
constexpr Description<F...> describe_as(const char* name, F... fields) {
  return {name, std::tuple<F...>{fields...}};
}

/// Number of enumerators of an IDL enum (the wire carries the ordinal, checked against it).
template <class E>
inline constexpr std::uint32_t kEnumCount = 0;

/// IDL bounds; the CDR encoder refuses samples that exceed them (Fast DDS does not check).
inline constexpr std::size_t kMaxJoints = 16;          // every sequence<double, 16>
inline constexpr std::size_t kShortStringBound = 32;   // string<32>: controller, target, id, source, units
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
constexpr auto describe(const JointState*) {
  return describe_as("JointState",
                     field("stamp_ns", &JointState::stamp_ns),
                     field("seq", &JointState::seq),
                     field("q", &JointState::q, kMaxJoints),
                     field("qd", &JointState::qd, kMaxJoints),
                     field("tau", &JointState::tau, kMaxJoints));
}


/// controller -> plant. state_seq: the JointState.seq this command answers.
struct JointCommand {
  std::uint64_t stamp_ns = 0;
  std::uint64_t seq = 0;
  std::uint64_t state_seq = 0;
  std::vector<double> tau;
};
constexpr auto describe(const JointCommand*) {
  return describe_as("JointCommand",
                     field("stamp_ns", &JointCommand::stamp_ns),
                     field("seq", &JointCommand::seq),
                     field("state_seq", &JointCommand::state_seq),
                     field("tau", &JointCommand::tau, kMaxJoints));
}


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
constexpr auto describe(const ControllerStatus*) {
  return describe_as("ControllerStatus",
                     field("stamp_ns", &ControllerStatus::stamp_ns),
                     field("seq", &ControllerStatus::seq),
                     field("state_seq", &ControllerStatus::state_seq),
                     field("controller", &ControllerStatus::controller, kShortStringBound),
                     field("q_desired", &ControllerStatus::q_desired, kMaxJoints),
                     field("qd_desired", &ControllerStatus::qd_desired, kMaxJoints),
                     field("error", &ControllerStatus::error, kMaxJoints),
                     field("s", &ControllerStatus::s, kMaxJoints),
                     field("robust", &ControllerStatus::robust, kMaxJoints),
                     field("weight_norms", &ControllerStatus::weight_norms, kMaxJoints),
                     field("lyapunov", &ControllerStatus::lyapunov),
                     field("m_hat_norm", &ControllerStatus::m_hat_norm),
                     field("c_hat_norm", &ControllerStatus::c_hat_norm),
                     field("g_hat_norm", &ControllerStatus::g_hat_norm),
                     field("f_hat_norm", &ControllerStatus::f_hat_norm),
                     field("compute_ns", &ControllerStatus::compute_ns),
                     field("adaptation_frozen", &ControllerStatus::adaptation_frozen));
}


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
constexpr auto describe(const PlantTruth*) {
  return describe_as("PlantTruth",
                     field("stamp_ns", &PlantTruth::stamp_ns),
                     field("seq", &PlantTruth::seq),
                     field("m_norm", &PlantTruth::m_norm),
                     field("c_norm", &PlantTruth::c_norm),
                     field("g_norm", &PlantTruth::g_norm),
                     field("energy", &PlantTruth::energy),
                     field("disturbance", &PlantTruth::disturbance, kMaxJoints),
                     field("friction", &PlantTruth::friction, kMaxJoints),
                     field("payload", &PlantTruth::payload, kMaxJoints),
                     field("safe_mode", &PlantTruth::safe_mode));
}


/// CLI -> controller / plant / supervisor; target names the process role.
struct ParamRequest {
  std::uint64_t request_id = 0;
  std::string target;
  std::string name;
  std::vector<double> values;
};
constexpr auto describe(const ParamRequest*) {
  return describe_as("ParamRequest",
                     field("request_id", &ParamRequest::request_id),
                     field("target", &ParamRequest::target, kShortStringBound),
                     field("name", &ParamRequest::name, kNameStringBound),
                     field("values", &ParamRequest::values, kMaxJoints));
}


/// One named parameter value (element of ParamEvent.parameters; not a topic of its own) and the
/// units of its values ("N·m", "rad/s"; "" for flags, triggers and pure numbers).
struct Parameter {
  std::string name;
  std::vector<double> values;
  std::string units;
};
constexpr auto describe(const Parameter*) {
  return describe_as("Parameter",
                     field("name", &Parameter::name, kNameStringBound),
                     field("values", &Parameter::values, kMaxJoints),
                     field("units", &Parameter::units, kShortStringBound));
}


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
constexpr auto describe(const ParamEvent*) {
  return describe_as("ParamEvent",
                     field("request_id", &ParamEvent::request_id),
                     field("target", &ParamEvent::target, kShortStringBound),
                     field("name", &ParamEvent::name, kNameStringBound),
                     field("accepted", &ParamEvent::accepted),
                     field("reason", &ParamEvent::reason, kLongStringBound),
                     field("applied_at_seq", &ParamEvent::applied_at_seq),
                     field("parameters", &ParamEvent::parameters, kMaxParameters));
}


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
template <>
inline constexpr std::uint32_t kEnumCount<DisturbanceKind> = kDisturbanceKindCount;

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
constexpr auto describe(const Disturbance*) {
  return describe_as("Disturbance",
                     field("stamp_ns", &Disturbance::stamp_ns),
                     field("id", &Disturbance::id, kShortStringBound),
                     field("kind", &Disturbance::kind),
                     field("amplitude", &Disturbance::amplitude, kMaxJoints),
                     field("omega", &Disturbance::omega),
                     field("omega_end", &Disturbance::omega_end),
                     field("phase", &Disturbance::phase),
                     field("start_s", &Disturbance::start_s),
                     field("end_s", &Disturbance::end_s),
                     field("sample_period_s", &Disturbance::sample_period_s),
                     field("seed", &Disturbance::seed),
                     field("link", &Disturbance::link),
                     field("mass_kg", &Disturbance::mass_kg),
                     field("delay_s", &Disturbance::delay_s));
}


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
template <>
inline constexpr std::uint32_t kEnumCount<EventKind> = kEventKindCount;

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
constexpr auto describe(const Event*) {
  return describe_as("Event",
                     field("stamp_ns", &Event::stamp_ns),
                     field("seq", &Event::seq),
                     field("source", &Event::source, kShortStringBound),
                     field("kind", &Event::kind),
                     field("joint", &Event::joint),
                     field("value", &Event::value),
                     field("limit", &Event::limit),
                     field("detail", &Event::detail, kLongStringBound));
}


/// Calls f(field) for every field of M, in IDL order.
template <class M, class F>
void for_each_field(F&& f) {
  std::apply([&](const auto&... field) { (f(field), ...); }, describe(static_cast<const M*>(nullptr)).fields);
}

/// Whether T is a message of this file (has a describe()).
template <class T, class = void>
struct IsMessage : std::false_type {};
template <class T>
struct IsMessage<T, std::void_t<decltype(describe(static_cast<const T*>(nullptr)))>> : std::true_type {};

/// Field-wise equality (exact, so NaN != NaN): used by tests and by change detection.
template <class M, std::enable_if_t<IsMessage<M>::value, int> = 0>
bool operator==(const M& a, const M& b) {
  bool equal = true;
  for_each_field<M>([&](const auto& f) { equal = equal && a.*f.member == b.*f.member; });
  return equal;
}
template <class M, std::enable_if_t<IsMessage<M>::value, int> = 0>
bool operator!=(const M& a, const M& b) {
  return !(a == b);
}

/// An event kind as the logs and reports name it ("run_start", "safe_mode_enter", …).
std::string_view to_string(EventKind kind);

namespace detail {
// Aggregate member count (brace-initialisation from N convertible placeholders), to check that
// every member has its describe() entry.
struct AnyField {
  template <class T>
  operator T() const;  // never defined: only used in unevaluated contexts
};
template <class T, class Seq, class = void>
struct BraceConstructible : std::false_type {};
template <class T, std::size_t... I>
struct BraceConstructible<T, std::index_sequence<I...>, std::void_t<decltype(T{(void(I), AnyField{})...})>>
    : std::true_type {};
template <class T, std::size_t N = 0>
constexpr std::size_t member_count() {
  if constexpr (BraceConstructible<T, std::make_index_sequence<N + 1>>::value) {
    return member_count<T, N + 1>();
  } else {
    return N;
  }
}
template <class M>
constexpr bool describes_every_member() {
  return member_count<M>() == std::tuple_size_v<decltype(describe(static_cast<const M*>(nullptr)).fields)>;
}
}  // namespace detail

static_assert(detail::describes_every_member<JointState>(), "JointState: a member lacks its describe() entry");
static_assert(detail::describes_every_member<JointCommand>(), "JointCommand: a member lacks its describe() entry");
static_assert(detail::describes_every_member<ControllerStatus>(), "ControllerStatus: a member lacks its describe() entry");
static_assert(detail::describes_every_member<PlantTruth>(), "PlantTruth: a member lacks its describe() entry");
static_assert(detail::describes_every_member<ParamRequest>(), "ParamRequest: a member lacks its describe() entry");
static_assert(detail::describes_every_member<Parameter>(), "Parameter: a member lacks its describe() entry");
static_assert(detail::describes_every_member<ParamEvent>(), "ParamEvent: a member lacks its describe() entry");
static_assert(detail::describes_every_member<Disturbance>(), "Disturbance: a member lacks its describe() entry");
static_assert(detail::describes_every_member<Event>(), "Event: a member lacks its describe() entry");

/// The eight topic types, in SPEC §4 order: what every per-type list (type names, sizes, vendor
/// samples) is generated from.
using TopicTypes = std::tuple<JointState, JointCommand, ControllerStatus, PlantTruth, ParamRequest, ParamEvent,
                              Disturbance, Event>;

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
