#pragma once
// CRC-32/IEEE (zlib's crc32: reflected polynomial 0xEDB88320, init and final xor all-ones), the
// checksum of every MCAP CRC field (internal).

#include <cstddef>
#include <cstdint>

namespace adaptarm::recorder::detail {

/// Continues `crc` (0 to start) over `size` bytes: crc32(crc32(0, a), b) == crc32(0, a ++ b).
uint32_t crc32_update(uint32_t crc, const uint8_t* data, size_t size);

}  // namespace adaptarm::recorder::detail
