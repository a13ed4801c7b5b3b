#include "adaptarm/stack/stamps.hpp"

#include <cmath>
#include <ctime>

namespace adaptarm::stack {

std::uint64_t step_stamp_ns(std::uint64_t seq, double period) {
  return static_cast<std::uint64_t>(std::llround(static_cast<double>(seq) * period * 1e9));
}

std::uint64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000000ull + static_cast<std::uint64_t>(ts.tv_nsec);
}

}  // namespace adaptarm::stack
