#pragma once
// XCDR1 (classic CDR, little endian) encoder/decoder for the adaptarm message structs: the bytes
// Fast DDS 2.9 and Cyclone DDS 0.10 put on the wire for these @final types (tests/transport
// checks byte equality with both vendors' own serializers). Used by every backend, the recorder
// (decode recorded bytes) and replay.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "adaptarm/transport/messages.hpp"
#include "adaptarm/transport/status.hpp"

namespace adaptarm::transport {

/// Every serialized sample starts with the encapsulation header 00 01 00 00 (CDR_LE, options 0).
inline constexpr std::size_t kEncapsulationHeaderSize = 4;

/// Encodes `msg` as header + XCDR1 little-endian body into `out` (replaced; its capacity is reused,
/// so a long-lived buffer does not allocate per sample). Refuses a sample that breaks an IDL bound
/// or has an enum value out of range, naming the field: "JointState.q: length 17 exceeds bound 16".
/// Defined for every struct of messages.hpp.
template <class T>
Status cdr_encode(const T& msg, std::vector<std::uint8_t>& out);

/// Decodes header + body. Accepts CDR_LE (00 01) only and ignores trailing bytes (the padding a
/// writer may declare in the header options). Errors name the field and byte offset:
/// "JointState.qd: truncated at byte 60 (need 8 bytes, 2 left)".
template <class T>
Status cdr_decode(const std::uint8_t* data, std::size_t size, T& out);

template <class T>
Status cdr_decode(const std::vector<std::uint8_t>& bytes, T& out) {
  return cdr_decode(bytes.data(), bytes.size(), out);
}

/// Fields of the current types ("Parameter.units") that the writer of some bytes did not have:
/// an older build, or a recording made by one. XCDR1 @final types carry no member ids or lengths,
/// so such bytes decode only by the writer's field list, the current one less these fields.
using AbsentFields = std::vector<std::string>;

/// The fields of the current topic types (and the nested Parameter) that `idl_text` — an
/// idl/adaptarm.idl of another version, e.g. a recording's schema — does not declare. A struct it
/// does not declare at all adds none.
AbsentFields cdr_fields_absent_from(std::string_view idl_text);

/// cdr_decode of bytes written without the `absent` fields: those stay at their defaults.
template <class T>
Status cdr_decode_without(const std::uint8_t* data, std::size_t size, const AbsentFields& absent, T& out);
/// cdr_encode as a writer without the `absent` fields would (bytes of an older build).
template <class T>
Status cdr_encode_without(const T& msg, const AbsentFields& absent, std::vector<std::uint8_t>& out);
/// Re-encodes a sample of the DDS type `type_name` written without `absent` in today's layout
/// (replaying an older recording to today's readers).
Status cdr_upgrade(std::string_view type_name, const AbsentFields& absent, const std::uint8_t* data, std::size_t size,
                   std::vector<std::uint8_t>& out);

/// Largest encoded size (header included) of a sample of the DDS type `type_name`
/// ("adaptarm::msg::JointState", ..., and ROS 2's sensor_msgs::msg::dds_::JointState_ of
/// ros2_joint_state.hpp); nullopt for a type name adaptarm does not define.
std::optional<std::size_t> cdr_max_encoded_size(std::string_view type_name);

/// Byte offset (header included) of the uint64 `seq` field of the DDS type `type_name` when every
/// field before it has a fixed size, so it can be read without decoding (the recorder's index);
/// nullopt otherwise or for an unknown type.
std::optional<std::size_t> cdr_seq_offset(std::string_view type_name);

/// The DDS type names of the eight topic types, in SPEC §4 order.
const std::vector<std::string_view>& topic_type_names();

}  // namespace adaptarm::transport
