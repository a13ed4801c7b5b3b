// The XCDR1 codec on its own: layout, round trips, bounds and malformed input.

#include <gtest/gtest.h>

#include <algorithm>

#include <cstring>
#include <fstream>
#include <sstream>

#include "adaptarm/transport/cdr.hpp"
#include "test_samples.hpp"

namespace adaptarm::transport {
namespace {

using testing::make_sample;

template <class T>
class CdrRoundTrip : public ::testing::Test {};
using AllMessages = ::testing::Types<msg::JointState, msg::JointCommand, msg::ControllerStatus,
                                     msg::PlantTruth, msg::ParamRequest, msg::Parameter,
                                     msg::ParamEvent, msg::Disturbance, msg::Event>;
TYPED_TEST_SUITE(CdrRoundTrip, AllMessages);

TYPED_TEST(CdrRoundTrip, DecodeOfEncodeGivesTheSample) {
  const TypeParam sample = make_sample<TypeParam>(3);
  std::vector<std::uint8_t> bytes;
  ASSERT_TRUE(cdr_encode(sample, bytes).ok());
  ASSERT_GE(bytes.size(), kEncapsulationHeaderSize);
  EXPECT_EQ(bytes[0], 0x00);
  EXPECT_EQ(bytes[1], 0x01);
  EXPECT_EQ(bytes[2], 0x00);
  EXPECT_EQ(bytes[3], 0x00);
  TypeParam decoded;
  const Status status = cdr_decode(bytes, decoded);
  ASSERT_TRUE(status.ok()) << status.message();
  EXPECT_EQ(decoded, sample);
}

TYPED_TEST(CdrRoundTrip, EveryTruncationIsRefusedWithTheField) {
  const TypeParam sample = make_sample<TypeParam>(3);
  std::vector<std::uint8_t> bytes;
  ASSERT_TRUE(cdr_encode(sample, bytes).ok());
  for (std::size_t size = 0; size < bytes.size(); ++size) {
    TypeParam decoded;
    const Status status = cdr_decode(bytes.data(), size, decoded);
    // A cut inside trailing padding is not an error; anywhere else it must be.
    if (status.ok()) {
      EXPECT_EQ(decoded, sample) << "size " << size;
      continue;
    }
    const bool names_cause = status.message().find("truncated") != std::string::npos ||
                             status.message().find("need 4 header bytes") != std::string::npos;
    EXPECT_TRUE(names_cause) << status.message();
  }
}

// A field added to a @final type (Parameter.units): bytes of the older layout — a recording or a
// process of an older build — decode only by that writer's field list, read from its IDL.
std::string today_idl() {
  std::ifstream in(std::string(ADAPTARM_SOURCE_DIR) + "/idl/adaptarm.idl");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(CdrSchemaEvolution, AnOlderIdlLacksTheFieldsAddedSince) {
  const std::string idl = today_idl();
  ASSERT_FALSE(idl.empty());
  EXPECT_EQ(cdr_fields_absent_from(idl), AbsentFields{}) << "today's IDL declares every field";
  std::string older = idl;  // the IDL before Parameter.units: that line removed
  const std::size_t at = older.find("string<32> units;");
  ASSERT_NE(at, std::string::npos);
  const std::size_t line = older.rfind('\n', at) + 1;
  older.erase(line, older.find('\n', at) + 1 - line);
  EXPECT_EQ(cdr_fields_absent_from(older), AbsentFields{"Parameter.units"});
}

TEST(CdrSchemaEvolution, OlderBytesDecodeWithoutTheFieldAndUpgradeToTodaysLayout) {
  msg::ParamEvent sample = make_sample<msg::ParamEvent>(3);  // its parameters have units
  const AbsentFields absent{"Parameter.units"};
  std::vector<std::uint8_t> older, today;
  ASSERT_TRUE(cdr_encode_without(sample, absent, older).ok());
  ASSERT_TRUE(cdr_encode(sample, today).ok());
  EXPECT_LT(older.size(), today.size());
  msg::ParamEvent misread;
  EXPECT_FALSE(cdr_decode(older, misread).ok() && misread == sample) << "today's field list misreads older bytes";

  msg::ParamEvent decoded;
  const Status status = cdr_decode_without(older.data(), older.size(), absent, decoded);
  ASSERT_TRUE(status.ok()) << status.message();
  for (msg::Parameter& p : sample.parameters) p.units.clear();
  EXPECT_EQ(decoded, sample) << "every other field as written, the units empty";

  std::vector<std::uint8_t> upgraded, expected;
  ASSERT_TRUE(cdr_upgrade("adaptarm::msg::ParamEvent", absent, older.data(), older.size(), upgraded).ok());
  ASSERT_TRUE(cdr_encode(sample, expected).ok());
  EXPECT_EQ(upgraded, expected);
  EXPECT_EQ(cdr_upgrade("adaptarm::msg::Nothing", absent, older.data(), older.size(), upgraded).message(),
            "no adaptarm type named 'adaptarm::msg::Nothing'");
}

TEST(CdrLayout, JointStateBytesFollowXcdr1Alignment) {
  msg::JointState m;
  m.stamp_ns = 0x0102030405060708ull;
  m.seq = 9;
  m.q = {1.0};
  m.qd = {};
  m.tau = {2.0, 3.0};
  std::vector<std::uint8_t> bytes;
  ASSERT_TRUE(cdr_encode(m, bytes).ok());
  // header 4 | stamp 8 | seq 8 | q.len 4 + pad 4 + 8 | qd.len 4 | tau.len 4 + 16
  ASSERT_EQ(bytes.size(), 4u + 8 + 8 + 4 + 4 + 8 + 4 + 4 + 16);
  EXPECT_EQ(bytes[4], 0x08);   // little endian
  EXPECT_EQ(bytes[11], 0x01);
  EXPECT_EQ(bytes[20], 1);     // q length
  double q0 = 0;
  std::memcpy(&q0, &bytes[28], 8);  // aligned to 8 after the length
  EXPECT_EQ(q0, 1.0);
  EXPECT_EQ(bytes[36], 0);  // qd length 0, no padding after an empty sequence
  EXPECT_EQ(bytes[40], 2);  // tau length; its doubles start at body offset 40 (no padding)
  double tau1 = 0;
  std::memcpy(&tau1, &bytes[52], 8);
  EXPECT_EQ(tau1, 3.0);
}

// The encoder's refusal of make_sample<T>(1) after `spoil` changed it ("accepted" if it encodes).
template <class T, class Spoil>
std::string encode_refusal(Spoil spoil) {
  T m = make_sample<T>(1);
  spoil(m);
  std::vector<std::uint8_t> bytes;
  const Status status = cdr_encode(m, bytes);
  return status.ok() ? "accepted" : status.message();
}

// The decoder's refusal of make_sample<T>(1)'s encoding after `spoil` changed its bytes.
template <class T, class Spoil>
std::string decode_refusal(Spoil spoil) {
  std::vector<std::uint8_t> bytes;
  EXPECT_TRUE(cdr_encode(make_sample<T>(1), bytes).ok());
  spoil(bytes);
  T decoded;
  const Status status = cdr_decode(bytes, decoded);
  return status.ok() ? "accepted" : status.message();
}

TEST(CdrBounds, SeventeenJointsAreRefusedNamingTheField) {
  EXPECT_EQ(encode_refusal<msg::JointState>([](auto& m) { m.qd.assign(17, 0.0); }),
            "JointState.qd: length 17 exceeds bound 16");
}

TEST(CdrBounds, SixteenJointsAreAccepted) {
  msg::JointState m = make_sample<msg::JointState>(1);
  m.q.assign(16, 1.0);
  m.qd.assign(16, 2.0);
  m.tau.assign(16, 3.0);
  std::vector<std::uint8_t> bytes;
  EXPECT_TRUE(cdr_encode(m, bytes).ok());
  EXPECT_EQ(bytes.size(), *cdr_max_encoded_size("adaptarm::msg::JointState"));
}

TEST(CdrBounds, TooLongStringIsRefusedNamingTheField) {
  EXPECT_EQ(encode_refusal<msg::ControllerStatus>([](auto& m) { m.controller.assign(33, 'c'); }),
            "ControllerStatus.controller: length 33 exceeds bound 32");
}

TEST(CdrBounds, NestedFieldErrorsNameTheElement) {
  EXPECT_EQ(encode_refusal<msg::ParamEvent>([](auto& m) { m.parameters[1].name.assign(65, 'n'); }),
            "ParamEvent.parameters[1].name: length 65 exceeds bound 64");
}

TEST(CdrBounds, EnumOutOfRangeIsRefused) {
  EXPECT_EQ(encode_refusal<msg::Event>([](auto& m) { m.kind = static_cast<msg::EventKind>(11); }),
            "Event.kind: value 11 out of range (11 enumerators)");
}

TEST(CdrBounds, EmbeddedNulInStringIsRefused) {
  EXPECT_EQ(encode_refusal<msg::Event>([](auto& m) { m.source = std::string("pla\0nt", 6); }),
            "Event.source: contains a NUL character");
}

// What the encoder refuses the decoder refuses too (found by fuzz_cdr: a received ParamEvent with
// a NUL inside its reason decoded, and the recorder or replay could not write it back).
TEST(CdrDecode, EmbeddedNulInStringIsRefused) {
  EXPECT_EQ(decode_refusal<msg::Event>([](auto& bytes) {
              const std::string source = "plant";
              const auto at = std::search(bytes.begin(), bytes.end(), source.begin(), source.end());
              ASSERT_NE(at, bytes.end());
              at[2] = 0;  // "pl\0nt", its length and terminator unchanged
            }),
            "Event.source: contains a NUL character at 2 of 5");
}

TEST(CdrDecode, OversizeSequenceLengthIsRefused) {
  // The tau length field comes after stamp, seq, state_seq.
  EXPECT_EQ(decode_refusal<msg::JointCommand>([](auto& bytes) { bytes[4 + 24] = 17; }),
            "JointCommand.tau: length 17 exceeds bound 16");
}

TEST(CdrDecode, BigEndianEncapsulationIsRefused) {
  EXPECT_EQ(decode_refusal<msg::JointCommand>([](auto& bytes) { bytes[1] = 0x00; }),  // CDR_BE
            "JointCommand.encapsulation: header 00 00 is not CDR_LE (00 01)");
}

TEST(CdrDecode, InvalidBooleanIsRefused) {
  EXPECT_EQ(decode_refusal<msg::PlantTruth>([](auto& bytes) { bytes.back() = 2; }),  // safe_mode: the last byte
            "PlantTruth.safe_mode: boolean byte 2 is not 0 or 1");
}

TEST(CdrDecode, TrailingPaddingIsIgnored) {
  const auto sample = make_sample<msg::ControllerStatus>(2);
  std::vector<std::uint8_t> bytes;
  ASSERT_TRUE(cdr_encode(sample, bytes).ok());
  bytes.insert(bytes.end(), {0, 0, 0});
  bytes[3] = 3;  // options: 3 padding bytes, as Cyclone writes them
  msg::ControllerStatus decoded;
  ASSERT_TRUE(cdr_decode(bytes, decoded).ok());
  EXPECT_EQ(decoded, sample);
}

TEST(CdrTypes, MaxSizesAreKnownForEveryTopicTypeOnly) {
  for (std::string_view name : topic_type_names()) {
    EXPECT_TRUE(cdr_max_encoded_size(name).has_value()) << name;
  }
  EXPECT_FALSE(cdr_max_encoded_size("adaptarm::msg::Parameter").has_value());
  EXPECT_FALSE(cdr_max_encoded_size("JointState").has_value());
  EXPECT_EQ(topic_type_names().size(), 8u);
}

// The recorder indexes samples by the seq it reads at this offset without decoding.
TEST(CdrTypes, SeqOffsetPointsAtTheEncodedSeqWhereItsPlaceIsFixed) {
  std::vector<std::uint8_t> bytes;
  const auto state = testing::make_sample<msg::JointState>(4242);
  ASSERT_TRUE(cdr_encode(state, bytes).ok());
  const auto at = cdr_seq_offset(TopicTraits<msg::JointState>::kTypeName);
  ASSERT_TRUE(at.has_value());
  EXPECT_EQ(*at, 12u);  // header 4 + stamp_ns 8
  std::uint64_t seq = 0;
  std::memcpy(&seq, bytes.data() + *at, sizeof seq);
  EXPECT_EQ(seq, 4242u);
  for (auto type : {TopicTraits<msg::JointCommand>::kTypeName, TopicTraits<msg::ControllerStatus>::kTypeName,
                    TopicTraits<msg::PlantTruth>::kTypeName, TopicTraits<msg::Event>::kTypeName}) {
    EXPECT_EQ(cdr_seq_offset(type), std::optional<std::size_t>(12)) << type;
  }
  // No seq field (ParamRequest, ParamEvent) or one behind a string (Disturbance has none either).
  for (auto type : {TopicTraits<msg::ParamRequest>::kTypeName, TopicTraits<msg::ParamEvent>::kTypeName,
                    TopicTraits<msg::Disturbance>::kTypeName}) {
    EXPECT_FALSE(cdr_seq_offset(type).has_value()) << type;
  }
  EXPECT_FALSE(cdr_seq_offset("JointState").has_value());
}

// Equality is derived from the field list: every field takes part.
TEST(CdrTypes, EqualityComparesEveryDescribedField) {
  const auto a = testing::make_sample<msg::ControllerStatus>(7);
  msg::for_each_field<msg::ControllerStatus>([&](const auto& f) {
    auto b = a;
    auto& value = b.*f.member;
    using T = std::decay_t<decltype(value)>;
    if constexpr (std::is_same_v<T, bool>) {
      value = !value;
    } else if constexpr (std::is_arithmetic_v<T>) {
      value += 1;
    } else if constexpr (std::is_same_v<T, std::string>) {
      value += "x";
    } else {
      value.push_back(1.0);
    }
    EXPECT_FALSE(a == b) << f.name;
    EXPECT_TRUE(a != b) << f.name;
  });
}

}  // namespace
}  // namespace adaptarm::transport
