#pragma once
// Fully populated samples of every message type (every field non-default), shared by the suites.

#include <cstdint>
#include <string>
#include <tuple>
#include <vector>

#include "adaptarm/transport/messages.hpp"

namespace adaptarm::transport::testing {

inline std::vector<double> values(std::size_t n, double base) {
  std::vector<double> v;
  for (std::size_t i = 0; i < n; ++i) v.push_back(base + 0.25 * double(i) - 1.0);
  return v;
}

template <class T>
T make_sample(std::uint64_t seq);

/// Calls f(static_cast<T*>(nullptr)) for every topic type T of msg::TopicTypes, in SPEC order:
/// a new topic type is covered by the suites that use this without a new line there.
template <class F>
void for_each_topic_type(F&& f) {
  std::apply([&](const auto&... sample) { (f(&sample), ...); }, msg::TopicTypes{});
}

template <>
inline msg::JointState make_sample<msg::JointState>(std::uint64_t seq) {
  msg::JointState m;
  m.stamp_ns = 1'000'000 * seq + 7;
  m.seq = seq;
  m.q = values(7, 0.5);
  m.qd = values(7, -1.5);
  m.tau = values(7, 3.0);
  return m;
}
template <>
inline msg::JointCommand make_sample<msg::JointCommand>(std::uint64_t seq) {
  msg::JointCommand m;
  m.stamp_ns = 2'000'000 * seq + 3;
  m.seq = seq;
  m.state_seq = seq + 100;
  m.tau = values(2, 10.0);
  return m;
}
template <>
inline msg::ControllerStatus make_sample<msg::ControllerStatus>(std::uint64_t seq) {
  msg::ControllerStatus m;
  m.stamp_ns = 5 + seq;
  m.seq = seq;
  m.state_seq = seq + 1;
  m.controller = "rbf_smc";
  m.q_desired = values(2, 0.1);
  m.qd_desired = values(2, 0.2);
  m.error = values(2, 0.3);
  m.s = values(2, 0.4);
  m.robust = values(2, 0.5);
  m.weight_norms = values(3, 0.6);
  m.lyapunov = 1.5;
  m.m_hat_norm = 2.5;
  m.c_hat_norm = 3.5;
  m.g_hat_norm = 4.5;
  m.f_hat_norm = 5.5;
  m.compute_ns = 777;
  m.adaptation_frozen = true;  // last field: a 1-byte tail, exercises end padding
  return m;
}
template <>
inline msg::PlantTruth make_sample<msg::PlantTruth>(std::uint64_t seq) {
  msg::PlantTruth m;
  m.stamp_ns = 11 + seq;
  m.seq = seq;
  m.m_norm = 1.25;
  m.c_norm = 2.25;
  m.g_norm = 3.25;
  m.energy = 4.25;
  m.disturbance = values(2, 1.0);
  m.friction = values(2, 2.0);
  m.payload = {};  // empty sequence between non-empty ones
  m.safe_mode = true;
  return m;
}
template <>
inline msg::ParamRequest make_sample<msg::ParamRequest>(std::uint64_t seq) {
  msg::ParamRequest m;
  m.request_id = seq;
  m.target = "controller";
  m.name = "gains.lambda";  // 12 chars: next field's alignment depends on the string length
  m.values = values(2, 25.0);
  return m;
}
template <>
inline msg::ParamEvent make_sample<msg::ParamEvent>(std::uint64_t seq) {
  msg::ParamEvent m;
  m.request_id = seq;
  m.target = "controller";
  m.name = "gains.k";
  m.accepted = false;
  m.reason = "gains.k: must be > 0, got -1";
  m.applied_at_seq = 4242 + seq;
  m.parameters = {{"gains.lambda", values(2, 25.0), "1/s"}, {"gains.k", values(2, 30.0), "N·m·s/rad"}, {"empty", {}, ""}};
  return m;
}
template <>
inline msg::Disturbance make_sample<msg::Disturbance>(std::uint64_t seq) {
  msg::Disturbance m;
  m.stamp_ns = 99 + seq;
  m.id = "sine-1";
  m.kind = msg::DisturbanceKind::kChirp;
  m.amplitude = values(2, 2.0);
  m.omega = 1.0;
  m.omega_end = 10.0;
  m.phase = 0.5;
  m.start_s = 2.0;
  m.end_s = 8.0;
  m.sample_period_s = 0.001;
  m.seed = 12345;
  m.link = 1;
  m.mass_kg = 0.75;
  m.delay_s = 0.002;
  return m;
}
template <>
inline msg::Event make_sample<msg::Event>(std::uint64_t seq) {
  msg::Event m;
  m.stamp_ns = 123 + seq;
  m.seq = seq;
  m.source = "plant";
  m.kind = msg::EventKind::kDeadlineMissed;
  m.joint = -1;
  m.value = 0.0031;
  m.limit = 0.002;
  m.detail = "joint_command: no command for 3.1 ms";  // odd length: unaligned end
  return m;
}
template <>
inline msg::Parameter make_sample<msg::Parameter>(std::uint64_t seq) {
  return msg::Parameter{"p" + std::to_string(seq), values(3, 1.0), "rad/s"};
}

}  // namespace adaptarm::transport::testing
