#pragma once
// Internal: the field list of every message, in IDL order, written once and walked by the CDR
// encoder, decoder and max-size computation. visit_fields(msg, v) calls, per field:
//   v.scalar(name, value)                  integers, doubles, bools
//   v.enumeration(name, value, count)      enums (uint32 on the wire, ordinal < count)
//   v.string(name, value, bound)           bounded strings
//   v.sequence(name, vector, bound)        bounded sequences (of double or of a struct)
// `M` is the message type, const or not, so one list serves reading and writing.

#include <type_traits>

#include "adaptarm/transport/messages.hpp"

namespace adaptarm::transport::detail {

template <class M, class Target>
using EnableFor = std::enable_if_t<std::is_same_v<std::remove_const_t<M>, Target>, int>;

template <class M, class V, EnableFor<M, msg::JointState> = 0>
void visit_fields(M& m, V& v) {
  v.scalar("stamp_ns", m.stamp_ns);
  v.scalar("seq", m.seq);
  v.sequence("q", m.q, msg::kMaxJoints);
  v.sequence("qd", m.qd, msg::kMaxJoints);
  v.sequence("tau", m.tau, msg::kMaxJoints);
}

template <class M, class V, EnableFor<M, msg::JointCommand> = 0>
void visit_fields(M& m, V& v) {
  v.scalar("stamp_ns", m.stamp_ns);
  v.scalar("seq", m.seq);
  v.scalar("state_seq", m.state_seq);
  v.sequence("tau", m.tau, msg::kMaxJoints);
}

template <class M, class V, EnableFor<M, msg::ControllerStatus> = 0>
void visit_fields(M& m, V& v) {
  v.scalar("stamp_ns", m.stamp_ns);
  v.scalar("seq", m.seq);
  v.scalar("state_seq", m.state_seq);
  v.string("controller", m.controller, msg::kShortStringBound);
  v.sequence("q_desired", m.q_desired, msg::kMaxJoints);
  v.sequence("qd_desired", m.qd_desired, msg::kMaxJoints);
  v.sequence("error", m.error, msg::kMaxJoints);
  v.sequence("s", m.s, msg::kMaxJoints);
  v.sequence("robust", m.robust, msg::kMaxJoints);
  v.sequence("weight_norms", m.weight_norms, msg::kMaxJoints);
  v.scalar("lyapunov", m.lyapunov);
  v.scalar("m_hat_norm", m.m_hat_norm);
  v.scalar("c_hat_norm", m.c_hat_norm);
  v.scalar("g_hat_norm", m.g_hat_norm);
  v.scalar("f_hat_norm", m.f_hat_norm);
  v.scalar("compute_ns", m.compute_ns);
  v.scalar("adaptation_frozen", m.adaptation_frozen);
}

template <class M, class V, EnableFor<M, msg::PlantTruth> = 0>
void visit_fields(M& m, V& v) {
  v.scalar("stamp_ns", m.stamp_ns);
  v.scalar("seq", m.seq);
  v.scalar("m_norm", m.m_norm);
  v.scalar("c_norm", m.c_norm);
  v.scalar("g_norm", m.g_norm);
  v.scalar("energy", m.energy);
  v.sequence("disturbance", m.disturbance, msg::kMaxJoints);
  v.sequence("friction", m.friction, msg::kMaxJoints);
  v.sequence("payload", m.payload, msg::kMaxJoints);
  v.scalar("safe_mode", m.safe_mode);
}

template <class M, class V, EnableFor<M, msg::ParamRequest> = 0>
void visit_fields(M& m, V& v) {
  v.scalar("request_id", m.request_id);
  v.string("target", m.target, msg::kShortStringBound);
  v.string("name", m.name, msg::kNameStringBound);
  v.sequence("values", m.values, msg::kMaxJoints);
}

template <class M, class V, EnableFor<M, msg::Parameter> = 0>
void visit_fields(M& m, V& v) {
  v.string("name", m.name, msg::kNameStringBound);
  v.sequence("values", m.values, msg::kMaxJoints);
}

template <class M, class V, EnableFor<M, msg::ParamEvent> = 0>
void visit_fields(M& m, V& v) {
  v.scalar("request_id", m.request_id);
  v.string("target", m.target, msg::kShortStringBound);
  v.string("name", m.name, msg::kNameStringBound);
  v.scalar("accepted", m.accepted);
  v.string("reason", m.reason, msg::kLongStringBound);
  v.scalar("applied_at_seq", m.applied_at_seq);
  v.sequence("parameters", m.parameters, msg::kMaxParameters);
}

template <class M, class V, EnableFor<M, msg::Disturbance> = 0>
void visit_fields(M& m, V& v) {
  v.scalar("stamp_ns", m.stamp_ns);
  v.string("id", m.id, msg::kShortStringBound);
  v.enumeration("kind", m.kind, msg::kDisturbanceKindCount);
  v.sequence("amplitude", m.amplitude, msg::kMaxJoints);
  v.scalar("omega", m.omega);
  v.scalar("omega_end", m.omega_end);
  v.scalar("phase", m.phase);
  v.scalar("start_s", m.start_s);
  v.scalar("end_s", m.end_s);
  v.scalar("sample_period_s", m.sample_period_s);
  v.scalar("seed", m.seed);
  v.scalar("link", m.link);
  v.scalar("mass_kg", m.mass_kg);
  v.scalar("delay_s", m.delay_s);
}

template <class M, class V, EnableFor<M, msg::Event> = 0>
void visit_fields(M& m, V& v) {
  v.scalar("stamp_ns", m.stamp_ns);
  v.scalar("seq", m.seq);
  v.string("source", m.source, msg::kShortStringBound);
  v.enumeration("kind", m.kind, msg::kEventKindCount);
  v.scalar("joint", m.joint);
  v.scalar("value", m.value);
  v.scalar("limit", m.limit);
  v.string("detail", m.detail, msg::kLongStringBound);
}

/// Short type name for error messages ("JointState").
template <class T> constexpr const char* kTypeLabel = "";
template <> constexpr const char* kTypeLabel<msg::JointState> = "JointState";
template <> constexpr const char* kTypeLabel<msg::JointCommand> = "JointCommand";
template <> constexpr const char* kTypeLabel<msg::ControllerStatus> = "ControllerStatus";
template <> constexpr const char* kTypeLabel<msg::PlantTruth> = "PlantTruth";
template <> constexpr const char* kTypeLabel<msg::ParamRequest> = "ParamRequest";
template <> constexpr const char* kTypeLabel<msg::Parameter> = "Parameter";
template <> constexpr const char* kTypeLabel<msg::ParamEvent> = "ParamEvent";
template <> constexpr const char* kTypeLabel<msg::Disturbance> = "Disturbance";
template <> constexpr const char* kTypeLabel<msg::Event> = "Event";

}  // namespace adaptarm::transport::detail
