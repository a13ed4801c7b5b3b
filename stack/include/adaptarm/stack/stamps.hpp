#pragma once
// Stack time: a lockstep step's stamp, and the realtime clock.
#include <cstdint>

namespace adaptarm::stack {

/// Stack time of step `seq` in ns: round(seq · period · 1e9).
std::uint64_t step_stamp_ns(std::uint64_t seq, double period);
/// CLOCK_MONOTONIC now, in ns (the realtime stack clock).
std::uint64_t monotonic_ns();

}  // namespace adaptarm::stack
