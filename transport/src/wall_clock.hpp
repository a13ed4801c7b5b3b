#pragma once
// Internal: wall-clock time in ns since the epoch, the reception/source timestamps every backend
// reports (DDS timestamps are wall-clock).
#include <chrono>
#include <cstdint>

namespace adaptarm::transport::detail {

inline std::int64_t wall_clock_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace adaptarm::transport::detail
