#pragma once
// Counts heap allocations — every malloc, whoever calls it: std containers, Eigen, spdlog, the
// middleware — made by the threads that opted in. Link allocation_counter.cpp into the test
// executable: it interposes glibc's malloc family for the whole process. Eigen's guard
// (eigen_no_malloc.hpp) aborts on Eigen's own allocations only; this counts all of them.
#include <cstdint>

namespace adaptarm::testing {

/// From now on, this thread's allocations are counted (a node's loop thread, at its start).
void count_allocations_on_this_thread();
/// Allocations by the counting threads so far.
std::uint64_t counted_allocations();

}  // namespace adaptarm::testing
