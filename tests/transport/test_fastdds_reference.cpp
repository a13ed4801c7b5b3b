// Our encoder vs fastddsgen's serializer (TopicDataType::serialize into a SerializedPayload_t),
// byte for byte, for every topic type; and our decoder reads Fast's bytes back.

#include <gtest/gtest.h>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "adaptarm/transport/cdr.hpp"
#include "adaptarm_fastddsgenPubSubTypes.h"  // generated at build time, module renamed
#include "test_samples.hpp"

namespace adaptarm::transport {
namespace {

namespace gen = adaptarm_fastddsgen::msg;
using testing::make_sample;

// Our struct -> fastddsgen class, field by field.
gen::JointState to_fast(const msg::JointState& m) {
  gen::JointState g;
  g.stamp_ns(m.stamp_ns);
  g.seq(m.seq);
  g.q(m.q);
  g.qd(m.qd);
  g.tau(m.tau);
  return g;
}
gen::JointCommand to_fast(const msg::JointCommand& m) {
  gen::JointCommand g;
  g.stamp_ns(m.stamp_ns);
  g.seq(m.seq);
  g.state_seq(m.state_seq);
  g.tau(m.tau);
  return g;
}
gen::ControllerStatus to_fast(const msg::ControllerStatus& m) {
  gen::ControllerStatus g;
  g.stamp_ns(m.stamp_ns);
  g.seq(m.seq);
  g.state_seq(m.state_seq);
  g.controller() = m.controller;
  g.q_desired(m.q_desired);
  g.qd_desired(m.qd_desired);
  g.error(m.error);
  g.s(m.s);
  g.robust(m.robust);
  g.weight_norms(m.weight_norms);
  g.lyapunov(m.lyapunov);
  g.m_hat_norm(m.m_hat_norm);
  g.c_hat_norm(m.c_hat_norm);
  g.g_hat_norm(m.g_hat_norm);
  g.f_hat_norm(m.f_hat_norm);
  g.compute_ns(m.compute_ns);
  g.adaptation_frozen(m.adaptation_frozen);
  return g;
}
gen::PlantTruth to_fast(const msg::PlantTruth& m) {
  gen::PlantTruth g;
  g.stamp_ns(m.stamp_ns);
  g.seq(m.seq);
  g.m_norm(m.m_norm);
  g.c_norm(m.c_norm);
  g.g_norm(m.g_norm);
  g.energy(m.energy);
  g.disturbance(m.disturbance);
  g.friction(m.friction);
  g.payload(m.payload);
  g.safe_mode(m.safe_mode);
  return g;
}
gen::ParamRequest to_fast(const msg::ParamRequest& m) {
  gen::ParamRequest g;
  g.request_id(m.request_id);
  g.target() = m.target;
  g.name() = m.name;
  g.values(m.values);
  return g;
}
gen::ParamEvent to_fast(const msg::ParamEvent& m) {
  gen::ParamEvent g;
  g.request_id(m.request_id);
  g.target() = m.target;
  g.name() = m.name;
  g.accepted(m.accepted);
  g.reason() = m.reason;
  g.applied_at_seq(m.applied_at_seq);
  for (const msg::Parameter& p : m.parameters) {
    gen::Parameter gp;
    gp.name() = p.name;
    gp.values(p.values);
    gp.units() = p.units;
    g.parameters().push_back(gp);
  }
  return g;
}
gen::Disturbance to_fast(const msg::Disturbance& m) {
  gen::Disturbance g;
  g.stamp_ns(m.stamp_ns);
  g.id() = m.id;
  g.kind(static_cast<gen::DisturbanceKind>(m.kind));
  g.amplitude(m.amplitude);
  g.omega(m.omega);
  g.omega_end(m.omega_end);
  g.phase(m.phase);
  g.start_s(m.start_s);
  g.end_s(m.end_s);
  g.sample_period_s(m.sample_period_s);
  g.seed(m.seed);
  g.link(m.link);
  g.mass_kg(m.mass_kg);
  g.delay_s(m.delay_s);
  return g;
}
gen::Event to_fast(const msg::Event& m) {
  gen::Event g;
  g.stamp_ns(m.stamp_ns);
  g.seq(m.seq);
  g.source() = m.source;
  g.kind(static_cast<gen::EventKind>(m.kind));
  g.joint(m.joint);
  g.value(m.value);
  g.limit(m.limit);
  g.detail() = m.detail;
  return g;
}

template <class T, class PubSubType>
void expect_same_bytes_as_fastddsgen(const T& sample) {
  SCOPED_TRACE(std::string(TopicTraits<T>::kTypeName));
  PubSubType type;
  EXPECT_EQ(std::string(type.getName()),
            "adaptarm_fastddsgen" + std::string(TopicTraits<T>::kTypeName).substr(8));
  auto generated = to_fast(sample);
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  ASSERT_TRUE(type.serialize(&generated, &payload));
  const std::vector<std::uint8_t> theirs(payload.data, payload.data + payload.length);
  std::vector<std::uint8_t> ours;
  ASSERT_TRUE(cdr_encode(sample, ours).ok());
  EXPECT_EQ(ours, theirs);
  // Same bounds: fastddsgen's max size is ours rounded up to a multiple of 4.
  const std::size_t our_max = *cdr_max_encoded_size(TopicTraits<T>::kTypeName);
  EXPECT_EQ(type.m_typeSize, (our_max + 3) / 4 * 4);
  T decoded;
  ASSERT_TRUE(cdr_decode(theirs, decoded).ok());
  EXPECT_EQ(decoded, sample);
}

TEST(FastDdsGenSerializer, BytesEqualOurEncoderForEveryType) {
  expect_same_bytes_as_fastddsgen<msg::JointState, gen::JointStatePubSubType>(make_sample<msg::JointState>(1));
  expect_same_bytes_as_fastddsgen<msg::JointCommand, gen::JointCommandPubSubType>(make_sample<msg::JointCommand>(1));
  expect_same_bytes_as_fastddsgen<msg::ControllerStatus, gen::ControllerStatusPubSubType>(make_sample<msg::ControllerStatus>(1));
  expect_same_bytes_as_fastddsgen<msg::PlantTruth, gen::PlantTruthPubSubType>(make_sample<msg::PlantTruth>(1));
  expect_same_bytes_as_fastddsgen<msg::ParamRequest, gen::ParamRequestPubSubType>(make_sample<msg::ParamRequest>(1));
  expect_same_bytes_as_fastddsgen<msg::ParamEvent, gen::ParamEventPubSubType>(make_sample<msg::ParamEvent>(1));
  expect_same_bytes_as_fastddsgen<msg::Disturbance, gen::DisturbancePubSubType>(make_sample<msg::Disturbance>(1));
  expect_same_bytes_as_fastddsgen<msg::Event, gen::EventPubSubType>(make_sample<msg::Event>(1));
}

TEST(FastDdsGenSerializer, EmptySequencesAndStringsMatch) {
  expect_same_bytes_as_fastddsgen<msg::JointState, gen::JointStatePubSubType>(msg::JointState{});
  expect_same_bytes_as_fastddsgen<msg::ParamEvent, gen::ParamEventPubSubType>(msg::ParamEvent{});
  expect_same_bytes_as_fastddsgen<msg::Event, gen::EventPubSubType>(msg::Event{});
}

}  // namespace
}  // namespace adaptarm::transport
