#pragma once
// Deterministic sample messages for the recorder tests, the sample writer and the benchmarks.

#include <cstdint>
#include <cstring>
#include <vector>

namespace adaptarm::recorder::testing {

/// A JointState (see idl/adaptarm.idl) as XCDR1 little-endian bytes with the 4-byte
/// encapsulation header: stamp_ns, seq, then q, qd, tau of `joints` doubles each.
/// 2 joints: 92 bytes; 5 joints: 164 bytes (the ~170 B JointState the benchmarks use).
inline std::vector<uint8_t> joint_state_cdr(uint64_t stamp_ns, uint64_t seq, uint32_t joints) {
  std::vector<uint8_t> out = {0x00, 0x01, 0x00, 0x00};  // CDR_LE
  const auto put = [&out](const void* value, size_t size) {
    const auto* bytes = static_cast<const uint8_t*>(value);
    out.insert(out.end(), bytes, bytes + size);
  };
  const auto align = [&out](size_t alignment) {  // relative to the end of the header
    while ((out.size() - 4) % alignment != 0) out.push_back(0);
  };
  put(&stamp_ns, 8);
  put(&seq, 8);
  for (int field = 0; field < 3; ++field) {
    align(4);
    put(&joints, 4);
    align(8);
    for (uint32_t j = 0; j < joints; ++j) {
      const double value = static_cast<double>(seq) * 0.001 + field + 0.1 * j;
      put(&value, 8);
    }
  }
  return out;
}

/// The seq field of joint_state_cdr() bytes.
inline uint64_t joint_state_seq(const uint8_t* data) {
  uint64_t seq = 0;
  std::memcpy(&seq, data + 12, 8);
  return seq;
}

}  // namespace adaptarm::recorder::testing
